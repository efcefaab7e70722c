// QosConfig from YAML: every key parsed, applied to the DataWriterQos /
// DataReaderQos actually created, and every error named by its key.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <iostream>
#include <set>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/messages/CDRMessage.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <memory>
#include <mutex>
#include <thread>

#include "test_util.h"

namespace hil::transport::test {
namespace {

namespace dds = eprosima::fastdds::dds;

Problems problems_of(const std::string& yaml, const std::string& prefix = "") {
  Problems p;
  (void)QosConfig::parse(YAML::Load(yaml), p, prefix);
  return p;
}

bool has_key(const Problems& p, const std::string& key) {
  return std::any_of(p.begin(), p.end(), [&](const Problem& e) { return e.key == key; });
}

std::string dump(const Problems& p) { return format_problems(p, "test"); }

TEST(Qos, DefaultsWithoutKeys) {
  const QosConfig q = QosConfig::from_yaml_string("{}", "test");
  EXPECT_EQ(q, QosConfig{});
  EXPECT_EQ(q.reliability, Reliability::reliable);
  EXPECT_EQ(q.history, History::keep_last);
  EXPECT_EQ(q.depth, 1);
  EXPECT_FALSE(q.deadline_s.has_value());
  EXPECT_FALSE(q.lease_duration_s.has_value());
  EXPECT_FALSE(q.data_sharing.has_value());
  EXPECT_TRUE(q.validate().empty());
}

TEST(Qos, EveryKeyParsed) {
  const QosConfig q = QosConfig::from_yaml_string(R"(
reliability: best_effort
history: keep_last
depth: 7
durability: transient_local
deadline_s: 0.0025
liveliness: manual_by_topic
lease_duration_s: 0.5
data_sharing: off
heartbeat_period_s: 0.25
)", "test");
  EXPECT_DOUBLE_EQ(*q.heartbeat_period_s, 0.25);
  EXPECT_FALSE(QosConfig::from_yaml_string("{heartbeat_period_s: default}", "t").heartbeat_period_s.has_value());
  EXPECT_EQ(q.reliability, Reliability::best_effort);
  EXPECT_EQ(q.depth, 7);
  EXPECT_EQ(q.durability, Durability::transient_local);
  EXPECT_DOUBLE_EQ(*q.deadline_s, 0.0025);
  EXPECT_EQ(q.liveliness, Liveliness::manual_by_topic);
  EXPECT_DOUBLE_EQ(*q.lease_duration_s, 0.5);
  EXPECT_EQ(q.data_sharing, DataSharing::off);

  const QosConfig k = QosConfig::from_yaml_string("{history: keep_all, deadline_s: none, lease_duration_s: infinite}", "t");
  EXPECT_EQ(k.history, History::keep_all);
  EXPECT_FALSE(k.deadline_s.has_value());
  EXPECT_FALSE(k.lease_duration_s.has_value());
}

TEST(Qos, EveryErrorNamed) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  const Case cases[] = {
      {"{reliabilty: reliable}", "reliabilty"},              // unknown key (typo)
      {"{reliability: sometimes}", "reliability"},
      {"{reliability: [reliable]}", "reliability"},
      {"{history: keep_some}", "history"},
      {"{depth: 0}", "depth"},
      {"{depth: -3}", "depth"},
      {"{depth: 1.5}", "depth"},
      {"{depth: many}", "depth"},
      {"{depth: 100001}", "depth"},
      {"{history: keep_all, depth: 4}", "depth"},           // depth means nothing with keep_all
      {"{durability: persistent}", "durability"},          // not supported here
      {"{deadline_s: 0}", "deadline_s"},
      {"{deadline_s: -0.001}", "deadline_s"},
      {"{deadline_s: .inf}", "deadline_s"},
      {"{deadline_s: fast}", "deadline_s"},
      {"{deadline_s: 1.0e-9}", "deadline_s"},
      {"{liveliness: manual}", "liveliness"},
      {"{lease_duration_s: 0}", "lease_duration_s"},
      {"{lease_duration_s: none}", "lease_duration_s"},     // the word is 'infinite'
      {"{liveliness: manual_by_topic}", "lease_duration_s"},  // manual needs a finite lease
      {"{data_sharing: on}", "data_sharing"},
      {"{heartbeat_period_s: 0}", "heartbeat_period_s"},
      {"{heartbeat_period_s: 0.0001}", "heartbeat_period_s"},  // below 1 ms
      {"{heartbeat_period_s: .inf}", "heartbeat_period_s"},
      {"{heartbeat_period_s: none}", "heartbeat_period_s"},    // the word is 'default'
  };
  for (const auto& c : cases) {
    const Problems p = problems_of(c.yaml);
    EXPECT_TRUE(has_key(p, c.key)) << c.yaml << " ->\n" << dump(p);
    EXPECT_EQ(p.size(), 1U) << c.yaml << " ->\n" << dump(p);
    EXPECT_THROW((void)QosConfig::from_yaml_string(c.yaml, "t"), hil::ConfigError) << c.yaml;
  }
}

TEST(Qos, AllProblemsAtOnceWithPrefixAndWhere) {
  const Problems p = problems_of("{reliability: x, depth: 0, deadline_s: -1, bogus: 1}", "topics.plant_state.qos.");
  EXPECT_EQ(p.size(), 4U) << dump(p);
  EXPECT_TRUE(has_key(p, "topics.plant_state.qos.reliability"));
  EXPECT_TRUE(has_key(p, "topics.plant_state.qos.depth"));
  EXPECT_TRUE(has_key(p, "topics.plant_state.qos.deadline_s"));
  EXPECT_TRUE(has_key(p, "topics.plant_state.qos.bogus"));
  try {
    (void)QosConfig::from_yaml_string("{depth: 0, reliability: x}", "rig.yaml");
    FAIL() << "no throw";
  } catch (const hil::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rig.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("depth"), std::string::npos) << what;
    EXPECT_NE(what.find("reliability"), std::string::npos) << what;
    EXPECT_EQ(e.problems().size(), 2U);
  }
}

