# bench_monitor: the loop latency of the real-time rig with and without
# `hil monitor` attached, in the same run (multi-process; not a test: run it
# by hand or from `hil bench`). Needs the rig's services and hil-monitor.
if(TARGET hil_monitor AND TARGET hil-monitor AND TARGET hil-plant)
  add_executable(bench_monitor bench_monitor.cpp)
  hil_target_defaults(bench_monitor)
  target_include_directories(bench_monitor PRIVATE ${PROJECT_SOURCE_DIR}/tests/monitor)
  target_compile_definitions(bench_monitor PRIVATE
    HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_monitor PRIVATE hil_monitor hil_rig CLI11::CLI11 nlohmann_json::nlohmann_json)
  add_dependencies(bench_monitor hil-monitor hil-plant hil-ingest hil-force-controller hil-valve-controller hil-tuner)
endif()
