# hil-bench: runs the bench_* programs beside it, the raw DDS ring (bench_dds)
# and the rig's own timing, and reports each against its baseline.
add_executable(hil-bench main.cpp)
hil_target_defaults(hil-bench)
target_link_libraries(hil-bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(hil-bench PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