TEST(Qos, NotAMapOrNotYaml) {
  EXPECT_TRUE(has_key(problems_of("[1, 2]", "topics.x.qos."), "topics.x.qos"));
  EXPECT_TRUE(has_key(problems_of("reliable"), "qos"));
  EXPECT_THROW((void)QosConfig::from_yaml_string("{reliability: [", "t"), hil::ConfigError);
  // Empty / null node: defaults.
  EXPECT_TRUE(problems_of("").empty());
}

TEST(Qos, ValidateOnCodeBuiltConfig) {
  QosConfig q;
  q.depth = 0;
  q.deadline_s = -1.0;
  q.lease_duration_s = 0.0;
  const Problems p = q.validate();
  EXPECT_TRUE(has_key(p, "depth"));
  EXPECT_TRUE(has_key(p, "deadline_s"));
  EXPECT_TRUE(has_key(p, "lease_duration_s"));
}

TEST(Qos, ToDuration) {
  EXPECT_EQ(to_duration(std::nullopt), eprosima::fastrtps::c_TimeInfinite);
  const auto d = to_duration(1.25);
  EXPECT_EQ(d.seconds, 1);
  EXPECT_EQ(d.nanosec, 250000000U);
  const auto e = to_duration(0.002);
  EXPECT_EQ(e.seconds, 0);
  EXPECT_EQ(e.nanosec, 2000000U);
  const auto f = to_duration(0.9999999999);  // rounds up into the next second
  EXPECT_EQ(f.seconds, 1);
  EXPECT_EQ(f.nanosec, 0U);
}

class QosDds : public DdsTest {};

