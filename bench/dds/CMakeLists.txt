# bench_dds: the raw Fast DDS ring (the rig loop's 4 hops) and pipe ring
# baselines at 1 kHz. Not registered with ctest (driven by `hil bench`).
add_executable(bench_dds bench_dds.cpp)
hil_target_defaults(bench_dds)
target_link_libraries(bench_dds PRIVATE hil_idl hil_rig fastrtps fastcdr benchmark::benchmark Threads::Threads)
