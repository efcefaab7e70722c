# hil-record: the recorder process (hil record); a thin shell around hil_recording.
add_executable(hil-record main.cpp)
hil_target_defaults(hil-record)
target_link_libraries(hil-record PRIVATE hil_recording hil_rig hil_app spdlog::spdlog)
