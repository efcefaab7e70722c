hil_add_gtest(NAME test_sim SOURCES test_simulator.cpp LIBS hil_sim)
