# hil plot, hil report and hil table, tested through their executables (and hil sim as
# an independent path to the metrics).
if(TARGET hil-plot AND TARGET hil-report AND TARGET hil-sim AND TARGET hil-table)
  hil_add_gtest(NAME test_tools_plot SOURCES test_tools_plot.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
  target_compile_definitions(test_tools_plot PRIVATE
    HIL_PLOT_EXE="$<TARGET_FILE:hil-plot>"
    HIL_REPORT_EXE="$<TARGET_FILE:hil-report>"
    HIL_SIM_EXE="$<TARGET_FILE:hil-sim>"
    HIL_TABLE_EXE="$<TARGET_FILE:hil-table>"
    HIL_TOOLS_PLOT_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(test_tools_plot hil-plot hil-report hil-sim hil-table)

  # docs/results.md is current (opt-in: it fails on every change of the
  # physics or the matrix until the page is regenerated with `hil report`).
  option(HIL_CHECK_RESULTS_PAGE "test that docs/results.md matches configs/report/results.yaml" OFF)
  if(HIL_CHECK_RESULTS_PAGE)
    add_test(NAME results_page_current COMMAND hil-report --check --log-level warn
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(results_page_current PROPERTIES LABELS docs)
  endif()
endif()
