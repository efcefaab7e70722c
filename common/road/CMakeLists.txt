# Road profiles z_r(t), ż_r(t): eq. (38) road 1, steps, bumps, sines, ISO 8608
# random roads and measured tables. Pure (no I/O except the table loader).
add_library(hil_road
  src/road.cpp
  src/profiles.cpp
  src/iso8608.cpp
  src/table.cpp)
target_include_directories(hil_road PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
hil_target_defaults(hil_road)
target_link_libraries(hil_road PUBLIC hil_core)
