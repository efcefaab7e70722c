#include "run_phases.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "hil/app/app.h"

namespace hil::launch {

namespace {

/// How long the launcher listens for another rig's RigStatus before starting
/// its own processes (local discovery takes well under this).
constexpr std::chrono::milliseconds kForeignRigLook{500};
/// How often the children's /dev/shm files are noted (for the sweep).
constexpr std::chrono::milliseconds kShmNotePeriod{500};

}  // namespace

RunPhases::RunPhases(const LaunchPlan& plan, Supervisor& supervisor, RigObserver& observer, transport::ShmSweep& shm,
                     Settings settings)
    : plan_(plan),
      sup_(supervisor),
      observer_(observer),
      shm_(shm),
      settings_(settings),
      grace_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings.grace_s))),
      restart_at_(plan.children.size()) {}

bool RunPhases::restart_pending() const {
  return std::any_of(restart_at_.begin(), restart_at_.end(), [](const auto& r) { return r.has_value(); });
}

// Another rig on this domain (issue 20, case 4): its processes' RigStatus is
// transient-local and periodic, so a fresh reader sees it within the
// discovery time.
bool RunPhases::another_rig_seen() {
  const auto foreign = observer_.foreign_rigs();
  if (foreign.empty()) return false;
  std::string why = "another rig runs on domain " + std::to_string(plan_.rig.domain_id) + ":";
  for (const auto& f : foreign) why += " " + f + ";";
  why.pop_back();
  why += " (give this rig its own domain_id)";
  outcome_.failures.push_back(why);
  spdlog::error("{}", why);
  return true;
}

void RunPhases::enter_stopping(const std::string& why) {
  if (phase_ == Phase::stopping) return;
  phase_ = Phase::stopping;
  escalated_ = false;
  if (outcome_.end_reason.empty()) outcome_.end_reason = why;
  spdlog::info("stopping every process ({}): SIGTERM, SIGKILL after {} s", why, settings_.grace_s);
  sup_.terminate_all();
  phase_deadline_ = Clock::now() + grace_;
  for (auto& r : restart_at_) r.reset();
}

void RunPhases::enter_finishing(const std::string& why) {
  if (phase_ != Phase::running) return;
  phase_ = Phase::finishing;
  outcome_.end_reason = why;
  spdlog::info("{}: waiting up to {} s for every process to exit", why, settings_.grace_s);
  phase_deadline_ = Clock::now() + grace_;
  for (auto& r : restart_at_) r.reset();
}

void RunPhases::on_exit(const ExitEvent& ev, Clock::time_point now) {
  Child& c = sup_.children()[ev.index];
  const std::string& name = c.spec.name;
  if (c.kill_sent) {
    outcome_.failures.push_back("process '" + name + "' did not stop within " + std::to_string(settings_.grace_s) +
                                " s of SIGTERM (killed)");
    spdlog::error("{} killed ({}): it did not stop within {} s of SIGTERM", name, ev.info.text(), settings_.grace_s);
    c.done = true;
    return;
  }
  if (c.stopped_by_launcher) {
    spdlog::info("{} stopped ({})", name, ev.info.text());
    c.done = true;
    return;
  }
  if (ev.info.ok()) {
    spdlog::info("{} exited ({})", name, ev.info.text());
    c.done = true;
    if (c.spec.role == rig::ProcessRole::plant) enter_finishing("the plant finished");
    return;
  }
  // A failure: restarted while the run goes on and restarts are left.
  if (phase_ == Phase::running && c.spec.restart == rig::RestartPolicy::on_failure &&
      c.restarts < c.spec.max_restarts) {
    ++c.restarts;
    const double backoff_s = std::min(5.0, 0.25 * static_cast<double>(1 << std::min(c.restarts, 5)));
    spdlog::warn("{} failed ({}): restart {}/{} in {:.2f} s (restart: on_failure)", name, ev.info.text(), c.restarts,
                 c.spec.max_restarts, backoff_s);
    restart_at_[ev.index] = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(backoff_s));
    return;
  }
  c.done = true;
  std::string why = "process '" + name + "' failed (" + ev.info.text() + ")";
  if (c.spec.restart == rig::RestartPolicy::on_failure) {
    why += c.restarts > 0 ? " after " + std::to_string(c.restarts) + " restarts (max_restarts " +
                                std::to_string(c.spec.max_restarts) + ")"
                          : " (max_restarts 0)";
  } else {
    why += " (restart: never)";
  }
  if (rig::outside_the_loop(c.spec.role) && phase_ == Phase::running) {
    // Outside the loop: the rig runs on; the result says what is missing.
    why = "observer " + why + " at t = " + fmt::format("{:.2f}", observer_.last_t_s()) + " s: the rig ran on without it";
    outcome_.observer_failures.push_back(why);
    spdlog::warn("{}", why);
    return;
  }
  outcome_.failures.push_back(why);
  spdlog::error("{}", why);
  enter_stopping(why);
}

