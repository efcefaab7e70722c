hil_add_gtest(NAME test_sim SOURCES test_simulator.cpp test_sim_outcomes.cpp test_plant_step.cpp LIBS hil_sim)

# hil sim as a process (its exit codes, its stop on a signal).
hil_add_gtest(NAME test_sim_cli SOURCES test_sim_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_sim_cli PRIVATE HIL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(test_sim_cli hil-sim)
