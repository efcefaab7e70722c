# hil train: offline / online training of the gain tuner and its report.
add_library(hil_train_lib STATIC train.cpp)
hil_target_defaults(hil_train_lib)
target_include_directories(hil_train_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_train_lib PUBLIC hil_sim hil_config hil_fuzzy hil_control yaml-cpp)

add_executable(hil-train main.cpp)
hil_target_defaults(hil-train)
target_link_libraries(hil-train PRIVATE hil_train_lib hil_app CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(hil-train PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
