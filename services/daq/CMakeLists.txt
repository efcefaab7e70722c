# The rig's data-acquisition unit (DAQ): its UDP protocol (deploy/daq-protocol.md)
# as a small library, shared by both ends of the link, and hil-daq-standin, a
# stand-in unit that runs the simulated plant (hil::sim::PlantStep) behind it.
# hil-bridge (services/bridge) is the rig's end of the link.
add_library(hil_daq_protocol src/protocol.cpp src/udp.cpp)
hil_target_defaults(hil_daq_protocol)
target_include_directories(hil_daq_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_daq_protocol PUBLIC hil_core)

add_executable(hil-daq-standin standin.cpp)
hil_target_defaults(hil-daq-standin)
target_link_libraries(hil-daq-standin PRIVATE hil_daq_protocol hil_rig hil_app CLI11::CLI11 spdlog::spdlog)
