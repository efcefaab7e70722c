# hil_fuzzy: IT2 / type-1 fuzzy neural network, type reducers, gain mapping,
# training utilities, the GainTuner (paper section 4, eq. 11-14) and the tuner
# as a rig stage (TunerStage: its inputs, its online cost).
add_library(hil_fuzzy
  src/problem.cpp
  src/type_reduction.cpp
  src/network.cpp
  src/gains.cpp
  src/training.cpp
  src/weights_io.cpp
  src/tuner.cpp
  src/tuner_stage.cpp)
target_include_directories(hil_fuzzy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_fuzzy
  PUBLIC hil_core Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
# Eigen's run-time allocation guard (set_is_malloc_allowed) only sees the
# translation units compiled with this macro; the library's own Eigen code
# must carry it for test_fuzzy's no-allocation proof to cover evaluate().
# It costs one flag test per heap allocation and is inert unless a caller
# disables allocation, so it stays PRIVATE and on in every build type.
target_compile_definitions(hil_fuzzy PRIVATE EIGEN_RUNTIME_NO_MALLOC)
hil_target_defaults(hil_fuzzy)
