# hil-daq-standin: a stand-in data-acquisition unit that runs the simulated
# plant (hil::sim::PlantStep) behind the DAQ protocol (common/daq).
# hil-bridge (services/bridge) is the rig's end of the link.
add_executable(hil-daq-standin standin.cpp)
hil_target_defaults(hil-daq-standin)
target_link_libraries(hil-daq-standin PRIVATE hil_daq_protocol hil_rig hil_app CLI11::CLI11 spdlog::spdlog)
