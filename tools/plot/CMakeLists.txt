# hil plot: PNG figures from run CSVs through gnuplot.
# hil_plot_figures is tool-side code shared with tools/report (figures for
# docs/results.md); it is not a common/ library.
add_library(hil_plot_figures STATIC figures.cpp process.cpp)
hil_target_defaults(hil_plot_figures)
target_include_directories(hil_plot_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_plot_figures PUBLIC hil_sim PRIVATE spdlog::spdlog)

add_executable(hil-plot main.cpp)
hil_target_defaults(hil-plot)
target_link_libraries(hil-plot PRIVATE hil_plot_figures hil_app CLI11::CLI11)
