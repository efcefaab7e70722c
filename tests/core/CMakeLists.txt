# hil_core: the plain value types and definitions every library shares.
hil_add_gtest(NAME test_core SOURCES test_percentile.cpp LIBS hil_core LABELS "unit")
