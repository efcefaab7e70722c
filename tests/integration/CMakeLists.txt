# hil_rig's own tests (no DDS traffic) and the multi-process rig tests: the
# services are fork/exec'ed from the build's bin directory, each test on its
# own DDS domain (150..199) so ctest -j can run them side by side.
hil_add_gtest(NAME test_rig_unit
  SOURCES test_rig_unit.cpp test_inputs.cpp test_rig_config_bounds.cpp test_shutdown_receipts.cpp test_cpu_watchdog.cpp
  LIBS hil_rig
  LABELS "unit")

hil_add_gtest(NAME test_rig_integration
  SOURCES test_lockstep.cpp test_qos.cpp test_realtime.cpp test_bad_samples.cpp test_cli.cpp test_forged_inputs.cpp test_divergence.cpp test_stalled_reader.cpp
  LIBS hil_rig hil_fuzzy
  LABELS "integration;dds")
target_compile_definitions(test_rig_integration PRIVATE HIL_BIN_DIR="$<TARGET_FILE_DIR:hil-plant>")
add_dependencies(test_rig_integration hil-plant hil-ingest hil-force-controller hil-valve-controller hil-tuner hil-sim)