void RunPhases::restart_due(Clock::time_point now) {
  for (std::size_t i = 0; i < restart_at_.size(); ++i) {
    if (!restart_at_[i] || now < *restart_at_[i]) continue;
    restart_at_[i].reset();
    if (phase_ != Phase::running) continue;
    try {
      sup_.start(i);
      spdlog::info("restarted {} (pid {})", plan_.children[i].name, sup_.children()[i].pid);
    } catch (const std::exception& e) {
      outcome_.failures.push_back("cannot restart '" + plan_.children[i].name + "': " + e.what());
      enter_stopping("restart failed");
    }
  }
}

// timing.stall_timeout_s: a plant that stops stepping (stopped, livelocked,
// starved) ends the run instead of a rig that waits forever.
void RunPhases::watch_progress(Clock::time_point now) {
  if (phase_ != Phase::running || plan_.rig.timing.stall_timeout_s <= 0.0 || plan_.plant_name.empty()) return;
  const auto reports = observer_.processes();
  const auto it = reports.find(plan_.plant_name);
  const std::uint64_t cycles = it != reports.end() && it->second.seen ? it->second.last.cycle_count() : 0;
  if (cycles != plant_cycles_) {  // fewer: a restarted plant, re-armed by its first step
    plant_cycles_ = cycles;
    plant_moved_at_ = cycles > 0 ? std::optional<Clock::time_point>(now) : std::nullopt;
    return;
  }
  if (!plant_moved_at_ || now - *plant_moved_at_ <= std::chrono::duration<double>(plan_.rig.timing.stall_timeout_s)) {
    return;
  }
  const std::string why =
      "no progress: the plant ('" + plan_.plant_name + "') stayed at cycle " + std::to_string(plant_cycles_) +
      " (frame " + std::to_string(it != reports.end() ? it->second.last.stamp().frame_seq() : 0) + ") for " +
      fmt::format("{:.1f}", plan_.rig.timing.stall_timeout_s) +
      " s (timing.stall_timeout_s): stopped, livelocked or starved";
  outcome_.failures.push_back(why);
  spdlog::error("{}", why);
  enter_stopping("no progress");
}

// The phase transitions that depend on time and on what the rig reported.
void RunPhases::advance(Clock::time_point now) {
  if (!foreign_reported_ && phase_ != Phase::stopping && another_rig_seen()) {
    foreign_reported_ = true;
    enter_stopping("another rig on the domain");
  }
  if (app::stop_requested() && phase_ != Phase::stopping) {
    outcome_.stop_signal = app::stop_signal();
    enter_stopping(outcome_.stop_signal != 0 ? std::string("signal ") + ::strsignal(outcome_.stop_signal)
                                             : "stop requested");
  }
  if (phase_ == Phase::running) {
    if (observer_.shutdown_seen()) {
      const std::string r = observer_.shutdown_reason();
      enter_finishing("the plant ended the run" + (r.empty() ? std::string() : " (" + r + ")"));
    } else if (!sup_.any_service_running() && !restart_pending()) {
      enter_finishing("every rig process exited");
    }
  }
  if (phase_ == Phase::finishing) {
    if (!sup_.any_service_running()) {
      // Only monitors and auxiliary programs are left: theirs is no end of their own.
      for (std::size_t i = 0; i < sup_.children().size(); ++i) {
        if (!rig::ends_on_its_own(sup_.children()[i].spec.role)) sup_.terminate(i);
      }
    }
    if (now >= phase_deadline_) {
      for (const auto& c : sup_.children()) {
        if (c.running() && !c.term_sent) {
          spdlog::warn("{} still running {} s after the end of the run: SIGTERM", c.spec.name, settings_.grace_s);
        }
      }
      sup_.terminate_all();
      phase_ = Phase::stopping;
      phase_deadline_ = now + grace_;
    }
  }
  if (phase_ == Phase::stopping && !escalated_ && now >= phase_deadline_ && sup_.any_running()) {
    escalated_ = true;
    for (const auto& c : sup_.children()) {
      if (c.running()) spdlog::warn("{} did not stop within {} s: SIGKILL", c.spec.name, settings_.grace_s);
    }
    sup_.kill_all();
  }
  if (settings_.progress_s > 0 && phase_ == Phase::running &&
      now - last_progress_ >= std::chrono::duration<double>(settings_.progress_s)) {
    last_progress_ = now;
    const std::uint64_t rows = observer_.rows();
    if (observer_.collecting() && rows != last_progress_rows_) {
      last_progress_rows_ = rows;
      spdlog::info("progress: step {}/{}, t = {:.2f} s", rows, observer_.expected_rows(), observer_.last_t_s());
    }
  }
}

