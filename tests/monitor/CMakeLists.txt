# hil_monitor and `hil monitor`: unit tests (no rig), the real rig under the
# monitor (multi-process, real-time mode, loopback, DDS domains 170-179), and
# the page in headless Chromium (skipped where chromium or tools/web's npm
# packages are absent).
if(TARGET hil_monitor)
  hil_add_gtest(NAME test_monitor_unit SOURCES test_monitor_unit.cpp test_loop_join.cpp LIBS hil_monitor LABELS "unit;dds")
endif()

set(_hil_rig_exes hil-monitor hil-plant hil-ingest hil-force-controller hil-valve-controller hil-tuner)
set(_hil_have_rig TRUE)
foreach(t IN LISTS _hil_rig_exes)
  if(NOT TARGET ${t})
    set(_hil_have_rig FALSE)
  endif()
endforeach()

if(_hil_have_rig)
  foreach(name test_monitor_rig test_monitor_page)
    hil_add_gtest(NAME ${name} SOURCES ${name}.cpp LIBS hil_monitor nlohmann_json::nlohmann_json
                  LABELS "integration;dds" SERIAL)
    target_compile_definitions(${name} PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
    add_dependencies(${name} ${_hil_rig_exes})
  endforeach()
endif()
