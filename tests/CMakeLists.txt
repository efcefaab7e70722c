# Each subdirectory owns its CMakeLists.txt; this file only collects them.
hil_add_child_directories()
