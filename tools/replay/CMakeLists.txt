# hil-replay: hil replay (publish a session; --compare against a live controller).
add_executable(hil-replay main.cpp)
hil_target_defaults(hil-replay)
target_link_libraries(hil-replay PRIVATE hil_recording hil_rig hil_app CLI11::CLI11 spdlog::spdlog)
