hil_add_gtest(NAME test_fuzzy
  SOURCES
    test_type_reduction.cpp
    test_network.cpp
    test_gradients.cpp
    test_training.cpp
    test_weights_io.cpp
    test_gains.cpp
    test_tuner.cpp
    test_no_alloc.cpp
  LIBS hil_fuzzy nlohmann_json::nlohmann_json)
# Eigen's allocation guard for the no-allocation proof (see test_no_alloc.cpp).
target_compile_definitions(test_fuzzy PRIVATE EIGEN_RUNTIME_NO_MALLOC)
