# hil-valve-controller: a thin shell around common/ (see main.cpp); everything shared is in hil_rig.
add_executable(hil-valve-controller main.cpp)
hil_target_defaults(hil-valve-controller)
target_link_libraries(hil-valve-controller PRIVATE hil_rig spdlog::spdlog)
