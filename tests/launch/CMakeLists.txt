# hil launch, the bridge + DAQ stand-in, the deploy/ rig layouts and hil bench,
# end to end (each test runs the built binaries as separate processes; DDS
# domains 200..232, see launch_util.h), and the DAQ protocol (unit).
# hil bench runs the raw ring and the rig at SCHED_FIFO (as root, as in CI),
# the ring back to back as fast as it goes in one phase, and its figures mean
# nothing beside other tests. It runs alone. (Beside it, in a suite run here,
# Launch.MonitorSummaryIsWrittenBesideTheRun's collector lost 34 of 7000 rows;
# starvation by those threads is the likely cause, not reproduced on demand.)
# The two CPU-watchdog tests run alone too: one spins a SCHED_FIFO thread, the
# other loads both CPUs with hogs on purpose. With no cost data (a clean clone)
# CTest starts them side by side, and in CI both failed that way.
hil_add_gtest(NAME test_launch
  SOURCES test_launch.cpp test_bridge.cpp
  LIBS hil_transport nlohmann_json::nlohmann_json
  LABELS "integration;dds"
  SERIAL_MATCHING "^(Bench[.]QuickRun|Launch[.](SpinningRealtimeThreadIsDemoted|ObserversComeAndGoAroundARealtimeRigUnderLoad|ForeignReaderDoesNotHoldTheShutdown))$")
target_compile_definitions(test_launch PRIVATE HIL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
# The binaries the tests run, those this tree builds (checked once every
# directory is configured: bench/ comes after tests/).
function(_hil_test_launch_deps)
  foreach(t hil hil-launch hil-discovery-server hil-sim hil-bench bench_dds hil-bridge hil-daq-standin
            hil-plant hil-ingest hil-force-controller hil-valve-controller hil-tuner hil-record hil-bag
            bench_monitor)
    if(TARGET ${t})
      add_dependencies(test_launch ${t})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _hil_test_launch_deps)

hil_add_gtest(NAME test_launch_verdict SOURCES test_verdict.cpp LIBS hil_launch_verdict LABELS "unit")
hil_add_gtest(NAME test_launch_plan SOURCES test_plan.cpp LIBS hil_launch_plan LABELS "unit")
hil_add_gtest(NAME test_daq_protocol SOURCES test_daq_protocol.cpp LIBS hil_daq_protocol LABELS "unit")
