hil_add_gtest(NAME test_transport
  SOURCES
    test_convert.cpp
    test_idl_text.cpp
    test_qos.cpp
    test_participant_config.cpp
    test_roundtrip.cpp
    test_status.cpp
    test_transports.cpp
    test_lockstep.cpp
    test_alloc.cpp
    test_shm_sweep.cpp
  LIBS hil_transport yaml-cpp
  LABELS "unit;dds")
