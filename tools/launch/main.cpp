// hil launch: start, supervise and stop every process of a rig.
//
//   hil launch configs/rigs/default.yaml --out out/rig_run.csv --metrics out/rig_metrics.json
//   hil launch deploy/rigs/bridge_daq.yaml --set scenario.duration=2
//   hil launch configs/rigs/default.yaml --print-scenario
//
// Every process of the rig file's `processes:` runs as its own child in its
// own process group, from the bin directory beside this executable (or as
// written, if the executable is a path). A hil-* program gets `--rig <file>
// --name <process> --set ...` (the launcher's own --set forwarded, plus
// timing.observers counting the launcher's collector) before its `args`; any
// other program gets only its `args`. Auxiliary processes (programs not
// named hil-*, and hil-discovery-server) have no end of their own: they are
// stopped (SIGTERM) once every other process is done.
//
// The run ends when the plant finishes the scenario (its RigCommand SHUTDOWN,
// or its exit 0): the others get --grace seconds to exit on their own, then
// SIGTERM, then SIGKILL after another --grace. Ctrl-C / SIGTERM: every child
// gets SIGTERM at once, SIGKILL after --grace.
//
// Exit codes: 0 the run completed and every process ended cleanly;
// 1 a process failed (named on stderr and in the summary), did not stop, or
// a lockstep run's collected rows are incomplete; 2 configuration or command
// line error (nothing started); 128 + N stopped by signal N (130 for Ctrl-C).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "hil/app/app.h"
#include "hil/recording/record_config.h"
#include "hil/rig/rig.h"
#include "hil/rig/rig_identity.h"
#include "hil/sim/report.h"
#include "verdict.h"
#include "observer.h"
#include "hil/app/exit_deadline.h"
#include "hil/transport/shm_sweep.h"
#include "supervisor.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using hil::launch::Child;
using hil::launch::Supervisor;

fs::path self_dir(const char* argv0) {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) p = fs::absolute(argv0);
  return p.parent_path();
}

/// KEEP_LAST depth of the data topics in a collected lockstep run (see main).
constexpr int kLockstepObserverDepth = 4096;
/// The process hil launch adds for a rig file's `record: {enabled: true}`.
constexpr const char* kRecorderName = "recorder";
/// The process hil launch adds for --monitor-summary.
constexpr const char* kMonitorName = "monitor";
/// How long the launcher listens for another rig's RigStatus before starting
/// its own processes (local discovery takes well under this).
constexpr int kForeignRigLookMs = 500;
/// Restarts of the launcher's own monitor after a failure (it only watches).
constexpr int kObserverMaxRestarts = 3;

bool is_executable(const fs::path& p) { return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0; }

/// The executable of a process: a bare name from the bin dir beside hil
/// launch (else PATH), a path relative to the rig file, or an absolute path.
/// @throws hil::ConfigError naming processes.<name>.executable
std::string resolve_executable(const hil::rig::ProcessConfig& p, const fs::path& bin_dir,
                               const hil::rig::RigConfig& rig) {
  const std::string key = "processes." + p.name + ".executable";
  const auto fail = [&](const std::string& why) {
    return hil::ConfigError(rig.source + ": " + key + " = " + p.executable + ": " + why);
  };
  if (p.executable.empty()) throw fail("empty");
  if (p.executable.find('/') != std::string::npos) {
    fs::path path(p.executable);
    if (path.is_relative()) path = fs::path(rig.base_dir) / path;
    if (!is_executable(path)) throw fail("no executable file " + path.string());
    return fs::absolute(path).lexically_normal().string();
  }
  if (const fs::path beside = bin_dir / p.executable; is_executable(beside)) return beside.string();
  if (const char* env = std::getenv("PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
      if (!dir.empty() && is_executable(fs::path(dir) / p.executable)) return (fs::path(dir) / p.executable).string();
    }
  }
  throw fail("not found in " + bin_dir.string() + " (the bin dir beside hil-launch) nor on PATH");
}

/// The process whose RigStatus ends the run: `plant`, else the one running
/// hil-plant or hil-bridge (the plant's stand-in for real hardware).
std::string plant_process(const hil::rig::RigConfig& rig) {
  for (const auto& p : rig.processes) {
    if (p.name == "plant") return p.name;
  }
  for (const auto& p : rig.processes) {
    const std::string stem = fs::path(p.executable).filename().string();
    if (stem == "hil-plant" || stem == "hil-bridge") return p.name;
  }
  return "plant";
}

std::string fmt_us(double us) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f us", us);
  return b;
}

