# hil-ingest: a thin shell around common/ (see main.cpp); everything shared is in hil_rig.
add_executable(hil-ingest main.cpp)
hil_target_defaults(hil-ingest)
target_link_libraries(hil-ingest PRIVATE hil_rig spdlog::spdlog)
