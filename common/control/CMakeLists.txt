# Force loop, valve loop (dynamic SMC and the ordinary-SMC comparator), gains,
# the open-loop valve table. Plain C++: no DDS, no logging; the one I/O is
# reading an open-loop table file when it is constructed.
add_library(hil_control
  src/body_reference.cpp
  src/bypass_blend.cpp
  src/control_params.cpp
  src/controller_model.cpp
  src/gains.cpp
  src/force_loop.cpp
  src/valve_loop.cpp
  src/open_loop_table.cpp)
hil_target_defaults(hil_control)
target_include_directories(hil_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_control PUBLIC hil_core hil_model)
