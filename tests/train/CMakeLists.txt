hil_add_gtest(NAME test_train SOURCES test_train.cpp LIBS hil_train_lib nlohmann_json::nlohmann_json)
