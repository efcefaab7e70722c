# Ride metrics and the ISO 2631-1 Wk frequency weighting. Pure, no I/O.
add_library(hil_metrics
  src/wk_filter.cpp
  src/ride_metrics.cpp)
target_include_directories(hil_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
hil_target_defaults(hil_metrics)