TEST_F(QosDds, AppliedToWriterAndReader) {
  const QosConfig q = QosConfig::from_yaml_string(R"(
reliability: reliable
history: keep_last
depth: 500
durability: transient_local
deadline_s: 0.002
liveliness: manual_by_topic
lease_duration_s: 0.3
data_sharing: off
heartbeat_period_s: 0.05
)", "test");
  {
    Participant p(loopback(102, "qos"));
    Writer<hil_idl::PlantState> w(p, "hil/plant_state", q);
    Reader<hil_idl::PlantState> r(p, "hil/plant_state", q);
    note_shm();

    const dds::DataWriterQos wq = w.native()->get_qos();
    EXPECT_EQ(wq.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(wq.history().kind, dds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(wq.history().depth, 500);
    EXPECT_GE(wq.resource_limits().max_samples_per_instance, 500);  // raised from Fast DDS's 400
    EXPECT_EQ(wq.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(wq.deadline().period, eprosima::fastrtps::Duration_t(0, 2000000));
    EXPECT_EQ(wq.liveliness().kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(wq.liveliness().lease_duration, eprosima::fastrtps::Duration_t(0, 300000000));
    EXPECT_EQ(wq.liveliness().announcement_period, eprosima::fastrtps::Duration_t(0, 100000000));
    EXPECT_EQ(wq.data_sharing().kind(), dds::OFF);
    EXPECT_EQ(wq.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 50000000));

    const dds::DataReaderQos rq = r.native()->get_qos();
    EXPECT_EQ(rq.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(rq.history().kind, dds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(rq.history().depth, 500);
    EXPECT_EQ(rq.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(rq.deadline().period, eprosima::fastrtps::Duration_t(0, 2000000));
    EXPECT_EQ(rq.liveliness().kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(rq.liveliness().lease_duration, eprosima::fastrtps::Duration_t(0, 300000000));
    EXPECT_EQ(rq.data_sharing().kind(), dds::OFF);

    // The other direction of every enum.
    const QosConfig b = QosConfig::from_yaml_string("{reliability: best_effort, history: keep_all, data_sharing: auto}", "t");
    Writer<hil_idl::RoadSample> w2(p, "hil/road_sample", b);
    Reader<hil_idl::RoadSample> r2(p, "hil/road_sample", b);
    EXPECT_EQ(w2.native()->get_qos().reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(w2.native()->get_qos().history().kind, dds::KEEP_ALL_HISTORY_QOS);
    EXPECT_EQ(w2.native()->get_qos().durability().kind, dds::VOLATILE_DURABILITY_QOS);
    EXPECT_EQ(w2.native()->get_qos().deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(w2.native()->get_qos().liveliness().kind, dds::AUTOMATIC_LIVELINESS_QOS);
    EXPECT_EQ(w2.native()->get_qos().data_sharing().kind(), dds::AUTO);
    // No heartbeat_period_s: the base QoS's (Fast DDS's 3 s) stays.
    EXPECT_EQ(w2.native()->get_qos().reliable_writer_qos().times.heartbeatPeriod,
              dds::DataWriterQos().reliable_writer_qos().times.heartbeatPeriod);
    EXPECT_EQ(r2.native()->get_qos().reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(r2.native()->get_qos().history().kind, dds::KEEP_ALL_HISTORY_QOS);

    const QosConfig m = QosConfig::from_yaml_string("{liveliness: manual_by_participant, lease_duration_s: 2}", "t");
    Writer<hil_idl::Gains> w3(p, "hil/gains", m);
    EXPECT_EQ(w3.native()->get_qos().liveliness().kind, dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS);
    EXPECT_EQ(w3.native()->get_qos().liveliness().lease_duration, eprosima::fastrtps::Duration_t(2, 0));
    EXPECT_TRUE(p.assert_liveliness());

    // An invalid QosConfig built in code is refused before DDS sees it.
    QosConfig bad;
    bad.depth = 0;
    EXPECT_THROW((Writer<hil_idl::Gains>(p, "hil/gains2", bad)), hil::ConfigError);
    EXPECT_THROW((Reader<hil_idl::Gains>(p, "hil/gains2", bad)), hil::ConfigError);
  }
}

/// A writer whose transport loses the first sending of its samples with
/// sequence numbers [first_sn, last_sn] (a full socket buffer at a starved
/// reader, as on a loaded machine), as raw Fast DDS over the test shim
/// transport on 127.0.0.1, with the QoS `q` applied by to_writer_qos.
/// Picked by the DATA submessage's writer id and sequence number, not by
/// counting messages: a loaded machine interleaves other DATA (builtin
/// writers) and repairs among them, which moved a count-based window off the
/// tail (seen with a CPU hog beside the suite).
class LossyWriter {
 public:
  LossyWriter(std::uint32_t domain, const QosConfig& q, std::int64_t first_sn, std::int64_t last_sn) {
    auto shim = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    shim->interfaceWhiteList = {"127.0.0.1"};
    shim->maxInitialPeersRange = 100;
    // The shim calls this with msg.pos at the DATA submessage's body:
    // extraFlags, octetsToInlineQos, readerId, writerId, writerSN.
    shim->drop_data_messages_filter_ = [this, first_sn, last_sn](eprosima::fastrtps::rtps::CDRMessage_t& msg) {
      namespace rtps = eprosima::fastrtps::rtps;
      const std::uint32_t body = msg.pos;
      rtps::EntityId_t writer_id;
      rtps::SequenceNumber_t sn;
      msg.pos += 8;
      const bool ok = rtps::CDRMessage::readEntityId(&msg, &writer_id) && rtps::CDRMessage::readSequenceNumber(&msg, &sn);
      msg.pos = body;
      const bool user_writer = (writer_id.value[3] & 0xC0) == 0;  // entityKind: not builtin, not vendor
      const std::int64_t n = static_cast<std::int64_t>(sn.to64long());
      if (!ok || !user_writer || n < first_sn || n > last_sn) return false;
      std::lock_guard<std::mutex> lock(mu_);
      if (!dropped_sns_.insert(n).second) return false;  // its repair goes through
      return true;
    };
    dds::DomainParticipantQos pq;
    pq.name("lossy_writer");
    pq.transport().use_builtin_transports = false;
    pq.transport().user_transports.push_back(shim);
    eprosima::fastrtps::rtps::Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    pq.wire_protocol().builtin.initialPeersList.push_back(peer);
    pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {0, 200000000};
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain, pq);
    type_ = dds::TypeSupport(new TopicTraits<hil_idl::PlantState>::PubSubType());
    type_.register_type(participant_);
    topic_ = participant_->create_topic("hil/plant_state", type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    writer_ = publisher_->create_datawriter(topic_, to_writer_qos(q, dds::DataWriterQos()));
  }
  ~LossyWriter() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  LossyWriter(const LossyWriter&) = delete;
  LossyWriter& operator=(const LossyWriter&) = delete;
  dds::DataWriter* writer() const { return writer_; }
  int dropped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return static_cast<int>(dropped_sns_.size());
  }
  bool wait_for_matched(std::chrono::nanoseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    dds::PublicationMatchedStatus st;
    while (std::chrono::steady_clock::now() < until) {
      if (writer_->get_publication_matched_status(st) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
          st.current_count >= 1) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  mutable std::mutex mu_;
  std::set<std::int64_t> dropped_sns_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::TypeSupport type_;
  dds::Topic* topic_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
};

/// The frame sequence numbers `reader` takes within `window`.
std::set<std::uint64_t> frame_seqs_taken_within(Reader<hil_idl::PlantState>& reader, std::chrono::milliseconds window) {
  std::set<std::uint64_t> got;
  hil_idl::PlantState s;
  const auto until = std::chrono::steady_clock::now() + window;
  while (std::chrono::steady_clock::now() < until) {
    while (reader.take(s)) got.insert(s.stamp().frame_seq());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return got;
}

TEST_F(QosDds, HeartbeatPeriodRepairsATailLostInTransportWithinTheShutdownBudget) {
  // The last 20 of 300 samples are lost on their first way out: nothing
  // later tells the reader of the gap but the writer's heartbeat. With the
  // rig's 0.1 s heartbeat the writer's wait for acknowledgements (what a
  // rig process does before it exits, ServiceRuntime) ends well inside its
  // 2 s budget and the reader has every sample, even where a starved
  // reader's socket loses more. The control has a heartbeat far longer than
  // the budget (10 s; Fast DDS's default is 3 s, QosDds.AppliedToWriterAndReader
  // checks it stays when unset): the tail stays lost and unacknowledged, so
  // it is the heartbeat that repairs it.
  for (const bool rig_heartbeat : {true, false}) {
    QosConfig q;
    q.reliability = Reliability::reliable;
    q.depth = 1000;
    q.data_sharing = DataSharing::off;
    q.heartbeat_period_s = rig_heartbeat ? 0.1 : 10.0;
    Participant rp(loopback(121, rig_heartbeat ? "lossy_reader_a" : "lossy_reader_b", TransportKind::udp));
    Reader<hil_idl::PlantState> reader(rp, "hil/plant_state", q);
    LossyWriter lossy(121, q, 281, 300);  // sequence numbers start at 1: samples 280..299
    ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(lossy.wait_for_matched(kMatchTimeout));
    // The match's own exchange (the writer's initial heartbeat 12 ms after
    // it, the reader's preemptive ACKNACK and its answer) over before the
    // samples go: on a starved machine it came after them and repaired the
    // control's tail.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    for (int i = 0; i < 300; ++i) {
      hil_idl::PlantState s;
      s.stamp().frame_seq(static_cast<std::uint64_t>(i));
      ASSERT_TRUE(lossy.writer()->write(&s));
    }
    const auto t0 = std::chrono::steady_clock::now();
    const bool acked = lossy.writer()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0)) ==
                       eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // What has arrived by now (a repaired sample is in the reader's history
    // when the writer sees its acknowledgement).
    const std::set<std::uint64_t> got = frame_seqs_taken_within(reader, std::chrono::milliseconds(200));
    EXPECT_EQ(lossy.dropped(), 20) << "the shim dropped what it was told to";
    if (rig_heartbeat) {
      EXPECT_TRUE(acked) << "not acknowledged within 2 s";
      EXPECT_LT(waited_s, 1.5);
      EXPECT_EQ(got.size(), 300U) << "the tail was not repaired";
      std::cout << "[measured] 20 lost samples repaired and acknowledged in " << waited_s << " s (heartbeat 0.1 s)\n";
    } else {
      EXPECT_FALSE(acked) << "a 10 s heartbeat repaired within 2 s: the test shows nothing";
      EXPECT_LE(got.size(), 280U);
      EXPECT_TRUE(std::none_of(got.begin(), got.end(), [](std::uint64_t seq) { return seq >= 280; }))
          << "part of the tail arrived without a heartbeat";
    }
  }
}

TEST_F(QosDds, DeepWriterHistoryRepairsALossMidStreamAtTheRigRate) {
  // At the rig's 1 kHz, a reader that lost samples in transport asks for them
  // at the writer's next heartbeat (0.1 s: about 100 samples later). A writer
  // that keeps 8 samples (timing.depth) has dropped them by then and the
  // reader is told they are gone: lost for good. One that keeps
  // timing.observer_depth (1024) sends them again: what the rig's writers do
  // for its observers (RigConfig::writer_qos_of). The reader is an
  // observer's (depth 4096, as observer_qos).
  for (const std::int32_t writer_depth : {1024, 8}) {
    QosConfig wq;
    wq.reliability = Reliability::reliable;
    wq.depth = writer_depth;
    wq.data_sharing = DataSharing::off;
    wq.heartbeat_period_s = 0.1;
    QosConfig rq = wq;
    rq.depth = 4096;
    Participant rp(loopback(122, writer_depth > 8 ? "deep_history_reader" : "shallow_history_reader",
                            TransportKind::udp));
    Reader<hil_idl::PlantState> reader(rp, "hil/plant_state", rq);
    LossyWriter lossy(122, wq, 101, 120);  // sequence numbers start at 1: samples 100..119
    ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(lossy.wait_for_matched(kMatchTimeout));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the match's own exchange first
    constexpr int kSamples = 400;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kSamples; ++i) {
      std::this_thread::sleep_until(start + std::chrono::milliseconds(i));  // 1 kHz
      hil_idl::PlantState s;
      s.stamp().frame_seq(static_cast<std::uint64_t>(i));
      ASSERT_TRUE(lossy.writer()->write(&s));
    }
    (void)lossy.writer()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    const std::set<std::uint64_t> got = frame_seqs_taken_within(reader, std::chrono::milliseconds(300));
    EXPECT_EQ(lossy.dropped(), 20) << "the shim dropped what it was told to";
    const auto lost = static_cast<int>(kSamples - got.size());
    if (writer_depth > 8) {
      EXPECT_EQ(lost, 0) << "a deep writer history did not repair the loss";
    } else {
      // Samples 100..119 went out 0.28 s or more before the last write; with
      // a 0.1 s heartbeat at most the ones still among the last 8 could come back.
      EXPECT_GE(lost, 12) << "a writer keeping 8 samples repaired a loss 100 samples old: the test shows nothing";
      EXPECT_EQ(got.count(kSamples - 1), 1U) << "the stream after the loss went on";
      for (std::uint64_t seq = 0; seq < kSamples; ++seq) {
        if (seq < 100 || seq > 119) {
          EXPECT_EQ(got.count(seq), 1U) << "sample " << seq << " was not among the dropped";
        }
      }
    }
    std::cout << "[measured] writer depth " << writer_depth << ": " << lost << " of " << lossy.dropped()
              << " samples lost in transport stayed lost\n";
  }
}

TEST_F(QosDds, UdpTransportTurnsDataSharingOff) {
  Participant p(loopback(118, "qos_udp", TransportKind::udp));
  QosConfig q;
  q.data_sharing = DataSharing::automatic;
  Writer<hil_idl::Gains> w(p, "hil/gains", q);
  Reader<hil_idl::Gains> r(p, "hil/gains", q);
  EXPECT_EQ(w.native()->get_qos().data_sharing().kind(), dds::OFF);
  EXPECT_EQ(r.native()->get_qos().data_sharing().kind(), dds::OFF);
  note_shm();
}

}  // namespace
}  // namespace hil::transport::test
