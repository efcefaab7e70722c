// Every topic of a running rig flows, and with the QoS of the rig's table:
// a probe reader that requests exactly the configured QoS matches every
// writer and receives samples; one that requests a shorter deadline or a
// shorter liveliness lease than configured is refused (requested
// incompatible QoS, naming the policy), which pins the offered deadline and
// lease between the two; a reader joining late still gets the gains
// (TRANSIENT_LOCAL). A per-topic override from --set reaches the processes.

#include <gtest/gtest.h>

#include <fastdds/dds/core/policy/QosPolicies.hpp>

#include "hil/rig/rig.h"
#include "probe.h"
#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

namespace dds = eprosima::fastdds::dds;

class Qos : public RigProcessTest {};

struct AnyReader {
  Topic topic;
  std::function<std::uint64_t()> drain;  // takes what is there, returns samples so far
  std::function<transport::ReaderCounters()> counters;
  std::shared_ptr<void> keep;
};

template <Topic t>
AnyReader make(transport::Participant& p, const transport::QosConfig& q) {
  auto r = std::make_shared<transport::Reader<IdlType<t>>>(p, std::string(topic_name(t)), q);
  auto n = std::make_shared<std::uint64_t>(0);
  AnyReader a;
  a.topic = t;
  a.drain = [r, n] {
    IdlType<t> s;
    while (r->take(s)) ++*n;
    return *n;
  };
  a.counters = [r] { return r->counters(); };
  a.keep = r;
  return a;
}

AnyReader make_reader(Topic t, transport::Participant& p, const transport::QosConfig& q) {
  switch (t) {
    case Topic::sensor_frame: return make<Topic::sensor_frame>(p, q);
    case Topic::plant_truth: return make<Topic::plant_truth>(p, q);
    case Topic::road_sample: return make<Topic::road_sample>(p, q);
    case Topic::plant_state: return make<Topic::plant_state>(p, q);
    case Topic::force_demand: return make<Topic::force_demand>(p, q);
    case Topic::valve_command: return make<Topic::valve_command>(p, q);
    case Topic::gains: return make<Topic::gains>(p, q);
    case Topic::rig_command: return make<Topic::rig_command>(p, q);
    case Topic::rig_status: return make<Topic::rig_status>(p, q);
    case Topic::health: return make<Topic::health>(p, q);
  }
  throw std::logic_error("topic");
}

