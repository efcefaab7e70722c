// QosConfig from YAML: every key parsed, applied to the DataWriterQos /
// DataReaderQos actually created, and every error named by its key.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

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
)", "test");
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
