# hil-plant: a thin shell around common/ (see main.cpp); everything shared is in hil_rig.
add_executable(hil-plant main.cpp)
hil_target_defaults(hil-plant)
target_link_libraries(hil-plant PRIVATE hil_rig spdlog::spdlog)
