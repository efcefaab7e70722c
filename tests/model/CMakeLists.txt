hil_add_gtest(NAME test_model SOURCES test_plant.cpp test_bypass.cpp test_play_operator.cpp test_sensor_model.cpp test_sensor_faults.cpp test_actuator_faults.cpp
              LIBS hil_model)
