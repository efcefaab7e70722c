# hil_daq_protocol: the binary UDP protocol of the rig's data-acquisition unit
# (deploy/daq-protocol.md), shared by both ends of the link: hil-bridge
# (services/bridge) and hil-daq-standin (services/daq). Plain C++ over the
# core signals; no DDS.
add_library(hil_daq_protocol src/protocol.cpp src/udp.cpp)
hil_target_defaults(hil_daq_protocol)
target_include_directories(hil_daq_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_daq_protocol PUBLIC hil_core)
