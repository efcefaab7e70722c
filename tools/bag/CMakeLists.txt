# hil-bag: hil bag info|export (a thin shell around hil_recording).
add_executable(hil-bag main.cpp)
hil_target_defaults(hil-bag)
target_link_libraries(hil-bag PRIVATE hil_recording hil_app CLI11::CLI11 spdlog::spdlog)
