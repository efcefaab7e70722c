# hil tune: the optimiser on analytic functions (known optimum, reproducibility)
# and the best-gain presets as a regression guard (values written by the tool).
hil_add_gtest(NAME test_tune
              SOURCES test_nelder_mead.cpp test_presets.cpp
              LIBS hil_tune hil_config)
target_compile_definitions(test_tune PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
