# hil-force-controller: a thin shell around common/ (see main.cpp); everything shared is in hil_rig.
add_executable(hil-force-controller main.cpp)
hil_target_defaults(hil-force-controller)
target_link_libraries(hil-force-controller PRIVATE hil_rig spdlog::spdlog)
