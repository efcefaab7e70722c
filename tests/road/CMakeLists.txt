hil_add_gtest(NAME test_road
  SOURCES test_profiles.cpp test_params.cpp test_table.cpp test_iso8608.cpp
  LIBS hil_road hil_test_support)
