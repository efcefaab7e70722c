// hil_rig without DDS traffic: the rig file loader (strict, overrides, QoS
// table), the safe-state machine, the plant wrapper against the monolithic
// simulator, the gains inbox, frame joining and the latency histogram.

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hil/rig/rig.h"
#include "hil/sim/control_stack.h"
#include "hil/sim/simulator.h"

namespace hil::rig {
namespace {

const std::string kDefault = std::string(HIL_SOURCE_DIR) + "/configs/rigs/default.yaml";
const std::string kRealtime = std::string(HIL_SOURCE_DIR) + "/configs/rigs/realtime.yaml";

std::string error_of(const std::vector<std::string>& sets, const std::string& file = kDefault) {
  try {
    (void)load_rig(file, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RigConfig, DefaultRigLoads) {
  const RigConfig r = load_rig(kDefault);
  EXPECT_EQ(r.name, "default");
  EXPECT_EQ(r.mode, TimingMode::lockstep);
  EXPECT_EQ(r.scenario.name, "paper_road1");
  EXPECT_EQ(r.scenario.controller.mode, config::ControllerMode::fixed);
  EXPECT_EQ(r.step_count(), 7000U);
  EXPECT_EQ(r.processes.size(), 5U);
  ASSERT_NE(r.process("valve_controller"), nullptr);
  EXPECT_EQ(r.process("valve_controller")->executable, "hil-valve-controller");
  EXPECT_EQ(r.participant("plant").name, "plant");
  EXPECT_EQ(r.participant("plant").domain_id, 0U);
  // Lockstep: no deadlines; gains transient_local.
  for (const auto& t : kTopics) EXPECT_FALSE(r.qos_of(t.topic).deadline_s.has_value()) << t.name;
  EXPECT_EQ(r.qos_of(Topic::gains).durability, transport::Durability::transient_local);
  EXPECT_EQ(r.qos_of(Topic::plant_state).depth, 8);
  EXPECT_EQ(r.qos_of(Topic::plant_state).reliability, transport::Reliability::reliable);
  EXPECT_DOUBLE_EQ(*r.qos_of(Topic::plant_state).lease_duration_s, 2.0);
}

TEST(RigConfig, RealtimeRigHasDeadlines) {
  const RigConfig r = load_rig(kRealtime);
  EXPECT_EQ(r.mode, TimingMode::realtime);
  EXPECT_DOUBLE_EQ(*r.qos_of(Topic::valve_command).deadline_s, 0.005);
  EXPECT_FALSE(r.qos_of(Topic::gains).deadline_s.has_value());
  EXPECT_FALSE(r.qos_of(Topic::health).deadline_s.has_value());
  EXPECT_EQ(r.realtime.sched_fifo_priority, 50);
  EXPECT_EQ(r.realtime.dds_thread_priority, -1);
  EXPECT_EQ(r.realtime.effective_dds_thread_priority(), 49);  // -1: one below the cyclic thread
  EXPECT_EQ(load_rig(kRealtime, {"realtime.dds_thread_priority=0"}).realtime.effective_dds_thread_priority(), 0);
  EXPECT_EQ(load_rig(kRealtime, {"realtime.dds_thread_priority=40"}).realtime.effective_dds_thread_priority(), 40);
  EXPECT_EQ(load_rig(kRealtime, {"realtime.sched_fifo_priority=1"}).realtime.effective_dds_thread_priority(), 0);
  EXPECT_DOUBLE_EQ(r.realtime.cpu_budget, 0.8);
  EXPECT_DOUBLE_EQ(r.realtime.cpu_budget_window_s, 1.0);
  EXPECT_EQ(r.process("plant")->cpu, 1);
  EXPECT_EQ(r.process("ingest")->restart, RestartPolicy::on_failure);
}

TEST(RigConfig, OverridesRigAndScenario) {
  const RigConfig r = load_rig(kDefault, {"mode=realtime", "domain_id=42", "scenario.duration=2",
                                          "scenario.controller.mode=passive", "qos.plant_state.depth=3",
                                          "qos.valve_command.deadline_s=0.004", "realtime.deadline_periods=2"});
  EXPECT_EQ(r.domain_id, 42U);
  EXPECT_EQ(r.step_count(), 2000U);
  EXPECT_EQ(r.scenario.controller.mode, config::ControllerMode::passive);
  const auto& ps = r.qos_of(Topic::plant_state);
  EXPECT_EQ(ps.depth, 3);
  EXPECT_DOUBLE_EQ(*ps.deadline_s, 0.002);  // the rest of the default stays
  EXPECT_DOUBLE_EQ(*r.qos_of(Topic::valve_command).deadline_s, 0.004);
  EXPECT_EQ(r.qos_of(Topic::valve_command).depth, 8);
}

TEST(RigConfig, WithObserversDataWritersKeepObserverDepthAndReadersTheirOwn) {
  // Both timing modes: without observers writers keep what readers keep; with
  // them a data topic's writer keeps timing.observer_depth (at least the
  // topic's own depth) and every other topic, and every reader, is unchanged.
  for (const std::string& file : {kDefault, kRealtime}) {
    const RigConfig alone = load_rig(file);
    const RigConfig observed = load_rig(file, {"timing.observers=1"});
    for (const auto& t : kTopics) {
      EXPECT_EQ(alone.writer_qos_of(t.topic), alone.qos_of(t.topic)) << file << " " << t.name;
      EXPECT_EQ(observed.qos_of(t.topic), alone.qos_of(t.topic)) << file << " " << t.name << ": readers keep theirs";
      transport::QosConfig expected = observed.qos_of(t.topic);
      if (t.data) expected.depth = 1024;
      EXPECT_EQ(observed.writer_qos_of(t.topic), expected) << file << " " << t.name;
    }
    EXPECT_EQ(observed.qos_of(Topic::sensor_frame).depth, 8) << file;
    EXPECT_EQ(observed.qos_of(Topic::rig_status).depth, 16) << file;
  }
  // A topic's own depth above observer_depth stays; keep_all has no depth to raise.
  const RigConfig deep = load_rig(kRealtime, {"timing.observers=2", "timing.observer_depth=64",
                                              "qos.plant_state.depth=100", "qos.force_demand.history=keep_all"});
  EXPECT_EQ(deep.writer_qos_of(Topic::plant_state).depth, 100);
  EXPECT_EQ(deep.writer_qos_of(Topic::valve_command).depth, 64);
  EXPECT_EQ(deep.writer_qos_of(Topic::force_demand), deep.qos_of(Topic::force_demand));
  EXPECT_EQ(deep.writer_qos_of(Topic::force_demand).history, transport::History::keep_all);
}

TEST(RigConfig, EveryErrorNamesKeyAndFile) {
  auto has = [](const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; };
  std::string e = error_of({"bogus=1"});
  EXPECT_TRUE(has(e, "bogus") && has(e, "unknown key") && has(e, "default.yaml")) << e;
  e = error_of({"mode=fast"});
  EXPECT_TRUE(has(e, "mode") && has(e, "lockstep, realtime")) << e;
  e = error_of({"qos.nosuch.depth=1"});
  EXPECT_TRUE(has(e, "qos.nosuch") && has(e, "unknown topic")) << e;
  e = error_of({"qos.plant_state.depth=0"});
  EXPECT_TRUE(has(e, "qos.plant_state.depth")) << e;
  e = error_of({"qos.plant_state.colour=red"});
  EXPECT_TRUE(has(e, "qos.plant_state.colour")) << e;
  e = error_of({"safe_state.safe_i_sv_m=0.5"});
  EXPECT_TRUE(has(e, "safe_state.safe_i_sv_m") && has(e, "spool stroke")) << e;
  e = error_of({"transport.domain_id=3"});
  EXPECT_TRUE(has(e, "transport.domain_id")) << e;
  e = error_of({"transport.transport=carrier_pigeon"});
  EXPECT_TRUE(has(e, "transport.transport")) << e;
  e = error_of({"transport.profiles_file=nope.xml"});
  EXPECT_TRUE(has(e, "transport.profiles_file")) << e;
  e = error_of({"processes.plant.restart=always"});
  EXPECT_TRUE(has(e, "processes.plant.restart")) << e;
  e = error_of({"processes.extra.args=[a]"});
  EXPECT_TRUE(has(e, "processes.extra.executable")) << e;
  e = error_of({"scenario.vehicle.m_s=-1"});
  EXPECT_TRUE(has(e, "vehicle.m_s") && has(e, "paper_road1.yaml") && has(e, "default.yaml")) << e;
  e = error_of({"scenario=../scenarios/none.yaml"});
  EXPECT_TRUE(has(e, "scenario") && has(e, "no such file")) << e;
  e = error_of({"realtime.dds_thread_priority=-2"});
  EXPECT_TRUE(has(e, "realtime.dds_thread_priority") && has(e, "default.yaml")) << e;
  // Fast DDS's threads at or above the cyclic thread: refused (issue 20, case 11).
  for (const char* at : {"realtime.dds_thread_priority=50", "realtime.dds_thread_priority=60"}) {
    e = error_of({"realtime.sched_fifo_priority=50", at});
    EXPECT_TRUE(has(e, "realtime.dds_thread_priority") && has(e, "must be below realtime.sched_fifo_priority (50)"))
        << e;
  }
  e = error_of({"realtime.cpu_budget=1.5"});
  EXPECT_TRUE(has(e, "realtime.cpu_budget") && has(e, "[0, 1]")) << e;
  e = error_of({"realtime.cpu_budget_window_s=0.001"});
  EXPECT_TRUE(has(e, "realtime.cpu_budget_window_s")) << e;
  e = error_of({"timing.depth=0", "realtime.sched_fifo_priority=200"});
  EXPECT_TRUE(has(e, "timing.depth") && has(e, "realtime.sched_fifo_priority")) << e;  // every problem at once
}

TEST(RigConfig, ProfilesFileResolvesAgainstTheRigFile) {
  const RigConfig r = load_rig(kDefault, {"transport.profiles_file=../../deploy/profiles/shm.xml",
                                          "transport.profile=hil_shm", "transport.transport=shm"});
  EXPECT_TRUE(std::filesystem::is_regular_file(r.transport.profiles_file)) << r.transport.profiles_file;
  EXPECT_EQ(r.transport.profile, "hil_shm");
}

TEST(RigConfig, InlineScenarioAndRecordBlock) {
  const auto dir = std::filesystem::temp_directory_path() / ("hil_rig_unit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "inline.yaml").string();
  std::ofstream(path) << "scenario:\n  duration: 0.5\n  controller: {mode: passive}\nrecord: {path: x.db, topics: [a]}\n";
  const RigConfig r = load_rig(path, {"scenario.duration=0.25"});
  EXPECT_EQ(r.step_count(), 250U);
  EXPECT_TRUE(r.scenario_path.empty());
  ASSERT_TRUE(r.record.IsMap());
  EXPECT_EQ(r.record["path"].as<std::string>(), "x.db");
  std::filesystem::remove_all(dir);
}

TEST(GainsInbox, SetsTakeEffectTheStepAfterTheirFrame) {
  Gains g0 = control::recommended_fixed_gains();
  control::GainGuard guard(g0);
  GainsInbox inbox(guard, 4);
  EXPECT_FALSE(inbox.have_through(0));
  Gains a = g0;
  a.lambda1 = 30;
  a.stamp.frame_seq = 0;
  Gains b = g0;
  b.lambda1 = 40;
  b.stamp.frame_seq = 1;
  Gains bad = g0;
  bad.lambda2 = -1;
  bad.stamp.frame_seq = 2;
  inbox.push(a);
  inbox.push(b);
  inbox.push(bad);
  EXPECT_TRUE(inbox.have_through(2));
  inbox.apply_before(0);
  EXPECT_EQ(guard.gains().lambda1, 25);
  inbox.apply_before(1);
  EXPECT_EQ(guard.gains().lambda1, 30);
  inbox.apply_before(3);
  EXPECT_EQ(guard.gains().lambda1, 40);  // the bad set is refused, the last good one stays
  EXPECT_EQ(guard.rejected_count(), 1U);
  EXPECT_EQ(inbox.pending(), 0U);
}

TEST(FrameJoin, NewestCompleteFrameAndStale) {
  FrameCursor cur;
  JoinCounters n;
  InputQueue<PlantState> s;
  InputQueue<ForceDemand> d;
  PlantState ps;
  ForceDemand fd;
  // The tuner's race in lockstep: state 6 overtakes demand 5; frame 5 is still answered.
  ps.stamp.frame_seq = 5;
  s.offer(ps, cur, n);
  ps.stamp.frame_seq = 6;
  s.offer(ps, cur, n);
  EXPECT_FALSE(aligned(n, s, d));
  fd.stamp.frame_seq = 5;
  d.offer(fd, cur, n);
  ASSERT_TRUE(aligned(n, s, d));
  EXPECT_EQ(s.seq(), 5U);
  EXPECT_EQ(d.seq(), 5U);
  EXPECT_EQ(n.skipped, 0U);
  cur.done(5);
  pop_fronts(s, d);
  // Real-time overrun: frames 6 and 7 complete, 7 is answered, 6 skipped.
  fd.stamp.frame_seq = 6;
  d.offer(fd, cur, n);
  ps.stamp.frame_seq = 7;
  s.offer(ps, cur, n);
  fd.stamp.frame_seq = 7;
  d.offer(fd, cur, n);
  ASSERT_TRUE(aligned(n, s, d));
  EXPECT_EQ(s.seq(), 7U);
  EXPECT_EQ(n.skipped, 1U);
  cur.done(7);
  pop_fronts(s, d);
  EXPECT_TRUE(s.empty() && d.empty());
  // Already answered: stale.
  ps.stamp.frame_seq = 7;
  s.offer(ps, cur, n);
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(n.stale, 1U);
  // Overflow drops the oldest.
  InputQueue<PlantState, 2> q;
  for (std::uint64_t k = 10; k < 13; ++k) {
    ps.stamp.frame_seq = k;
    q.offer(ps, cur, n);
  }
  EXPECT_EQ(q.size(), 2U);
  EXPECT_EQ(q.seq(), 11U);
}

TEST(GainsGate, WaitsBoundedForThePreviousFrame) {
  Gains g0 = control::recommended_fixed_gains();
  control::GainGuard guard(g0);
  GainsInbox inbox(guard);
  GainsGate gate(true, 1000);
  bool timed_out = false;
  EXPECT_TRUE(gate.ready(0, inbox, 0, timed_out));
  EXPECT_FALSE(gate.ready(1, inbox, 10, timed_out));
  EXPECT_FALSE(gate.ready(1, inbox, 500, timed_out));
  EXPECT_TRUE(gate.ready(1, inbox, 1010, timed_out));
  EXPECT_TRUE(timed_out);
  Gains a = g0;
  a.stamp.frame_seq = 1;
  inbox.push(a);
  EXPECT_TRUE(gate.ready(2, inbox, 2000, timed_out));
  EXPECT_FALSE(timed_out);
  GainsGate never(false, 0);
  EXPECT_TRUE(never.ready(9, inbox, 0, timed_out));
}

TEST(LatencyHistogram, PercentilesWithinResolution) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);  // 1 .. 1000 us
  EXPECT_EQ(h.count(), 1000U);
  EXPECT_EQ(h.max(), 1'000'000);
  const double p50 = static_cast<double>(h.percentile(0.5));
  const double p99 = static_cast<double>(h.percentile(0.99));
  EXPECT_NEAR(p50, 500e3, 500e3 * 0.07);
  EXPECT_NEAR(p99, 990e3, 990e3 * 0.07);
  EXPECT_LE(h.percentile(1.0), h.max());
  for (std::int64_t v : {0LL, 1LL, 15LL, 16LL, 17LL, 1000LL, 123456789LL}) {
    const std::size_t b = LatencyHistogram::bucket_of(v);
    EXPECT_GE(LatencyHistogram::upper_edge(b), v) << v;
    if (b > 0) {
      EXPECT_LT(LatencyHistogram::upper_edge(b - 1), v) << v;
    }
  }
  h.clear();
  EXPECT_EQ(h.percentile(0.5), 0);
}

/// Policy and priority of thread `tid` of this process, from the kernel.
std::pair<int, int> sched_of(pid_t tid) {
  sched_param sp{};
  const int policy = ::sched_getscheduler(tid);
  ::sched_getparam(tid, &sp);
  return {policy, sp.sched_priority};
}

TEST(Realtime, EveryOtherThreadBecomesFifoAndTheCallerDoesNot) {
  // Four threads standing in for Fast DDS's: each reports its tid and waits.
  std::mutex m;
  std::condition_variable cv;
  bool release = false;
  std::vector<pid_t> tids;
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&] {
      std::unique_lock lock(m);
      tids.push_back(static_cast<pid_t>(::syscall(SYS_gettid)));
      cv.notify_all();
      cv.wait(lock, [&] { return release; });
    });
  }
  {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return tids.size() == 4; });
  }
  const ThreadPromotion t = set_other_threads_fifo(7);
  const auto self = static_cast<pid_t>(::syscall(SYS_gettid));
  std::vector<std::pair<int, int>> seen;
  for (const pid_t tid : tids) seen.push_back(sched_of(tid));
  const std::pair<int, int> caller = sched_of(self);
  // Back to normal before any assertion can return early.
  sched_param normal{};
  for (const pid_t tid : tids) ::sched_setscheduler(tid, SCHED_OTHER, &normal);
  {
    std::lock_guard lock(m);
    release = true;
  }
  cv.notify_all();
  for (auto& th : threads) th.join();
  if (t.promoted == 0 && t.refused > 0) {
    GTEST_SKIP() << "SCHED_FIFO not permitted here (" << t.error << "); needs CAP_SYS_NICE (CI runs as root)";
  }
  EXPECT_EQ(t.refused, 0) << t.error;
  EXPECT_GE(t.promoted, 4);  // the four, and any thread gtest itself runs
  for (const auto& s : seen) {
    EXPECT_EQ(s.first, SCHED_FIFO);
    EXPECT_EQ(s.second, 7);
  }
  EXPECT_EQ(caller.first, SCHED_OTHER);  // the cyclic thread is apply_realtime's other half
}

