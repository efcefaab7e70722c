# Shared by every binary: logging set-up and clean stop on SIGINT/SIGTERM.
add_library(hil_app src/app.cpp src/exit_deadline.cpp)
hil_target_defaults(hil_app)
target_include_directories(hil_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_app PUBLIC spdlog::spdlog)
