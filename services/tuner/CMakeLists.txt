# hil-tuner: a thin shell around common/ (see main.cpp); everything shared is in hil_rig.
add_executable(hil-tuner main.cpp)
hil_target_defaults(hil-tuner)
target_link_libraries(hil-tuner PRIVATE hil_rig spdlog::spdlog)
