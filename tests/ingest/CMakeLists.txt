hil_add_gtest(NAME test_ingest SOURCES test_ingest.cpp test_plausibility.cpp LIBS hil_ingest)