std::string state_text(const hil::launch::ProcessReport* r) {
  if (r == nullptr || !r->seen) return "-";
  return std::string(hil::transport::to_string(r->last.state()));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "hil launch: start, supervise and stop every process of a rig (and collect its run as `hil sim` would)"};
  std::string rig_path;
  std::vector<std::string> overrides;
  std::string out_csv;
  std::string metrics_path;
  std::string monitor_summary;
  bool print_scenario = false;
  bool no_collect = false;
  bool loop_latency = false;
  double grace_s = 5.0;
  double progress_s = 2.0;
  std::string log_level = "info";
  cli.add_option("rig", rig_path, "rig file (YAML), e.g. configs/rigs/default.yaml")->required();
  cli.add_option("--set", overrides,
                 "override a rig key (--set mode=realtime) or a scenario key (--set scenario.duration=1); "
                 "repeatable, forwarded to every rig process");
  cli.add_option("--out,-o", out_csv, "run CSV of the collected run (the columns of `hil sim --out`)");
  cli.add_option("--metrics,-m", metrics_path,
                 "metrics JSON (as `hil sim --metrics`, plus the rig's supervision; with --no-collect only the latter)");
  cli.add_option("--monitor-summary", monitor_summary,
                 "run hil-monitor beside the rig from its start (process \"monitor\", outside the loop; nice 19 in "
                 "real time, normal priority in lockstep) and write its final snapshot of the run to this JSON "
                 "file; its final view is in the log");
  cli.add_flag("--print-scenario", print_scenario, "print the resolved scenario file of the rig and exit");
  cli.add_flag("--no-collect", no_collect,
               "do not collect the run (no rows, no ride metrics; timing.observers unchanged): the least load");
  cli.add_flag("--loop-latency", loop_latency,
               "measure every cycle's loop latency (valve command received - sensor frame stamp; real-time mode)");
  cli.add_option("--grace", grace_s, "seconds a process gets to exit after the end / SIGTERM before SIGTERM / SIGKILL")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  cli.add_option("--progress", progress_s, "seconds between progress lines (0: none)")->capture_default_str();
  auto* level_opt = cli.add_option("--log-level", log_level,
                                   std::string(hil::app::kLogLevels) + " (also forwarded to every rig process)");
  cli.footer(
      "Exit codes: 0 ok; 1 a process failed or did not stop, or a lockstep run is incomplete;\n"
      "2 configuration error; 3 degraded: the run ended, but a process restarted, the plant's safe\n"
      "state was entered, input samples were rejected or real-time frames have no row (listed);\n"
      "128+N stopped by signal N (130: Ctrl-C).");
  CLI11_PARSE(cli, argc, argv);

  hil::rig::RigConfig rig;
  try {
    rig = hil::rig::load_rig(rig_path, overrides);
  } catch (const std::exception& e) {
    std::cerr << "hil launch: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
  if (print_scenario) {
    if (rig.scenario_path.empty()) {
      std::cerr << "hil launch: " << rig.source << ": the scenario is inline (no file to print)\n";
      return 2;
    }
    std::cout << rig.scenario_path << "\n";
    return 0;
  }

  // ---- set-up: everything checked before the first child starts ------------
  const fs::path bin_dir = self_dir(argv[0]);
  std::vector<hil::launch::ChildSpec> specs;
  std::optional<hil::launch::RigObserver> observer_storage;
  const bool collect = !no_collect;
  const std::string plant_name = plant_process(rig);
  bool records = false;  // record.enabled: hil-record runs as process "recorder"
  // This launch's id (rig_identity.h), in every child's environment and RigStatus.
  const std::uint64_t rig_id = hil::rig::new_rig_id();
  try {
    hil::app::setup_logging("launch", log_level);
    // Before any participant: the launcher's own RigStatus carries it too.
    ::setenv(hil::rig::kRigIdEnvironment, hil::rig::rig_id_text(rig_id).c_str(), 1);
    hil::app::install_stop_handlers();
    std::signal(SIGPIPE, SIG_IGN);
    if (rig.processes.empty()) throw hil::ConfigError(rig.source + ": processes: the rig has no process to launch");
    // Processes the launcher adds itself, started first, under names a rig
    // file must leave free.
    auto add_own_process = [&](const char* name, const char* executable, std::vector<std::string> args,
                               const char* taken_by, int max_restarts) {
      for (const auto& p : rig.processes) {
        if (p.name == name) {
          throw hil::ConfigError(rig.source + ": processes." + name + ": the name is taken by " + taken_by +
                                 " (rename the process)");
        }
      }
      hil::rig::ProcessConfig own;
      own.name = name;
      own.executable = executable;
      own.args = std::move(args);
      if (max_restarts > 0) {
        own.restart = hil::rig::RestartPolicy::on_failure;
        own.max_restarts = max_restarts;
      }
      rig.processes.insert(rig.processes.begin(), std::move(own));
    };
    // `record: {enabled: true, ...}`: hil-record joins the rig as process
    // "recorder"; the block is checked here (and again by hil-record, which
    // reads it from the rig file), so a bad key starts nothing.
    if (rig.record && !rig.record.IsNull()) {
      const auto rc = hil::recording::RecordConfig::parse(rig.record, rig.source);
      if (rc.enabled) {
        // Never restarted: a second hil-record would start a second session
        // file; the first keeps everything up to the failure (it opens as an
        // unfinalized session) and the run's result says so.
        add_own_process(kRecorderName, "hil-record", {}, "record.enabled", 0);
        records = true;
      }
    }
    // --monitor-summary: hil-monitor as process "monitor", outside the loop,
    // from the start (a participant that joins a running rig late can miss
    // it: docs/monitoring.md); stopped once the rig's processes are done, it
    // prints its final view and writes the summary on SIGTERM.
    // Lockstep: normal priority (not the monitor's nice 19), since there is no
    // deadline to protect and a niced monitor on a busy machine can miss a
    // run that lasts a few seconds.
    if (!monitor_summary.empty()) {
      std::vector<std::string> args = {"--quiet", "--plain", "--summary-out", fs::absolute(monitor_summary).string()};
      if (rig.mode == hil::rig::TimingMode::lockstep) args.insert(args.end(), {"--nice", "0"});
      add_own_process(kMonitorName, "hil-monitor", std::move(args), "--monitor-summary", kObserverMaxRestarts);
    }
    // Passive readers every writer waits for (so they see frame 0): the
    // collector and the recorder.
    const int added_observers = (collect ? 1 : 0) + (records ? 1 : 0);
    if (!collect && !out_csv.empty()) throw std::invalid_argument("--out needs the collector (drop --no-collect)");
    const std::string rig_abs = fs::absolute(rig_path).lexically_normal().string();
    // Lockstep with the collector: the collector is outside the loop, so a
    // writer's KEEP_LAST history is all that stands between a collector that
    // lags (a loaded machine, a lost shared-memory notification repaired at
    // the next heartbeat) and a lost row. In lockstep one sample per topic is
    // in flight, so a deeper history changes nothing in the loop itself.
    const int deep_depth = collect && rig.mode == hil::rig::TimingMode::lockstep ? kLockstepObserverDepth : 0;
    for (const auto& p : rig.processes) {
      hil::launch::ChildSpec s;
      s.name = p.name;
      s.path = resolve_executable(p, bin_dir, rig);
      s.restart = p.restart;
      s.max_restarts = p.max_restarts;
      const std::string file = fs::path(s.path).filename().string();
      const bool hil_program = file.rfind("hil-", 0) == 0;  // takes --rig/--name/--set
      // Auxiliary (never ends on its own; stopped once the rig's processes are done):
      // a program that is not ours, the discovery server and the monitor.
      s.rig_service = hil_program && file != "hil-discovery-server" && file != "hil-monitor";
      s.observer = file == "hil-record" || file == "hil-monitor";
      if (hil_program) {
        s.args = {"--rig", rig_abs, "--name", p.name};
        for (const auto& o : overrides) s.args.insert(s.args.end(), {"--set", o});
        if (added_observers > 0) {
          s.args.insert(s.args.end(),
                        {"--set", "timing.observers=" + std::to_string(rig.timing.observers + added_observers)});
        }
        if (collect) {
          if (deep_depth > rig.timing.depth) s.args.insert(s.args.end(), {"--set", "timing.depth=" + std::to_string(deep_depth)});
        }
        if (level_opt->count() > 0) s.args.insert(s.args.end(), {"--log-level", log_level});
      }
      s.args.insert(s.args.end(), p.args.begin(), p.args.end());
      specs.push_back(std::move(s));
    }
    // A rig of auxiliary programs only (no hil-* service): each counts as one.
    if (std::none_of(specs.begin(), specs.end(), [](const auto& s) { return s.rig_service; })) {
      for (auto& s : specs) s.rig_service = true;
    }
    // The rig as its processes see it. (The deeper history needs nothing
    // here: the collector's and the recorder's readers are deep anyway.)
    rig.timing.observers += added_observers;
    hil::launch::RigObserver::Options oo;
    oo.collect = collect;
    oo.csv_path = out_csv;
    oo.loop_latency = loop_latency;
    oo.plant_name = plant_name;
    oo.rig_id = rig_id;
    observer_storage.emplace(rig, oo);
  } catch (const std::exception& e) {
    std::cerr << "hil launch: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
  hil::launch::RigObserver& observer = *observer_storage;

  spdlog::info("rig '{}' ({}): {} mode, scenario '{}' ({} steps at {} Hz), domain {}, {} processes", rig.name,
               rig.source, hil::rig::to_string(rig.mode), rig.scenario.name, rig.step_count(),
               rig.scenario.sim.rate_hz, rig.domain_id, specs.size());
  spdlog::info("{}", hil::sim::describe_valve(rig.scenario.plant));

  hil::transport::ShmSweep shm(rig.domain_id);
  Supervisor sup(specs);
  enum class Phase { running, finishing, stopping };
  Phase phase = Phase::running;
  std::vector<std::string> failures;
  std::vector<std::string> observer_failures;
  std::string end_reason;
  int stop_sig = 0;
  const auto grace = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace_s));
  Clock::time_point phase_deadline{};
  bool escalated = false;
  std::vector<std::optional<Clock::time_point>> restart_at(specs.size());
  const auto t_start = Clock::now();

  auto enter_stopping = [&](const std::string& why) {
    if (phase == Phase::stopping) return;
    phase = Phase::stopping;
    escalated = false;
    if (end_reason.empty()) end_reason = why;
    spdlog::info("stopping every process ({}): SIGTERM, SIGKILL after {} s", why, grace_s);
    sup.terminate_all();
    phase_deadline = Clock::now() + grace;
    for (auto& r : restart_at) r.reset();
  };
  auto enter_finishing = [&](const std::string& why) {
    if (phase != Phase::running) return;
    phase = Phase::finishing;
    end_reason = why;
    spdlog::info("{}: waiting up to {} s for every process to exit", why, grace_s);
    phase_deadline = Clock::now() + grace;
    for (auto& r : restart_at) r.reset();
  };

  // Another rig on this domain (issue 20, case 4): its processes' RigStatus
  // is transient-local and periodic, so a fresh reader sees it within the
  // discovery time; look before starting anything, and keep looking.
  spdlog::info("rig id {} (HIL_RIG_ID of every process)", hil::rig::rig_id_text(rig_id));
  auto check_foreign_rigs = [&]() {
    const auto foreign = observer.foreign_rigs();
    if (foreign.empty()) return false;
    std::string why = "another rig runs on domain " + std::to_string(rig.domain_id) + ":";
    for (const auto& f : foreign) why += " " + f + ";";
    why.pop_back();
    why += " (give this rig its own domain_id)";
    failures.push_back(why);
    spdlog::error("{}", why);
    return true;
  };
  const auto look_until = Clock::now() + std::chrono::milliseconds(kForeignRigLookMs);
  while (Clock::now() < look_until && observer.foreign_rigs().empty() && !hil::app::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // One seen: the rest of that rig arrives within the same discovery round.
  if (!observer.foreign_rigs().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const bool foreign_at_start = check_foreign_rigs();
  bool foreign_reported = foreign_at_start;

  if (!foreign_at_start) observer.start();  // refused: the other rig's rows are not ours to collect
  try {
    for (std::size_t i = 0; i < specs.size() && !foreign_at_start; ++i) {
      sup.start(i);
      spdlog::info("started {} (pid {}): {}", specs[i].name, sup.children()[i].pid, specs[i].path);
    }
  } catch (const std::exception& e) {
    failures.push_back(std::string("cannot start every process: ") + e.what());
    enter_stopping("start failed");
  }

  auto last_progress = Clock::now();
  auto last_shm_note = Clock::time_point{};
  // The progress watchdog (timing.stall_timeout_s): the plant's cycle count
  // and when it last moved; armed by its first step.
  std::uint64_t plant_cycles = 0;
  std::optional<Clock::time_point> plant_moved_at;
  std::uint64_t last_progress_rows = 0;
  for (;;) {
    const bool pending_restart =
        std::any_of(restart_at.begin(), restart_at.end(), [](const auto& r) { return r.has_value(); });
    if (!sup.any_running() && !pending_restart) break;
    const auto events = sup.poll(std::chrono::milliseconds(100));
    const auto now = Clock::now();

    if (now - last_shm_note > std::chrono::milliseconds(500)) {
      last_shm_note = now;
      for (const pid_t pid : sup.pids()) shm.note_process(pid);
    }

    for (const auto& ev : events) {
      Child& c = sup.children()[ev.index];
      const std::string& name = c.spec.name;
      if (c.kill_sent) {
        failures.push_back("process '" + name + "' did not stop within " + std::to_string(grace_s) +
                           " s of SIGTERM (killed)");
        spdlog::error("{} killed ({}): it did not stop within {} s of SIGTERM", name, ev.info.text(), grace_s);
        c.done = true;
        continue;
      }
      if (c.stopped_by_launcher) {
        spdlog::info("{} stopped ({})", name, ev.info.text());
        c.done = true;
        continue;
      }
      if (ev.info.ok()) {
        spdlog::info("{} exited ({})", name, ev.info.text());
        c.done = true;
        if (name == plant_name) enter_finishing("the plant finished");
        continue;
      }
      // A failure.
      if (phase == Phase::running && c.spec.restart == hil::rig::RestartPolicy::on_failure &&
          c.restarts < c.spec.max_restarts) {
        ++c.restarts;
        const double backoff_s = std::min(5.0, 0.25 * static_cast<double>(1 << std::min(c.restarts, 5)));
        spdlog::warn("{} failed ({}): restart {}/{} in {:.2f} s (restart: on_failure)", name, ev.info.text(),
                     c.restarts, c.spec.max_restarts, backoff_s);
        restart_at[ev.index] = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(backoff_s));
        continue;
      }
      c.done = true;
      std::string why = "process '" + name + "' failed (" + ev.info.text() + ")";
      if (c.spec.restart == hil::rig::RestartPolicy::on_failure) {
        why += c.restarts > 0 ? " after " + std::to_string(c.restarts) + " restarts (max_restarts " +
                                    std::to_string(c.spec.max_restarts) + ")"
                              : " (max_restarts 0)";
      } else {
        why += " (restart: never)";
      }
      if (c.spec.observer && phase == Phase::running) {
        // Outside the loop: the rig runs on; the result says what is missing.
        why = "observer " + why + " at t = " + fmt::format("{:.2f}", observer.last_t_s()) +
              " s: the rig ran on without it";
        observer_failures.push_back(why);
        spdlog::warn("{}", why);
        continue;
      }
      failures.push_back(why);
      spdlog::error("{}", why);
      enter_stopping(why);
    }

    for (std::size_t i = 0; i < restart_at.size(); ++i) {
      if (!restart_at[i] || now < *restart_at[i]) continue;
      restart_at[i].reset();
      if (phase != Phase::running) continue;
      try {
        sup.start(i);
        spdlog::info("restarted {} (pid {})", specs[i].name, sup.children()[i].pid);
      } catch (const std::exception& e) {
        failures.push_back("cannot restart '" + specs[i].name + "': " + e.what());
        enter_stopping("restart failed");
      }
    }

    if (phase == Phase::running && rig.timing.stall_timeout_s > 0.0) {
      const auto reports_now = observer.processes();
      const auto it = reports_now.find(plant_name);
      const std::uint64_t cycles = it != reports_now.end() && it->second.seen ? it->second.last.cycle_count() : 0;
      if (cycles != plant_cycles) {  // fewer: a restarted plant, re-armed by its first step
        plant_cycles = cycles;
        plant_moved_at = cycles > 0 ? std::optional<Clock::time_point>(now) : std::nullopt;
      } else if (plant_moved_at && now - *plant_moved_at > std::chrono::duration<double>(rig.timing.stall_timeout_s)) {
        const std::string why = "no progress: the plant ('" + plant_name + "') stayed at cycle " +
                                std::to_string(plant_cycles) + " (frame " +
                                std::to_string(it != reports_now.end() ? it->second.last.stamp().frame_seq() : 0) +
                                ") for " + fmt::format("{:.1f}", rig.timing.stall_timeout_s) +
                                " s (timing.stall_timeout_s): stopped, livelocked or starved";
        failures.push_back(why);
        spdlog::error("{}", why);
        enter_stopping("no progress");
      }
    }
    if (!foreign_reported && phase != Phase::stopping && check_foreign_rigs()) {
      foreign_reported = true;
      enter_stopping("another rig on the domain");
    }
    if (hil::app::stop_requested() && phase != Phase::stopping) {
      stop_sig = hil::app::stop_signal();
      enter_stopping(stop_sig != 0 ? std::string("signal ") + ::strsignal(stop_sig) : "stop requested");
    }
    if (phase == Phase::running) {
      const bool pending =
          std::any_of(restart_at.begin(), restart_at.end(), [](const auto& r) { return r.has_value(); });
      if (observer.shutdown_seen()) {
        const std::string r = observer.shutdown_reason();
        enter_finishing("the plant ended the run" + (r.empty() ? std::string() : " (" + r + ")"));
      } else if (!sup.any_service_running() && !pending) {
        enter_finishing("every rig process exited");
      }
    }
    if (phase == Phase::finishing) {
      if (!sup.any_service_running()) {
        // Only auxiliary programs (a discovery server ...) are left: theirs is no end of their own.
        for (std::size_t i = 0; i < sup.children().size(); ++i) {
          if (!sup.children()[i].spec.rig_service) sup.terminate(i);
        }
      }
      if (now >= phase_deadline) {
        for (const auto& c : sup.children()) {
          if (c.running() && !c.term_sent) {
            spdlog::warn("{} still running {} s after the end of the run: SIGTERM", c.spec.name, grace_s);
          }
        }
        sup.terminate_all();
        phase = Phase::stopping;
        phase_deadline = now + grace;
      }
    }
    if (phase == Phase::stopping && !escalated && now >= phase_deadline && sup.any_running()) {
      escalated = true;
      for (const auto& c : sup.children()) {
        if (c.running()) spdlog::warn("{} did not stop within {} s: SIGKILL", c.spec.name, grace_s);
      }
      sup.kill_all();
    }
    if (progress_s > 0 && now - last_progress >= std::chrono::duration<double>(progress_s) && phase == Phase::running) {
      last_progress = now;
      const std::uint64_t rows = observer.rows();
      if (observer.collecting() && rows != last_progress_rows) {
        last_progress_rows = rows;
        spdlog::info("progress: step {}/{}, t = {:.2f} s", rows, observer.expected_rows(), observer.last_t_s());
      }
    }
  }
  const double run_wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  const bool interrupted = stop_sig != 0;

  // ---- after every child is gone ---------------------------------------------
  // The collector and the launcher's participant go within a bound
  // (hil::app::ExitDeadline: Fast DDS 2.9.1 can hang deleting a writer).
  std::optional<hil::app::ExitDeadline> teardown;
  teardown.emplace(std::chrono::seconds(15), 1,
                   "hil launch: the collector's and the launcher's own DDS teardown (the run's result is unknown)",
                   [] { (void)hil::transport::ShmSweep::remove_own_families(); });
  std::string csv_error;
  try {
    observer.stop(std::chrono::milliseconds(interrupted ? 200 : 2000));
  } catch (const std::exception& e) {
    csv_error = e.what();
    failures.push_back(std::string("run CSV: ") + e.what());
  }
  const auto counts = observer.counts();
  const auto summary = observer.summary();
  const auto reports = observer.processes();
  const auto reports_at_end = observer.processes_at_end_of_run();
  const auto latency = observer.latency();
  const double loop_wall_s = observer.loop_wall_s();
  const std::uint64_t collector_safe = observer.safe_state_entries();
  observer_storage.reset();  // the launcher's participant: its /dev/shm files go with it
  teardown.reset();
  const std::vector<std::string> removed = shm.sweep();
  const std::vector<std::string> left = shm.left_by_children();

  const bool complete = !collect || counts.rows == rig.step_count();
  if (collect && !complete && !interrupted && failures.empty()) {
    const std::string why = "the collected run is incomplete: " + std::to_string(counts.rows) + " of " +
                            std::to_string(rig.step_count()) + " rows (" + std::to_string(counts.incomplete_rows) +
                            " frames missing a part)";
    if (rig.mode == hil::rig::TimingMode::lockstep) {
      failures.push_back(why);
    } else {
      spdlog::warn("{} (real-time mode: frames the controllers skipped have no row)", why);
    }
  }

  // ---- summary ------------------------------------------------------------------
  const std::string label = rig.scenario.name;
  std::ostringstream out;
  out << "\n== hil launch: rig '" << rig.name << "' (" << rig.source << "), " << hil::rig::to_string(rig.mode)
      << ", scenario '" << rig.scenario.name << "', " << rig.step_count() << " steps at " << rig.scenario.sim.rate_hz
      << " Hz ==\n";
  if (collect && counts.rows > 0) out << hil::sim::format_metrics_table({{label, summary}});
  char line[512];
  if (collect) {
    const double sim_s = static_cast<double>(counts.rows) * rig.period_s();
    std::snprintf(line, sizeof line, "rows: %llu of %zu collected (%llu incomplete)",
                  static_cast<unsigned long long>(counts.rows), rig.step_count(),
                  static_cast<unsigned long long>(counts.incomplete_rows));
    out << line;
    if (loop_wall_s > 0) {
      std::snprintf(line, sizeof line, "; loop %.3f s wall for %.3f s simulated (%.2fx real time, %.0f steps/s)",
                    loop_wall_s, sim_s, sim_s / loop_wall_s, static_cast<double>(counts.rows) / loop_wall_s);
      out << line;
    }
    out << "\n";
  }
  if (latency) {
    out << "loop latency (valve command at the launcher - sensor frame stamp): ";
    if (latency->samples == 0) {
      out << "no commands\n";
    } else {
      out << "p50 " << fmt_us(latency->p50_us) << ", p99 " << fmt_us(latency->p99_us) << ", max "
          << fmt_us(latency->max_us) << " (" << latency->samples << " of " << rig.step_count() << " frames answered, "
          << latency->over_period << " later than one period)"
          << (rig.mode == hil::rig::TimingMode::lockstep ? " [lockstep: stamps are simulated time, not meaningful]"
                                                         : "")
          << "\n";
    }
  }
  std::snprintf(line, sizeof line, "%-18s %-26s %8s %-11s %9s %9s %9s %7s %9s\n", "process", "exit", "restarts",
                "state", "cycles", "deadline", "held", "lost", "rejected");
  out << line;
  std::uint64_t total_deadline = 0;
  std::uint64_t total_safe = 0;
  nlohmann::json procs = nlohmann::json::array();
  for (const auto& c : sup.children()) {
    const auto it = reports.find(c.spec.name);
    const hil::launch::ProcessReport* r = it == reports.end() ? nullptr : &it->second;
    std::string exit_text = c.last_exit ? c.last_exit->text() : "not started";
    if (c.stopped_by_launcher && c.last_exit) exit_text += c.kill_sent ? " (killed)" : " (stopped)";
    const auto num = [&](std::uint64_t v) { return r && r->seen ? std::to_string(v) : std::string("-"); };
    std::snprintf(line, sizeof line, "%-18s %-26s %8d %-11s %9s %9s %9s %7s %9s\n", c.spec.name.c_str(),
                  exit_text.c_str(), c.restarts, state_text(r).c_str(), num(r ? r->last.cycle_count() : 0).c_str(),
                  num(r ? r->last.deadline_missed() : 0).c_str(), num(r ? r->last.held_cycles() : 0).c_str(),
                  num(r ? r->last.samples_lost() : 0).c_str(), num(r ? r->last.rejected_inputs() : 0).c_str());
    out << line;
    nlohmann::json pj{{"name", c.spec.name}, {"executable", c.spec.path}, {"restarts", c.restarts},
                      {"exit", exit_text}, {"stopped_by_launcher", c.stopped_by_launcher}};
    if (c.last_exit) {
      pj["exit_code"] = c.last_exit->signaled ? -1 : c.last_exit->code;
      pj["signal"] = c.last_exit->signaled ? c.last_exit->signal : 0;
    }
    if (r && r->seen) {
      total_deadline += r->last.deadline_missed();
      total_safe += r->safe_entries;
      pj["state"] = std::string(hil::transport::to_string(r->last.state()));
      pj["cycles"] = r->last.cycle_count();
      pj["deadline_missed"] = r->last.deadline_missed();
      pj["held_cycles"] = r->last.held_cycles();
      pj["samples_lost"] = r->last.samples_lost();
      pj["rejected_inputs"] = r->last.rejected_inputs();
      pj["safe_state_entries"] = r->safe_entries;
      pj["detail"] = r->last.detail().to_string();
    }
    procs.push_back(pj);
  }
  const std::uint64_t safe_entries = std::max(total_safe, collector_safe);
  // The DDS deadline misses of the run itself: the counts as they were when
  // the plant ended the run (a deadline keeps counting while the processes
  // shut down, which is not the rig missing its rate).
  std::optional<std::uint64_t> deadline_in_run;
  if (!reports_at_end.empty()) {
    std::uint64_t n = 0;
    for (const auto& [name, r] : reports_at_end) n += r.seen ? r.last.deadline_missed() : 0;
    deadline_in_run = n;
  }
  out << "deadline misses (DDS, all processes): " << total_deadline;
  if (deadline_in_run) out << " (" << *deadline_in_run << " until the end of the run)";
  out << "; safe state: "
      << (safe_entries == 0 ? std::string("never entered") : "entered " + std::to_string(safe_entries) + " times");
  for (const auto& [name, r] : reports) {
    if (r.safe_entries > 0) out << " [" << name << ": " << r.safe_detail << "]";
  }
  out << "\n";
  if (removed.empty() && left.empty()) {
    out << "/dev/shm: nothing left behind\n";
  } else {
    if (!removed.empty()) out << "/dev/shm: removed " << removed.size() << " Fast DDS files of killed processes\n";
    if (!left.empty()) {
      out << "/dev/shm: " << left.size()
          << " Fast DDS files the rig's processes used are still there, in use by another live process:";
      for (const auto& n : left) out << " " << n;
      out << "\n";
    }
  }
  // The result from what happened (verdict.h): not "ok" after restarts, a
  // safe state, rejected inputs or frames without a row.
  hil::launch::RunFacts facts;
  facts.interrupted = interrupted;
  facts.stop_signal = stop_sig;
  facts.failures = failures;
  facts.observer_failures = observer_failures;
  for (const auto& c : sup.children()) facts.restarts += c.restarts;
  facts.safe_state_entries = safe_entries;
  for (const auto& [name, r] : reports) {
    facts.rejected_inputs += r.seen ? r.last.rejected_inputs() : 0;
    if (r.seen && r.last.cpu_demotions() > 0) {
      facts.cpu_demotions.push_back("process '" + name + "': the CPU watchdog demoted " +
                                    std::to_string(r.last.cpu_demotions()) +
                                    " thread(s) that held a CPU past realtime.cpu_budget");
    }
  }
  facts.incomplete_rows = collect && rig.mode == hil::rig::TimingMode::realtime ? counts.incomplete_rows : 0;
  const hil::launch::RunVerdict verdict = hil::launch::judge_run(facts);
  int rc = verdict.exit_code;
  const std::string result(hil::launch::to_string(verdict.result));
  out << "result: " << result;
  if (interrupted) out << " (" << end_reason << ", exit code " << rc << ")";
  if (verdict.result == hil::launch::RunResult::degraded) out << " (exit code " << rc << ")";
  out << "\n";
  for (const auto& f : verdict.reasons) out << "  " << f << "\n";
  std::cout << out.str() << std::flush;
  for (const auto& f : failures) std::cerr << "hil launch: " << f << "\n";

  if (!metrics_path.empty()) {
    try {
      // As hil sim's (label, metrics, scenario, controller_mode, steps, real_time_factor, csv), then the rig's.
      nlohmann::json j = collect ? hil::sim::metrics_json({label, summary}) : nlohmann::json{{"label", label}};
      j["scenario"] = rig.scenario.source;
      j["controller_mode"] = hil::config::to_string(rig.scenario.controller.mode);
      j["valve"] = hil::sim::valve_json(rig.scenario.plant);
      j["steps"] = counts.rows;
      const double sim_s = static_cast<double>(counts.rows) * rig.period_s();
      j["real_time_factor"] = loop_wall_s > 0 ? sim_s / loop_wall_s : 0.0;
      if (!out_csv.empty()) j["csv"] = out_csv;
      if (!monitor_summary.empty()) j["monitor_summary"] = monitor_summary;
      j["rig"] = rig.source;
      j["rig_name"] = rig.name;
      j["mode"] = std::string(hil::rig::to_string(rig.mode));
      j["rows_expected"] = rig.step_count();
      j["incomplete_rows"] = counts.incomplete_rows;
      j["loop_wall_s"] = loop_wall_s;
      j["run_wall_s"] = run_wall_s;
      j["steps_per_s"] = loop_wall_s > 0 ? static_cast<double>(counts.rows) / loop_wall_s : 0.0;
      j["deadline_missed"] = total_deadline;
      if (deadline_in_run) j["deadline_missed_until_end_of_run"] = *deadline_in_run;
      j["safe_state_entries"] = safe_entries;
      j["processes"] = procs;
      if (latency) {
        j["loop_latency_us"] = {{"samples", latency->samples}, {"p50", latency->p50_us},  {"p90", latency->p90_us},
                                {"p99", latency->p99_us},     {"p999", latency->p999_us}, {"max", latency->max_us},
                                {"mean", latency->mean_us}, {"over_period", latency->over_period},
                                {"unanswered_frames", rig.step_count() > latency->samples ? rig.step_count() - latency->samples : 0}};
      }
      j["shm_removed"] = removed;
      j["result"] = result;
      j["failures"] = failures;
      j["result_reasons"] = verdict.reasons;
      hil::sim::write_json_file(metrics_path, j);
      spdlog::info("wrote {}", metrics_path);
    } catch (const std::exception& e) {
      std::cerr << "hil launch: " << e.what() << "\n";
      if (rc == 0) rc = 1;
    }
  }
  if (!out_csv.empty() && csv_error.empty() && counts.rows > 0) spdlog::info("wrote {}", out_csv);
  return rc;
}
