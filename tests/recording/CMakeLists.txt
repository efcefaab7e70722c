# hil_recording: the session file, exports, comparison rule (unit), and the
# recorder, replayer and comparison end to end with the build's binaries
# (integration; DDS domains 250..299, see test_support.h).
hil_add_gtest(NAME test_recording
  SOURCES test_session.cpp
  LIBS hil_recording SQLite::SQLite3
  LABELS "unit")
target_compile_definitions(test_recording PRIVATE HIL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

hil_add_gtest(NAME test_recording_dds
  SOURCES test_record_dds.cpp test_rig_session.cpp test_replay.cpp test_bag_cli.cpp
  LIBS hil_recording hil_rig SQLite::SQLite3
  LABELS "integration;dds")
target_compile_definitions(test_recording_dds PRIVATE HIL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
# The binaries the tests run (checked once every directory is configured).
function(_hil_test_recording_deps)
  foreach(t hil-record hil-bag hil-replay hil-plant hil-ingest hil-force-controller hil-valve-controller hil-tuner)
    if(TARGET ${t})
      add_dependencies(test_recording_dds ${t})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _hil_test_recording_deps)
