# hil_rig: what every rig service (and hil launch) shares: the rig file
# loader, the topic/QoS table, the service runtime (CLI, logging, stop,
# participant, real-time set-up, RigStatus/Health), input checks, and the
# RunCollector that joins a rig's
# topics back into hil sim's run rows.
add_library(hil_rig
  src/topics.cpp
  src/rig_config.cpp
  src/stats.cpp
  src/inputs.cpp
  src/command_intake.cpp
  src/realtime.cpp
  src/service_runtime.cpp
  src/controller_shell.cpp
  src/run_collector.cpp
  src/fault_injection.cpp
  src/rig_identity.cpp
  src/shutdown_receipts.cpp
  src/cpu_watchdog.cpp)
hil_target_defaults(hil_rig)
target_include_directories(hil_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_rig
  PUBLIC hil_sim hil_config hil_transport hil_app CLI11::CLI11 yaml-cpp
  PRIVATE spdlog::spdlog Threads::Threads)
