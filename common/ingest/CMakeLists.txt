# Sensor ingest: calibration, validation, velocity estimation (no I/O, no DDS).
add_library(hil_ingest src/ingest.cpp src/plausibility.cpp)
hil_target_defaults(hil_ingest)
target_include_directories(hil_ingest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_ingest PUBLIC hil_core hil_model)
