# The rig-step composition shared by `hil sim` and the services (the plant
# side, PlantStep, with its safe state; the control stack) and the
# monolithic simulator. Its runs are hil_run's rows.
add_library(hil_sim
  src/tuner_loading.cpp
  src/safe_state.cpp
  src/plant_step.cpp
  src/control_stack.cpp
  src/simulator.cpp)
hil_target_defaults(hil_sim)
target_include_directories(hil_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_sim PUBLIC hil_config hil_model hil_road hil_ingest hil_control hil_fuzzy hil_metrics hil_run nlohmann_json::nlohmann_json)
target_compile_definitions(hil_sim PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
