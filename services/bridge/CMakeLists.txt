# hil-bridge: the plant's place in the rig, mapped onto the DAQ's UDP protocol
# (hil_daq_protocol from services/daq; deploy/daq-protocol.md).
add_executable(hil-bridge main.cpp)
hil_target_defaults(hil-bridge)
target_link_libraries(hil-bridge PRIVATE hil_rig hil_daq_protocol spdlog::spdlog Threads::Threads)