TEST(ProcStats, ReadsCpuAndRss) {
  const ProcSample a = read_proc_self();
  ASSERT_TRUE(a.ok);
  EXPECT_GT(a.rss_bytes, 1000000U);
  volatile double x = 0;
  for (int i = 0; i < 20'000'000; ++i) x = x + 1e-9 * i;
  const ProcSample b = read_proc_self();
  EXPECT_GE(cpu_percent(a, b), 0.0);
  EXPECT_LE(cpu_percent(a, b), 200.0);
}

TEST(Topics, TableIsComplete) {
  EXPECT_EQ(topic_name(Topic::sensor_frame), "hil/sensor_frame");
  EXPECT_EQ(topic_name(Topic::health), "hil/health");
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    EXPECT_EQ(static_cast<std::size_t>(kTopics[i].topic), i);
    EXPECT_EQ(topic_from_key(kTopics[i].key), kTopics[i].topic);
  }
  EXPECT_FALSE(topic_from_key("nope").has_value());
  EXPECT_EQ(expected_readers(Topic::plant_state, true, 1), 4);
  EXPECT_EQ(expected_readers(Topic::plant_state, false, 0), 2);
  EXPECT_EQ(expected_readers(Topic::plant_truth, false, 0), 0);
  const auto obs = observer_qos(default_qos(Topic::plant_state, {}));
  EXPECT_EQ(obs.depth, 4096);
  EXPECT_EQ(obs.data_sharing, transport::DataSharing::off);
}

}  // namespace
}  // namespace hil::rig
