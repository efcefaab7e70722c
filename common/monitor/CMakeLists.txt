# hil_monitor: the live view of a running rig (`hil monitor`, and the summary
# `hil launch` can write next to its results): discovery of participants and
# endpoints, per-topic rate / transport latency / deadline misses, the loop's
# end-to-end latency (sensor frame -> valve command by frame_seq), every
# process's Health, as versioned JSON snapshots (schema/snapshot.schema.json),
# thresholds (--fail-on) and a terminal rendering.
add_library(hil_monitor
  src/histogram.cpp
  src/monitor.cpp
  src/discovery.cpp
  src/loop_join.cpp
  src/series.cpp
  src/snapshot.cpp
  src/thresholds.cpp
  src/render.cpp
  src/schema_check.cpp
  src/run.cpp)
hil_target_defaults(hil_monitor)
target_include_directories(hil_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(hil_monitor PUBLIC
  HIL_MONITOR_SCHEMA_FILE="${CMAKE_CURRENT_SOURCE_DIR}/schema/snapshot.schema.json")
target_link_libraries(hil_monitor
  PUBLIC hil_rig hil_transport nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog Threads::Threads)
