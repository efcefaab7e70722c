hil_add_gtest(NAME test_config SOURCES test_scenario.cpp test_config_bounds.cpp LIBS hil_config)
