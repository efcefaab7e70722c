# Scenario and rig configuration: strict YAML reading (every key checked).
add_library(hil_config src/yaml_reader.cpp src/scenario.cpp)
hil_target_defaults(hil_config)
target_include_directories(hil_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_config PUBLIC hil_core hil_model hil_road hil_ingest hil_control yaml-cpp)
