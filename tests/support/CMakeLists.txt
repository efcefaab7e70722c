# Helpers shared by test programs (one copy, linked where needed).
# alloc_counter replaces the global operator new to count heap allocations.
add_library(hil_test_support OBJECT alloc_counter.cpp)
hil_target_defaults(hil_test_support)
target_include_directories(hil_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
