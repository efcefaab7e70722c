# bench_recording: recorder throughput (zero loss) against a bare SQLite insert
# loop of the same rows, and replay timing error. Not registered with ctest.
add_executable(bench_recording bench_recording.cpp)
hil_target_defaults(bench_recording)
target_link_libraries(bench_recording PRIVATE hil_recording hil_rig SQLite::SQLite3 benchmark::benchmark)
target_compile_definitions(bench_recording PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