TEST_F(Qos, EveryTopicFlowsWithConfiguredQos) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  // Two observers: a RunCollector and this test's probe readers.
  const std::vector<std::string> sets = with(loopback(), {domain(153), "mode=realtime", "timing.observers=2",
                                      "timing.status_period_s=0.2", "scenario.duration=4",
                                      "scenario.sim.rate_hz=500", "qos.plant_state.deadline_s=0.03",
                                      "qos.force_demand.depth=4"});
  const RigConfig rig = load_rig(rig_file, sets);
  ASSERT_EQ(rig.transport.interfaces.size(), 1U);
  // The table as the processes see it.
  for (Topic t : {Topic::sensor_frame, Topic::plant_truth, Topic::road_sample, Topic::force_demand,
                  Topic::valve_command}) {
    const auto& q = rig.qos_of(t);
    EXPECT_EQ(q.reliability, transport::Reliability::reliable) << topic_name(t);
    EXPECT_EQ(q.durability, transport::Durability::volatile_) << topic_name(t);
    EXPECT_EQ(q.liveliness, transport::Liveliness::automatic) << topic_name(t);
    ASSERT_TRUE(q.deadline_s.has_value()) << topic_name(t);
    EXPECT_DOUBLE_EQ(*q.deadline_s, 5.0 / 500.0) << topic_name(t);
  }
  EXPECT_DOUBLE_EQ(*rig.qos_of(Topic::plant_state).deadline_s, 0.03);
  EXPECT_EQ(rig.qos_of(Topic::force_demand).depth, 4);
  EXPECT_EQ(rig.qos_of(Topic::plant_state).depth, 8);
  EXPECT_EQ(rig.qos_of(Topic::gains).durability, transport::Durability::transient_local);
  EXPECT_FALSE(rig.qos_of(Topic::gains).deadline_s.has_value());

  transport::Participant probe(rig.participant("qos_probe"));
  std::vector<AnyReader> exact;    // requests exactly the configured QoS: must match and receive
  std::vector<AnyReader> strict;   // requests a shorter deadline / lease: must be refused
  for (const auto& info : kTopics) exact.push_back(make_reader(info.topic, probe, rig.qos_of(info.topic)));
  for (Topic t : {Topic::sensor_frame, Topic::plant_state, Topic::valve_command}) {
    transport::QosConfig q = rig.qos_of(t);
    q.deadline_s = *q.deadline_s * 0.5;
    strict.push_back(make_reader(t, probe, q));
  }
  transport::QosConfig short_lease = rig.qos_of(Topic::force_demand);
  short_lease.lease_duration_s = *short_lease.lease_duration_s * 0.5;
  strict.push_back(make_reader(Topic::force_demand, probe, short_lease));
  transport::QosConfig volatile_gains = rig.qos_of(Topic::gains);
  volatile_gains.durability = transport::Durability::volatile_;
  SupervisionProbe sup(rig, "qos_sup");
  // The rig's first observer: it announces itself, the plant waits for it.
  RunCollector collector(rig, {});
  std::atomic<bool> stop_collector{false};
  std::thread collecting([&] { collector.run(60s, [&] { return !stop_collector.load(); }); });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } join{stop_collector, collecting};

  start_services(rig_file, sets);
  // The second observer: the probe, once every data reader of the configured QoS has matched its writer.
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        for (auto& r : exact) {
          if (info(r.topic).data && r.counters().matched_writers < 1) return false;
        }
        return true;
      },
      60000ms));
  transport::Writer<hil_idl::RigStatus> announce(probe, std::string(topic_name(Topic::rig_status)),
                                                 rig.qos_of(Topic::rig_status));
  hil_idl::RigStatus ready;
  ready.process("qos_probe");
  ready.state(hil_idl::PROCESS_RUNNING);
  ready.detail("observer ready");
  // Until the plant steps (as RunCollector does: one status may miss a late-matching plant).
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        const auto s = sup.last_status("plant");
        if (s && s->frame_seq > 0) return true;
        announce.write(ready);
        std::this_thread::sleep_for(200ms);
        return false;
      },
      40000ms));
  std::this_thread::sleep_for(500ms);
  AnyReader late_gains = make_reader(Topic::gains, probe, rig.qos_of(Topic::gains));
  AnyReader late_volatile_gains = make_reader(Topic::gains, probe, volatile_gains);

  const auto end = std::chrono::steady_clock::now() + 40s;
  while (std::chrono::steady_clock::now() < end && !children_->exited("plant")) {
    for (auto& r : exact) r.drain();
    late_gains.drain();
    late_volatile_gains.drain();
    std::this_thread::sleep_for(20ms);
    children_->wait("plant", 0ms);
  }
  expect_all_exit_cleanly(20000ms);
  for (auto& r : exact) r.drain();
  stop_collector = true;
  collecting.join();
  EXPECT_TRUE(collector.announced());

  for (auto& r : exact) {
    const auto c = r.counters();
    EXPECT_GE(c.subscription_matched, 1U) << topic_name(r.topic) << ": no writer matched the configured QoS";
    EXPECT_EQ(c.requested_incompatible_qos, 0U) << topic_name(r.topic);
    EXPECT_GT(r.drain(), 0U) << topic_name(r.topic) << ": no sample";
    std::cout << "[measured] " << topic_name(r.topic) << ": " << r.drain() << " samples\n";
  }
  for (auto& r : strict) {
    const auto c = r.counters();
    EXPECT_EQ(c.subscription_matched, 0U) << topic_name(r.topic) << ": matched a stricter request";
    EXPECT_GE(c.requested_incompatible_qos, 1U) << topic_name(r.topic);
    const auto expect_policy = r.topic == Topic::force_demand ? dds::LIVELINESS_QOS_POLICY_ID : dds::DEADLINE_QOS_POLICY_ID;
    EXPECT_EQ(c.last_incompatible_policy, static_cast<std::uint32_t>(expect_policy)) << topic_name(r.topic);
  }
  // TRANSIENT_LOCAL: the fixed gains were published once, before this reader existed.
  EXPECT_GE(late_gains.drain(), 1U);
  EXPECT_EQ(late_volatile_gains.drain(), 0U);

  // Health of every process was published with its per-topic deadline counters.
  for (const auto& [name, exe] : services()) {
    const auto h = sup.health(name);
    ASSERT_TRUE(h.has_value()) << name << ": no Health";
    EXPECT_GT(h->rss_bytes(), 0U) << name;
    EXPECT_GE(h->cpu_percent(), 0.0) << name;
    EXPECT_LE(h->compute_p50_ns(), h->compute_p99_ns()) << name;
    EXPECT_LE(h->compute_p99_ns(), h->compute_max_ns()) << name;
    EXPECT_FALSE(h->deadline_missed_offered().empty()) << name;
    EXPECT_FALSE(h->deadline_missed_requested().empty()) << name;
    const auto st = sup.last_status(name);
    ASSERT_TRUE(st.has_value()) << name;
    EXPECT_EQ(st->state, hil_idl::PROCESS_STOPPED) << name;
  }
  const auto plant = sup.health("plant");
  ASSERT_TRUE(plant.has_value());
  EXPECT_GT(plant->cycle_count(), 0U);
  std::cout << "[measured] plant compute per step (realtime, 500 Hz): p50 " << static_cast<double>(plant->compute_p50_ns()) / 1000.0
            << " us, p99 " << static_cast<double>(plant->compute_p99_ns()) / 1000.0 << " us, max " << static_cast<double>(plant->compute_max_ns()) / 1000.0
            << " us (last status window)\n";
}

}  // namespace
}  // namespace hil::rig::test
