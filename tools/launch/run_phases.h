#pragma once
/// @file run_phases.h
/// A rig's run from the first child's start to the last child's exit, as a
/// sequence of phases:
///
///   running    every process up; restarts (restart: on_failure, with a
///              back-off), the progress watchdog (timing.stall_timeout_s),
///              another rig on the domain, progress lines
///   finishing  the plant ended the run (its SHUTDOWN, or its exit 0), or every
///              process that ends on its own did: they get --grace to exit,
///              then SIGTERM; monitors and auxiliary processes get SIGTERM
///              once the others are done
///   stopping   a failure, Ctrl-C/SIGTERM or the end of the grace: SIGTERM to
///              every child, SIGKILL after --grace
///
/// Owns neither the children (Supervisor) nor the DDS side (RigObserver);
/// it decides, they act.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "hil/transport/shm_sweep.h"
#include "observer.h"
#include "plan.h"
#include "supervisor.h"

namespace hil::launch {

/// How the run went, for the summary and the verdict.
struct RunOutcome {
  std::vector<std::string> failures;           ///< each a sentence; they fail the run
  std::vector<std::string> observer_failures;  ///< recorder/monitor failures: the rig ran on
  std::string end_reason;                      ///< "the plant ended the run", "signal Interrupt", ...
  int stop_signal = 0;                         ///< the signal that stopped the launcher (0: none)
  double run_wall_s = 0;                       ///< first start to last exit [s]
};

class RunPhases {
 public:
  struct Settings {
    double grace_s = 5.0;     ///< --grace
    double progress_s = 2.0;  ///< --progress (0: no progress lines)
  };
  RunPhases(const LaunchPlan& plan, Supervisor& supervisor, RigObserver& observer, transport::ShmSweep& shm,
            Settings settings);

  /// Looks for another rig on the domain, starts every child (unless one
  /// was seen), and supervises until every child is gone.
  RunOutcome run();

 private:
  using Clock = std::chrono::steady_clock;
  enum class Phase { running, finishing, stopping };

  bool another_rig_seen();
  void start_child(std::size_t i);
  void wait_until_observer_ready();
  void enter_stopping(const std::string& why);
  void enter_finishing(const std::string& why);
  void on_exit(const ExitEvent& ev, Clock::time_point now);
  void restart_due(Clock::time_point now);
  void watch_progress(Clock::time_point now);
  void advance(Clock::time_point now);
  bool restart_pending() const;

  const LaunchPlan& plan_;
  Supervisor& sup_;
  RigObserver& observer_;
  transport::ShmSweep& shm_;
  Settings settings_;
  Clock::duration grace_;
  RunOutcome outcome_;
  Phase phase_ = Phase::running;
  Clock::time_point phase_deadline_{};
  bool escalated_ = false;
  bool foreign_reported_ = false;
  std::vector<std::optional<Clock::time_point>> restart_at_;
  // The progress watchdog: the plant's cycle count and when it last moved;
  // armed by its first step.
  std::uint64_t plant_cycles_ = 0;
  std::optional<Clock::time_point> plant_moved_at_;
  Clock::time_point last_progress_{};
  std::uint64_t last_progress_rows_ = 0;
};

}  // namespace hil::launch
