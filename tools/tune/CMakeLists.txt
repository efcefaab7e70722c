# hil tune: seeded Nelder–Mead over the fixed cascade gains, in-process
# hil::sim::Simulator runs on parallel threads; writes configs/gains/<name>.yaml.
add_library(hil_tune STATIC src/tune.cpp)
hil_target_defaults(hil_tune)
target_include_directories(hil_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_tune PUBLIC hil_sim hil_control hil_metrics hil_road hil_model Threads::Threads)

add_executable(hil-tune main.cpp)
hil_target_defaults(hil-tune)
target_link_libraries(hil-tune PRIVATE hil_tune hil_app CLI11::CLI11 spdlog::spdlog)
