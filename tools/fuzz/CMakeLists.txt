# hil fuzz: seeded mutation campaigns over the scenario loader, the rig loader
# and the session reader (issue 20). The library is shared with tests/fuzz.
add_library(hil_fuzz src/mutator.cpp src/campaign.cpp)
hil_target_defaults(hil_fuzz)
target_include_directories(hil_fuzz PUBLIC include)
target_link_libraries(hil_fuzz PUBLIC hil_config hil_recording hil_rig)

add_executable(hil-fuzz main.cpp)
hil_target_defaults(hil-fuzz)
target_link_libraries(hil-fuzz PRIVATE hil_fuzz hil_app CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(hil-fuzz PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
