hil_add_gtest(NAME test_ingest SOURCES test_ingest.cpp LIBS hil_ingest)
