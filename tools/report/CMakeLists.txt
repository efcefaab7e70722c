# hil report: the results matrix run in process, written as docs/results.md.
add_executable(hil-report main.cpp matrix.cpp page.cpp sweep_figure.cpp)
hil_target_defaults(hil-report)
target_link_libraries(hil-report PRIVATE hil_plot_figures hil_sim hil_app CLI11::CLI11 yaml-cpp Threads::Threads)
