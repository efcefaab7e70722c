add_executable(bench_sim bench_sim.cpp)
hil_target_defaults(bench_sim)
target_link_libraries(bench_sim PRIVATE hil_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
