#pragma once
// Shared helpers of the transport tests.
//
// DDS domain ids: every TEST uses its own (ctest -j runs each TEST in its
// own process, in parallel), all in 101..130:
//   101 RoundTrip.EveryTypeBitIdentical      102 Qos.AppliedToWriterAndReader
//   103 Deadline.WriterStopsCountsMisses     104 Deadline.OfferedLongerThanRequestedIsIncompatible
//   105 Liveliness.ManualByTopicNotAsserted  106 Liveliness.WriterParticipantDestroyed
//   107 Transport.UdpOnlyCommunicates        108 Transport.ShmOnlyCommunicates
//   109 Profiles.ShmProfileLoadsAndCommunicates 110 Profiles.UdpProfilesLoadAndCommunicate
//   111 Profiles.DiscoveryServerClient       112 Profiles.BadProfileFailsLoudly
//   113 Lockstep.PingPongKeepsFrameStamps    114 Lockstep.WaiterWaitAll
//   115 Reader.CallbackHandsSamplesOver      116 Reader.TakeLatestAndInterrupt
//   117 Participant.EntitiesDeletedInAnyOrder 118 QosDds.UdpTransportTurnsDataSharingOff
//   119 Alloc.CyclicPathAllocatesNothingOnCallerThread 120 Alloc.WaiterAllocatesNothingOnCallerThread
//   121 QosDds.HeartbeatPeriodRepairsATailLostInTransportWithinTheShutdownBudget

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "hil/transport/transport.h"

namespace hil::transport::test {

using namespace std::chrono_literals;

inline constexpr auto kMatchTimeout = 10s;
inline constexpr auto kDataTimeout = 5s;

/// A participant config that stays on this host: shared memory and/or UDP
/// on 127.0.0.1 only, unicast discovery to 127.0.0.1.
inline ParticipantConfig loopback(std::uint32_t domain, const std::string& name,
                                  TransportKind kind = TransportKind::builtin) {
  ParticipantConfig c;
  c.domain_id = domain;
  c.name = name;
  c.transport = kind;
  if (kind != TransportKind::shm) {
    c.interfaces = {"127.0.0.1"};
    c.initial_peers = {"127.0.0.1"};
    c.initial_peers_range = 100;  // the whole binary in one process creates ~40 participants
  }
  return c;
}

/// CDR bytes of a sample: two samples with equal bytes are bit-identical in
/// every field.
template <class T, class P = typename TopicTraits<T>::PubSubType>
std::vector<std::uint8_t> cdr_bytes(const T& sample) {
  P type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<T*>(&sample), &payload));
  return {payload.data, payload.data + payload.length};
}

/// Base fixture: turns intraprocess delivery off (so two participants of
/// this process really go through shared memory / UDP), and checks at the
/// end that every Fast DDS file in /dev/shm this process had open is gone.
class DdsTest : public ::testing::Test {
 protected:
  void SetUp() override { set_intraprocess_delivery(false); }

  /// Call while participants are alive: remembers the /dev/shm files this
  /// process uses now.
  void note_shm() {
    for (auto& f : fastdds_shm_files_of_this_process()) ours_.insert(f);
  }

  void TearDown() override {
    // Every participant of the test body is destroyed by now.
    for (const auto& name : ours_) {
      EXPECT_FALSE(std::filesystem::exists("/dev/shm/" + name)) << "left in /dev/shm: " << name;
    }
    EXPECT_TRUE(fastdds_shm_files_of_this_process().empty());
  }

  std::set<std::string> ours_;
};

}  // namespace hil::transport::test
