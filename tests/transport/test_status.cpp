// Deadline and liveliness: a silent writer, an incompatible deadline and a
// dead writer are counted events on both sides, never silence.

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <thread>

#include <fastdds/dds/core/policy/QosPolicies.hpp>

#include "test_util.h"

namespace hil::transport::test {
namespace {

using Clock = std::chrono::steady_clock;

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return pred();
}

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

class Deadline : public DdsTest {};

TEST_F(Deadline, WriterStopsCountsMisses) {
  QosConfig q;
  q.deadline_s = 0.020;
  Participant pub(loopback(103, "dl_pub"));
  Participant sub(loopback(103, "dl_sub"));
  Writer<hil_idl::ValveCommand> w(pub, "hil/valve_command", q);
  Reader<hil_idl::ValveCommand> r(sub, "hil/valve_command", q);
  ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
  note_shm();

  // Writing every 5 ms keeps a 20 ms deadline — unless the machine is so
  // loaded that a sleep overruns it: such gaps are measured, and a miss is
  // allowed for each (the test asserts the counting, not the scheduler).
  hil_idl::ValveCommand cmd;
  int overrun_gaps = 0;
  auto last_write = Clock::now();
  auto write_timed = [&] {
    const auto now = Clock::now();
    if (now - last_write > 15ms) ++overrun_gaps;  // within 5 ms of the deadline counts as overrun
    last_write = now;
    return w.write(cmd);
  };
  for (int k = 0; k < 40; ++k) {
    cmd.stamp().frame_seq(static_cast<std::uint64_t>(k));
    ASSERT_TRUE(write_timed());
    hil_idl::ValveCommand got;
    while (r.take(got)) {
    }
    std::this_thread::sleep_for(5ms);
  }
  const auto before_w = w.counters().offered_deadline_missed;
  const auto before_r = r.counters().requested_deadline_missed;

  // Silence for 300 ms: ~15 periods, each a counted miss on both sides.
  const auto stop = Clock::now();
  ASSERT_TRUE(eventually([&] { return r.counters().requested_deadline_missed > before_r; }, 1000ms));
  const double first_miss_ms = ms_since(stop);
  std::this_thread::sleep_for(300ms);
  const auto wc = w.counters();
  const auto rc = r.counters();
  EXPECT_GE(wc.offered_deadline_missed - before_w, 10U);
  EXPECT_GE(rc.requested_deadline_missed - before_r, 10U);
  EXPECT_LE(before_w + before_r, 4U + 2U * static_cast<unsigned>(overrun_gaps))
      << "writing within the deadline should (almost) not miss";
  std::cout << "[measured] while writing: " << before_w << " offered / " << before_r
            << " requested misses; after stop: first requested miss " << first_miss_ms << " ms, "
            << wc.offered_deadline_missed - before_w << " offered / " << rc.requested_deadline_missed - before_r
            << " requested misses in ~" << ms_since(stop) << " ms (period 20 ms)\n";

  // Writing again stops the count.
  ASSERT_TRUE(w.write(cmd));
  std::this_thread::sleep_for(5ms);
  const auto resumed = r.counters().requested_deadline_missed;
  overrun_gaps = 0;
  last_write = Clock::now();
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(write_timed());
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_LE(r.counters().requested_deadline_missed - resumed, 1U + static_cast<unsigned>(overrun_gaps));
}

TEST_F(Deadline, OfferedLongerThanRequestedIsIncompatible) {
  QosConfig offered;
  offered.deadline_s = 0.100;
  QosConfig requested;
  requested.deadline_s = 0.010;
  Participant pub(loopback(104, "inc_pub"));
  Participant sub(loopback(104, "inc_sub"));
  Writer<hil_idl::ForceDemand> w(pub, "hil/force_demand", offered);
  Reader<hil_idl::ForceDemand> r(sub, "hil/force_demand", requested);
  note_shm();
  ASSERT_TRUE(eventually([&] { return w.counters().offered_incompatible_qos > 0; }, 10000ms));
  ASSERT_TRUE(eventually([&] { return r.counters().requested_incompatible_qos > 0; }, 10000ms));
  EXPECT_EQ(w.counters().last_incompatible_policy,
            static_cast<std::uint32_t>(eprosima::fastdds::dds::DEADLINE_QOS_POLICY_ID));
  EXPECT_EQ(r.counters().last_incompatible_policy,
            static_cast<std::uint32_t>(eprosima::fastdds::dds::DEADLINE_QOS_POLICY_ID));
  EXPECT_EQ(w.matched_readers(), 0);
  EXPECT_EQ(r.matched_writers(), 0);

  // offered == requested matches.
  Writer<hil_idl::ForceDemand> w_ok(pub, "hil/force_demand", requested);
  EXPECT_TRUE(r.wait_for_matched(1, kMatchTimeout));
}

class Liveliness : public DdsTest {};

TEST_F(Liveliness, ManualByTopicNotAsserted) {
  QosConfig q;
  q.liveliness = hil::transport::Liveliness::manual_by_topic;
  q.lease_duration_s = 0.200;
  Participant pub(loopback(105, "lv_pub"));
  Participant sub(loopback(105, "lv_sub"));
  Writer<hil_idl::PlantState> w(pub, "hil/plant_state", q);
  Reader<hil_idl::PlantState> r(sub, "hil/plant_state", q);
  ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
  note_shm();

  // Alive while asserted (write or assert_liveliness) more often than the lease.
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(k % 2 == 0 ? w.write(hil_idl::PlantState{}) : w.assert_liveliness());
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(eventually([&] { return r.counters().alive_writers == 1; }, 1000ms));
  EXPECT_EQ(r.counters().not_alive_writers, 0);
  EXPECT_EQ(w.counters().liveliness_lost, 0U);

  // Then silence: not alive within the lease (+ margin), lost on the writer.
  const auto last = Clock::now();
  ASSERT_TRUE(w.assert_liveliness());
  ASSERT_TRUE(eventually([&] { return r.counters().not_alive_writers == 1; }, 2000ms));
  const double detect_ms = ms_since(last);
  EXPECT_LT(detect_ms, 200.0 + 150.0) << "lease 200 ms";
  ASSERT_TRUE(eventually([&] { return w.counters().liveliness_lost >= 1; }, 1000ms));
  EXPECT_EQ(r.counters().alive_writers, 0);
  EXPECT_GE(r.counters().liveliness_changed, 2U);  // became alive, then not alive
  std::cout << "[measured] manual_by_topic lease 200 ms: reader saw not-alive " << detect_ms
            << " ms after the last assertion\n";

  // Asserting again revives it.
  ASSERT_TRUE(w.assert_liveliness());
  EXPECT_TRUE(eventually([&] { return r.counters().alive_writers == 1; }, 1000ms));
}

TEST_F(Liveliness, WriterParticipantDestroyed) {
  QosConfig q;
  q.lease_duration_s = 0.300;  // automatic
  Participant sub(loopback(106, "lvd_sub"));
  Reader<hil_idl::RigStatus> r(sub, "hil/rig_status", q);
  Clock::time_point destroyed;
  {
    Participant pub(loopback(106, "lvd_pub"));
    Writer<hil_idl::RigStatus> w(pub, "hil/rig_status", q);
    ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(w.write(hil_idl::RigStatus{}));
    ASSERT_TRUE(eventually([&] { return r.counters().alive_writers == 1; }, 2000ms));
    note_shm();
    destroyed = Clock::now();
  }
  ASSERT_TRUE(eventually([&] { return r.counters().alive_writers == 0; }, 2000ms));
  const double detect_ms = ms_since(destroyed);
  EXPECT_LT(detect_ms, 300.0 + 150.0) << "lease 300 ms";
  EXPECT_GE(r.counters().liveliness_changed, 2U);
  EXPECT_TRUE(eventually([&] { return r.matched_writers() == 0; }, 2000ms));
  std::cout << "[measured] writer participant destroyed: reader saw alive_count 0 after " << detect_ms
            << " ms, liveliness_changed events " << r.counters().liveliness_changed << "\n";
  note_shm();
}

}  // namespace
}  // namespace hil::transport::test
