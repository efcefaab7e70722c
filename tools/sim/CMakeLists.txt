add_executable(hil-sim main.cpp)
hil_target_defaults(hil-sim)
target_link_libraries(hil-sim PRIVATE hil_sim hil_app CLI11::CLI11)
