# The fuzz campaigns of hil fuzz, short (a few thousand inputs per parser;
# the 10^6-input runs are `hil fuzz --inputs 1000000`, see docs/performance.md),
# and the mutator and the campaign's classification on their own.
hil_add_gtest(NAME test_fuzz
  SOURCES test_fuzz.cpp
  LIBS hil_fuzz
  LABELS "unit")
