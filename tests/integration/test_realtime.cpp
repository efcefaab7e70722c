// Real-time mode: the plant ticks on an absolute clock and reacts to late
// or missing commands. An injected delay in the valve controller makes every
// command late: deadline misses are counted on both ends of
// hil/valve_command and the plant goes to its safe state. A force controller
// killed with SIGKILL mid-run starves the valve controller: safe state;
// restarted, it joins the running rig, commands are fresh again and the
// plant leaves the safe state.
//
// 500 Hz (2 ms period, deadline 5 periods = 10 ms) keeps these tests
// meaningful on a loaded 2-core machine (the 4-hop loop's p99 is 1-2 ms
// there); the logic does not depend on the rate.

#include <gtest/gtest.h>

#include "hil/rig/rig.h"
#include "probe.h"
#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

class Realtime : public RigProcessTest {};

bool active_state(hil_idl::ProcessState s) {
  return s == hil_idl::PROCESS_RUNNING || s == hil_idl::PROCESS_DEGRADED;
}

TEST_F(Realtime, InjectedDelayCountsDeadlineMissesAndSafeState) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  const std::vector<std::string> sets = with(loopback(), {domain(154),
                                      "mode=realtime",
                                      "timing.observers=1",
                                      "timing.status_period_s=0.1",
                                      "scenario.duration=3",
                                      "scenario.sim.rate_hz=500",
                                      "safe_state.max_missed_commands=10",
                                      "safe_state.hold_s=0.2"});
  const RigConfig rig = load_rig(rig_file, sets);
  SupervisionProbe sup(rig, "rt_probe");
  RunCollector collector(rig, {});
  // From the valve controller's 500th step on (1 s in), 60 ms before every command.
  start_services(rig_file, sets,
                 {{"valve_controller", {"--inject-delay-ms", "60", "--inject-delay-after-steps", "500"}}});
  const auto t0 = std::chrono::steady_clock::now();
  collector.run(20s, [&] { return std::chrono::steady_clock::now() - t0 < 60s; });
  expect_all_exit_cleanly(20000ms);

  EXPECT_TRUE(sup.seen_state("plant", hil_idl::PROCESS_SAFE_STATE)) << "the plant never reported its safe state";
  EXPECT_GE(collector.safe_state_entries(), 1U);
  const std::string plant_log = children_->log("plant");
  EXPECT_TRUE(contains(plant_log, "safe state")) << plant_log;
  EXPECT_TRUE(contains(plant_log, "valve commands missed")) << plant_log;

  const std::uint64_t offered = sup.deadline_missed("valve_controller", "hil/valve_command", true);
  const std::uint64_t requested = sup.deadline_missed("plant", "hil/valve_command", false);
  EXPECT_GT(offered, 0U) << "valve controller counted no offered deadline miss";
  EXPECT_GT(requested, 0U) << "plant counted no requested deadline miss";
  const auto last = sup.last_status("plant");
  ASSERT_TRUE(last.has_value());
  EXPECT_GT(last->deadline_missed, 0U);
  std::cout << "[measured] injected 60 ms delay at 500 Hz: valve_command deadline misses offered " << offered
            << ", requested (plant) " << requested << "; plant safe-state entries " << collector.safe_state_entries()
            << "\n";
}

TEST_F(Realtime, KilledControllerSafeStateThenRestartResumes) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  // UDP only: with the shared-memory transport a process SIGKILLed while it
  // holds one of its port mutexes makes the peers that write to that port
  // throw boost::interprocess "mutex timeout" from a Fast DDS 2.9.1 thread and
  // abort (seen here: ingest died with SIGABRT). A rig that must survive a
  // crashed process runs on UDP.
  const std::vector<std::string> sets = with(loopback("udp"), {domain(155),
                                      "mode=realtime",
                                      "timing.status_period_s=0.1",
                                      "scenario.duration=10",
                                      "scenario.sim.rate_hz=500",
                                      "safe_state.max_missed_commands=10",
                                      "safe_state.hold_s=0.2",
                                      "safe_state.resume_after=3"});
  const RigConfig rig = load_rig(rig_file, sets);
  SupervisionProbe sup(rig, "kill_probe");
  start_services(rig_file, sets);

  // Running, and commands fresh: the plant has been stepping for a while.
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        const auto s = sup.last_status("plant");
        return s && active_state(s->state) && s->frame_seq > 400;
      },
      30000ms));
  const std::size_t before_kill = sup.transitions("plant").size();
  const auto t_kill = std::chrono::steady_clock::now();
  kill_hard("force_controller");
  EXPECT_EQ(children_->exit_code("force_controller"), 128 + SIGKILL);

  // Only what happens after the kill counts (a loaded machine may have had a short episode before).
  auto since_kill = [&] {
    auto t = sup.transitions("plant");
    t.erase(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(std::min(before_kill, t.size())));
    return t;
  };
  std::size_t safe_at = 0;
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        const auto t = since_kill();
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (t[i].state == hil_idl::PROCESS_SAFE_STATE) {
            safe_at = i;
            return true;
          }
        }
        return false;
      },
      5000ms))
      << "no safe state after the kill";
  const double to_safe_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_kill).count();
  // Passive after hold_s.
  EXPECT_TRUE(SupervisionProbe::eventually(
      [&] {
        const auto s = sup.last_status("plant");
        return s && contains(s->detail, "passive");
      },
      3000ms));

  children_->forget("force_controller");
  const auto t_restart = std::chrono::steady_clock::now();
  children_->start("force_controller", bin("hil-force-controller"), service_args(rig_file, sets));
  // The safe state lasts until the new process answers (nothing else can make commands fresh).
  {
    const auto t = since_kill();
    for (std::size_t i = safe_at; i < t.size(); ++i) {
      EXPECT_FALSE(active_state(t[i].state)) << "left the safe state before the restart";
    }
  }
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        const auto t = since_kill();
        for (std::size_t i = safe_at; i < t.size(); ++i) {
          if (active_state(t[i].state)) return true;
        }
        return false;
      },
      15000ms))
      << "the plant did not leave its safe state after the restart";
  const double to_resume_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_restart).count();
  expect_all_exit_cleanly(30000ms);
  const std::string plant_log = children_->log("plant");
  EXPECT_TRUE(contains(plant_log, "-> safe_state")) << plant_log;
  EXPECT_TRUE(contains(plant_log, "safe state left")) << plant_log;
  std::cout << "[measured] SIGKILL of the force controller -> plant safe state reported after " << to_safe_ms
            << " ms; restart -> safe state left after " << to_resume_ms << " ms (process start included)\n";
}

}  // namespace
}  // namespace hil::rig::test
