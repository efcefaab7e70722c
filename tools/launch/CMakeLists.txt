# hil-launch: start, supervise and stop every process of a rig; collect its run.
# The run's result from what happened (DDS-free, unit-tested).
add_library(hil_launch_verdict verdict.cpp)
hil_target_defaults(hil_launch_verdict)
target_include_directories(hil_launch_verdict PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# What a launch starts, from the rig file and the command line (DDS-free, unit-tested).
add_library(hil_launch_plan plan.cpp)
hil_target_defaults(hil_launch_plan)
target_include_directories(hil_launch_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_launch_plan PUBLIC hil_rig PRIVATE hil_recording)

add_executable(hil-launch main.cpp run_phases.cpp summary.cpp supervisor.cpp observer.cpp)
hil_target_defaults(hil-launch)
target_link_libraries(hil-launch PRIVATE hil_launch_plan hil_launch_verdict hil_rig hil_recording hil_sim hil_app hil_transport CLI11::CLI11 spdlog::spdlog Threads::Threads)

# hil-discovery-server: a rig's Fast DDS discovery server (knows the rig's
# types, unlike fast-discovery-server; see discovery_server.cpp).
add_executable(hil-discovery-server discovery_server.cpp)
hil_target_defaults(hil-discovery-server)
target_link_libraries(hil-discovery-server PRIVATE hil_rig hil_app hil_transport CLI11::CLI11 spdlog::spdlog)
