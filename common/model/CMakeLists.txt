# Quarter car, servo valve, play element, hydraulic actuator, sensors (no I/O, no DDS).
add_library(hil_model
  src/plant_params.cpp
  src/quarter_car_plant.cpp
  src/sensor_model.cpp)
hil_target_defaults(hil_model)
target_include_directories(hil_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_model PUBLIC hil_core hil_road Eigen3::Eigen)
