# hil-monitor: `hil monitor`, the live view of a running rig (terminal, JSON
# snapshots, --fail-on thresholds, a summary file, and a page served with
# cpp-httplib from tools/web).
add_executable(hil-monitor main.cpp http_server.cpp)
hil_target_defaults(hil-monitor)
# cpp-httplib: Debian's libcpp-httplib-dev is a compiled library (split
# header) described by pkg-config; the page's files are served from the
# source tree (or --web-root).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIL_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_compile_definitions(hil-monitor PRIVATE HIL_WEB_DIR="${PROJECT_SOURCE_DIR}/tools/web")
target_link_libraries(hil-monitor PRIVATE hil_monitor hil_app CLI11::CLI11 spdlog::spdlog Threads::Threads
  PkgConfig::HIL_HTTPLIB)
