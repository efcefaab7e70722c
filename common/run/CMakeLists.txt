# A run as its users read it, the same from `hil sim`, a rig (`hil launch
# --out`) and a recorded session (`hil bag export`): the row of one control
# step, the run CSV, the metrics table and JSON. Plain C++ over the core's
# signal structs and the ride metrics; no DDS, no simulation.
add_library(hil_run
  src/run_row.cpp
  src/run_csv.cpp
  src/report.cpp)
hil_target_defaults(hil_run)
target_include_directories(hil_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_run PUBLIC hil_core hil_metrics hil_model nlohmann_json::nlohmann_json)