void RunPhases::start_child(std::size_t i) {
  sup_.start(i);
  spdlog::info("started {} (pid {}): {}", plan_.children[i].name, sup_.children()[i].pid, plan_.children[i].path);
}

// Bounded by timing.match_timeout_s (how long the processes wait for each
// other); a child's exit meanwhile is handled as in the run.
void RunPhases::wait_until_observer_ready() {
  if (plan_.plant_name.empty() || observer_.ready_for_plant()) return;
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(plan_.rig.timing.match_timeout_s));
  while (!observer_.ready_for_plant()) {
    if (phase_ != Phase::running || app::stop_requested()) return;
    if (Clock::now() >= until) {
      spdlog::warn("the launcher's loop-latency reader has not matched the valve command's writer within {} s "
                   "(timing.match_timeout_s): starting the plant anyway; the first cycles may have no latency",
                   plan_.rig.timing.match_timeout_s);
      return;
    }
    const auto now = Clock::now();
    for (const auto& ev : sup_.poll(std::chrono::milliseconds(10))) on_exit(ev, now);
    restart_due(now);
  }
}

RunOutcome RunPhases::run() {
  const auto t_start = Clock::now();
  // Look before starting anything (and keep looking: advance()).
  const auto look_until = Clock::now() + kForeignRigLook;
  while (Clock::now() < look_until && observer_.foreign_rigs().empty() && !app::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // One seen: the rest of that rig arrives within the same discovery round.
  if (!observer_.foreign_rigs().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  foreign_reported_ = another_rig_seen();
  if (!foreign_reported_) {
    observer_.start();  // refused: the other rig's rows are not ours to collect
    try {
      // The plant last, once the launcher's own bystander readers hear the loop.
      const auto is_plant = [&](std::size_t i) { return plan_.children[i].name == plan_.plant_name; };
      for (std::size_t i = 0; i < plan_.children.size(); ++i) {
        if (!is_plant(i)) start_child(i);
      }
      wait_until_observer_ready();
      for (std::size_t i = 0; i < plan_.children.size(); ++i) {
        if (is_plant(i) && phase_ == Phase::running) start_child(i);
      }
    } catch (const std::exception& e) {
      outcome_.failures.push_back(std::string("cannot start every process: ") + e.what());
      enter_stopping("start failed");
    }
  }
  last_progress_ = Clock::now();
  auto last_shm_note = Clock::time_point{};
  while (sup_.any_running() || restart_pending()) {
    const auto events = sup_.poll(std::chrono::milliseconds(100));
    const auto now = Clock::now();
    if (now - last_shm_note > kShmNotePeriod) {
      last_shm_note = now;
      for (const pid_t pid : sup_.pids()) shm_.note_process(pid);
    }
    for (const auto& ev : events) on_exit(ev, now);
    restart_due(now);
    watch_progress(now);
    advance(now);
  }
  outcome_.run_wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return outcome_;
}

}  // namespace hil::launch
