# hil_add_gtest(NAME name SOURCES a.cpp b.cpp LIBS hil_x ... [LABELS unit] [SERIAL]
#               [SERIAL_MATCHING regex])
# SERIAL: its tests run alone (RUN_SERIAL), for tests that assert a real-time
# rig keeps its deadlines and so must not share two cores with other rigs.
# SERIAL_MATCHING: only the tests whose names match run alone (a benchmark
# that runs SCHED_FIFO threads flat out starves whatever runs beside it).
# One GoogleTest executable, registered with CTest test by test so `ctest -j`
# spreads them over the cores.
include(GoogleTest)
function(hil_add_gtest)
  cmake_parse_arguments(T "SERIAL" "NAME;SERIAL_MATCHING" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  hil_target_defaults(${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Header-only helpers every test may include (child_process.h).
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  # LABELS and RUN_SERIAL are set by a script of our own that CTest includes
  # after the discovered tests, not through gtest_discover_tests(PROPERTIES):
  # CMake 3.25 re-splits those on every ';', escaped or not, so
  # LABELS "integration;dds" RUN_SERIAL TRUE became LABELS integration and
  # RUN_SERIAL was silently lost (two real-time rig tests then ran side by
  # side on two cores and missed their leases in CI).
  set(_serial FALSE)
  if(T_SERIAL)
    set(_serial TRUE)
  endif()
  set(_props "${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_properties.cmake")
  file(WRITE "${_props}"
       "foreach(_t IN LISTS ${T_NAME}_TESTS)\n"
       "  set(_serial ${_serial})\n"
       "  if(NOT \"${T_SERIAL_MATCHING}\" STREQUAL \"\" AND _t MATCHES \"${T_SERIAL_MATCHING}\")\n"
       "    set(_serial TRUE)\n"
       "  endif()\n"
       "  set_tests_properties(\"\${_t}\" PROPERTIES LABELS \"${T_LABELS}\" RUN_SERIAL \${_serial})\n"
       "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_props}")
endfunction()
