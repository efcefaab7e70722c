# bench_fuzzy: tuner update cost and KM / EKM / EIASC on the same inputs.
# Not registered with ctest (driven by `hil bench` or run by hand).
add_executable(bench_fuzzy bench_fuzzy.cpp)
hil_target_defaults(bench_fuzzy)
target_link_libraries(bench_fuzzy PRIVATE hil_fuzzy benchmark::benchmark)
