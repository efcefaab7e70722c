# hil_transport: the one thin layer over Fast DDS 2.9.1 (DDS API): participant,
# typed writer/reader, QoS from YAML, listeners and counters, conversions
# between hil/core/signals.h and the IDL types, the embedded IDL texts.
add_library(hil_transport
  src/cdr.cpp
  src/convert.cpp
  src/discovery.cpp
  src/discovery_server.cpp
  src/endpoint.cpp
  src/idl_text.cpp
  src/participant.cpp
  src/qos.cpp
  src/shm.cpp
  src/shm_sweep.cpp
  src/types.cpp
  src/waiter.cpp)
target_include_directories(hil_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_transport
  PUBLIC hil_core hil_idl fastrtps fastcdr yaml-cpp
  PRIVATE spdlog::spdlog)
hil_target_defaults(hil_transport)
