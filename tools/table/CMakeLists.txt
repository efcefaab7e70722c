add_executable(hil-table main.cpp)
hil_target_defaults(hil-table)
target_link_libraries(hil-table PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
