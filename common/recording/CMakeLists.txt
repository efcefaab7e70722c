# hil_recording: session files (SQLite), the recorder, exports (CSV, the run
# CSV, MCAP), the replayer and the regression comparison behind `hil record`,
# `hil bag` and `hil replay` (tools/record, tools/bag, tools/replay).
add_library(hil_recording
  src/types.cpp
  src/session.cpp
  src/recorder.cpp
  src/record_config.cpp
  src/run_join.cpp
  src/csv_export.cpp
  src/mcap.cpp
  src/info.cpp
  src/replayer.cpp
  src/compare.cpp
  src/undecodable.cpp)
hil_target_defaults(hil_recording)
target_include_directories(hil_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(hil_recording PRIVATE HIL_VERSION="${PROJECT_VERSION}")
target_link_libraries(hil_recording
  PUBLIC hil_rig hil_transport hil_sim hil_run hil_control nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE SQLite::SQLite3 spdlog::spdlog Threads::Threads)
