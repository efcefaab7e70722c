hil_add_gtest(NAME test_config SOURCES test_scenario.cpp LIBS hil_config)
