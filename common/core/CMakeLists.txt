# Plain value types shared by every library, service and tool (header-only).
add_library(hil_core INTERFACE)
target_include_directories(hil_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(hil_core INTERFACE cxx_std_20)
