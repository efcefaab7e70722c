// The lockstep path: wait-with-timeout + take, the Waiter over several
// readers, the on-data callback, take_latest, interrupt, and endpoint /
// participant destruction in any order.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "test_util.h"

namespace hil::transport::test {
namespace {

using Clock = std::chrono::steady_clock;

class Lockstep : public DdsTest {};

// The rig's lockstep in miniature: "plant" publishes frame k and waits for
// the "controller"'s command for frame k before publishing k+1.
/// One lockstep run of `steps` frames over `topic_suffix` topics with `q`.
/// @return sorted round-trip times [ns]
std::vector<std::int64_t> ping_pong(Participant& plant, Participant& ctrl, const std::string& suffix,
                                    const QosConfig& q, std::uint64_t steps) {
  Writer<hil_idl::SensorFrame> frame_w(plant, "hil/sensor_frame" + suffix, q);
  Reader<hil_idl::ValveCommand> cmd_r(plant, "hil/valve_command" + suffix, q);
  Reader<hil_idl::SensorFrame> frame_r(ctrl, "hil/sensor_frame" + suffix, q);
  Writer<hil_idl::ValveCommand> cmd_w(ctrl, "hil/valve_command" + suffix, q);
  EXPECT_TRUE(frame_w.wait_for_matched(1, kMatchTimeout));
  EXPECT_TRUE(cmd_w.wait_for_matched(1, kMatchTimeout));
  EXPECT_TRUE(frame_r.wait_for_matched(1, kMatchTimeout));
  EXPECT_TRUE(cmd_r.wait_for_matched(1, kMatchTimeout));

  std::atomic<bool> stop{false};
  std::thread controller([&] {
    hil_idl::SensorFrame f;
    SampleMeta meta;
    hil_idl::ValveCommand c;
    while (!stop.load()) {
      if (!frame_r.wait_take(f, meta, 100ms)) continue;
      c.stamp(f.stamp());  // the command carries the frame it answers
      c.i_sv_m(f.raw()[0] * 2.0);
      cmd_w.write(c, f.stamp().frame_stamp_ns());
    }
  });

  std::vector<std::int64_t> rtt_ns;
  rtt_ns.reserve(steps);
  hil_idl::SensorFrame f;
  hil_idl::ValveCommand c;
  SampleMeta meta;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    const auto t0 = Clock::now();
    const std::int64_t stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count();
    f.stamp().frame_seq(k);
    f.stamp().frame_stamp_ns(stamp_ns);
    f.raw()[0] = static_cast<double>(k);
    EXPECT_TRUE(frame_w.write(f, stamp_ns));
    if (!cmd_r.wait_take(c, meta, 2s)) {
      ADD_FAILURE() << suffix << ": no command for frame " << k;
      break;
    }
    rtt_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
    if (c.stamp().frame_seq() != k || c.stamp().frame_stamp_ns() != stamp_ns || c.i_sv_m() != 2.0 * static_cast<double>(k)) {
      ADD_FAILURE() << suffix << ": command for frame " << k << " answers frame " << c.stamp().frame_seq();
      break;
    }
    EXPECT_NEAR(static_cast<double>(meta.source_timestamp_ns), static_cast<double>(stamp_ns), 1.0);
  }
  stop = true;
  controller.join();
  EXPECT_EQ(cmd_r.counters().samples_lost, 0U);
  std::sort(rtt_ns.begin(), rtt_ns.end());
  return rtt_ns;
}

// The rig's lockstep in miniature: "plant" publishes frame k and waits for
// the "controller"'s command for frame k before publishing k+1.
TEST_F(Lockstep, PingPongKeepsFrameStamps) {
  constexpr std::uint64_t kSteps = 2000;
  Participant plant(loopback(113, "ls_plant"));
  Participant ctrl(loopback(113, "ls_ctrl"));
  note_shm();
  QosConfig reliable;
  reliable.deadline_s = 1.0;  // generous: this test is about ordering, not timing
  QosConfig best_effort = reliable;
  best_effort.reliability = Reliability::best_effort;
  for (const auto& [name, q] : {std::pair{"reliable", reliable}, std::pair{"best_effort", best_effort}}) {
    const auto rtt = ping_pong(plant, ctrl, std::string("_") + name, q, kSteps);
    ASSERT_EQ(rtt.size(), kSteps) << name;
    std::cout << "[measured] lockstep ping-pong, " << name
              << " (WaitSet, one process, 2 participants, data sharing, intraprocess off), " << kSteps
              << " steps: rtt p50 " << static_cast<double>(rtt[kSteps / 2]) / 1e3 << " us, p99 "
              << static_cast<double>(rtt[kSteps * 99 / 100]) / 1e3 << " us, max "
              << static_cast<double>(rtt.back()) / 1e3 << " us\n";
  }
}

TEST_F(Lockstep, WaiterWaitAll) {
  Participant a(loopback(114, "wa_a"));
  Participant b(loopback(114, "wa_b"));
  Reader<hil_idl::PlantState> state_r(b, "hil/plant_state");
  Reader<hil_idl::ForceDemand> demand_r(b, "hil/force_demand");
  Writer<hil_idl::PlantState> state_w(a, "hil/plant_state");
  Writer<hil_idl::ForceDemand> demand_w(a, "hil/force_demand");
  ASSERT_TRUE(state_w.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(demand_w.wait_for_matched(1, kMatchTimeout));
  // Both sides: a writer that knows its reader does not mean the reader
  // knows the writer yet (it drops samples of unknown writers).
  ASSERT_TRUE(state_r.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(demand_r.wait_for_matched(1, kMatchTimeout));
  note_shm();

  Waiter w;
  w.add(state_r);
  w.add(demand_r);
  EXPECT_FALSE(w.wait(20ms));
  EXPECT_FALSE(w.wait_all(20ms));

  ASSERT_TRUE(state_w.write(hil_idl::PlantState{}));
  EXPECT_TRUE(w.wait(2s));           // any: the state is there
  EXPECT_FALSE(w.wait_all(50ms));    // all: the demand is not
  const auto t0 = Clock::now();
  std::thread late([&] {
    std::this_thread::sleep_for(30ms);
    demand_w.write(hil_idl::ForceDemand{});
  });
  EXPECT_TRUE(w.wait_all(2s));
  const double waited_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  late.join();
  EXPECT_GE(waited_ms, 25.0);
  EXPECT_LT(waited_ms, 1000.0);
  hil_idl::PlantState s;
  hil_idl::ForceDemand d;
  EXPECT_TRUE(state_r.take(s));
  EXPECT_TRUE(demand_r.take(d));
  EXPECT_FALSE(w.wait(10ms));

  // interrupt() ends a wait early.
  std::thread stopper([&] {
    std::this_thread::sleep_for(30ms);
    w.interrupt();
  });
  const auto t1 = Clock::now();
  EXPECT_FALSE(w.wait_all(5s));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t1).count(), 2.0);
  stopper.join();
}

class ReaderTest : public DdsTest {};

TEST_F(ReaderTest, CallbackHandsSamplesOver) {
  Participant a(loopback(115, "cb_a"));
  Participant b(loopback(115, "cb_b"));
  std::mutex m;
  std::vector<std::uint64_t> seen;
  std::vector<std::int64_t> source_ns;
  QosConfig q;
  q.history = History::keep_all;
  Reader<hil_idl::Health> r(b, "hil/health", q, [&](const hil_idl::Health& h, const SampleMeta& meta) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back(h.cycle_count());
    source_ns.push_back(meta.source_timestamp_ns);
  });
  Writer<hil_idl::Health> w(a, "hil/health", q);
  ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
  note_shm();
  for (std::uint64_t k = 1; k <= 50; ++k) {
    hil_idl::Health h;
    h.cycle_count(k);
    h.process("plant");
    ASSERT_TRUE(w.write(h, static_cast<std::int64_t>(k) * 1'000'000'000));
  }
  const auto end = Clock::now() + 5s;
  while (Clock::now() < end) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (seen.size() == 50) break;
    }
    std::this_thread::sleep_for(2ms);
  }
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(seen.size(), 50U);
  for (std::uint64_t k = 1; k <= 50; ++k) {
    EXPECT_EQ(seen[k - 1], k);
    EXPECT_EQ(source_ns[k - 1], static_cast<std::int64_t>(k) * 1'000'000'000);
  }
  EXPECT_EQ(r.counters().samples_taken, 50U);
}

TEST_F(ReaderTest, TakeLatestAndInterrupt) {
  Participant a(loopback(116, "tl_a"));
  Participant b(loopback(116, "tl_b"));
  QosConfig q;
  q.depth = 100;
  Reader<hil_idl::Gains> r(b, "hil/gains", q);
  Writer<hil_idl::Gains> w(a, "hil/gains", q);
  ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
  note_shm();
  hil_idl::Gains g;
  SampleMeta meta;
  EXPECT_EQ(r.take_latest(g, &meta), 0U);
  for (std::uint64_t k = 1; k <= 10; ++k) {
    g.gains_seq(k);
    ASSERT_TRUE(w.write(g));
  }
  const auto end = Clock::now() + 5s;
  while (r.core().native()->get_unread_count() < 10 && Clock::now() < end) std::this_thread::sleep_for(1ms);
  hil_idl::Gains latest;
  EXPECT_EQ(r.take_latest(latest, &meta), 10U);
  EXPECT_EQ(latest.gains_seq(), 10U);
  EXPECT_EQ(meta.sequence_number, 10U);
  EXPECT_FALSE(r.wait(10ms));

  std::thread stopper([&] {
    std::this_thread::sleep_for(30ms);
    r.interrupt();
  });
  const auto t0 = Clock::now();
  EXPECT_FALSE(r.wait_take(latest, meta, 5s));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0);
  stopper.join();
}

