# hil_add_gtest(NAME name SOURCES a.cpp b.cpp LIBS hil_x ... [LABELS unit] [SERIAL])
# SERIAL: its tests run alone (RUN_SERIAL), for tests that assert a real-time
# rig keeps its deadlines and so must not share two cores with other rigs.
# One GoogleTest executable, registered with CTest test by test so `ctest -j`
# spreads them over the cores.
include(GoogleTest)
function(hil_add_gtest)
  cmake_parse_arguments(T "SERIAL" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  hil_target_defaults(${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Header-only helpers every test may include (child_process.h).
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  # A ;-list would be split into separate PROPERTIES arguments (only the first
  # label would stick): escape it so LABELS receives the whole list.
  string(REPLACE ";" "\\;" _labels "${T_LABELS}")
  set(_serial FALSE)
  if(T_SERIAL)
    set(_serial TRUE)
  endif()
  gtest_discover_tests(${T_NAME} PROPERTIES LABELS "${_labels}" RUN_SERIAL ${_serial} DISCOVERY_TIMEOUT 60)
endfunction()
