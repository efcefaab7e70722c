hil_add_gtest(NAME test_metrics
  SOURCES test_wk_filter.cpp test_ride_metrics.cpp
  LIBS hil_metrics hil_test_support)