TEST(Participant, EntitiesDeletedInAnyOrder) {
  set_intraprocess_delivery(false);
  // Endpoints outliving their Participant object keep the DDS participant
  // alive; the last owner deletes it, and nothing is left in /dev/shm.
  std::set<std::string> ours;
  {
    std::unique_ptr<Writer<hil_idl::RoadSample>> w;
    std::unique_ptr<Reader<hil_idl::RoadSample>> r;
    {
      Participant a(loopback(117, "order_a"));
      Participant b(loopback(117, "order_b"));
      w = std::make_unique<Writer<hil_idl::RoadSample>>(a, "hil/road_sample");
      r = std::make_unique<Reader<hil_idl::RoadSample>>(b, "hil/road_sample");
      ASSERT_TRUE(w->wait_for_matched(1, kMatchTimeout));
      ASSERT_TRUE(r->wait_for_matched(1, kMatchTimeout));
    }
    ASSERT_TRUE(w->write(hil_idl::RoadSample{}));
    hil_idl::RoadSample s;
    SampleMeta meta;
    EXPECT_TRUE(r->wait_take(s, meta, kDataTimeout));
    for (auto& f : fastdds_shm_files_of_this_process()) ours.insert(f);
    w.reset();  // writer first, then reader
  }
  for (const auto& f : ours) EXPECT_FALSE(std::filesystem::exists("/dev/shm/" + f)) << f;
  EXPECT_TRUE(fastdds_shm_files_of_this_process().empty());
}

}  // namespace
}  // namespace hil::transport::test
