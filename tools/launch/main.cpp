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
// other program gets only its `args`. What a process is to the run is its
// declared `role:` (plant, loop, recorder, monitor, auxiliary; rig_config.h):
// monitors and auxiliary processes have no end of their own and are stopped
// (SIGTERM) once every other process is done (run_phases.h).
//
// The run ends when the plant finishes the scenario (its RigCommand SHUTDOWN,
// or its exit 0): the others get --grace seconds to exit on their own, then
// SIGTERM, then SIGKILL after another --grace. Ctrl-C / SIGTERM: every child
// gets SIGTERM at once, SIGKILL after --grace (run_phases.h). The summary,
// the metrics JSON and the result: summary.h, verdict.h.
//
// Exit codes: 0 the run completed and every process ended cleanly;
// 1 a process failed (named on stderr and in the summary), did not stop, or
// a lockstep run's collected rows are incomplete; 2 configuration or command
// line error (nothing started); 128 + N stopped by signal N (130 for Ctrl-C).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "hil/app/app.h"
#include "hil/app/exit_deadline.h"
#include "hil/rig/rig.h"
#include "hil/rig/rig_identity.h"
#include "hil/run/report.h"
#include "hil/transport/shm_sweep.h"
#include "observer.h"
#include "plan.h"
#include "run_phases.h"
#include "summary.h"
#include "supervisor.h"

namespace {

namespace fs = std::filesystem;

fs::path self_dir(const char* argv0) {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) p = fs::absolute(argv0);
  return p.parent_path();
}

int config_error(const std::exception& e) {
  std::cerr << "hil launch: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "hil launch: start, supervise and stop every process of a rig (and collect its run as `hil sim` would)"};
  hil::launch::LaunchOptions options;
  std::string metrics_path;
  bool print_scenario = false;
  bool no_collect = false;
  bool loop_latency = false;
  double grace_s = 5.0;
  double progress_s = 2.0;
  std::string log_level = "info";
  cli.add_option("rig", options.rig_path, "rig file (YAML), e.g. configs/rigs/default.yaml")->required();
  cli.add_option("--set", options.overrides,
                 "override a rig key (--set mode=realtime) or a scenario key (--set scenario.duration=1); "
                 "repeatable, forwarded to every rig process");
  cli.add_option("--out,-o", options.out_csv, "run CSV of the collected run (the columns of `hil sim --out`)");
  cli.add_option("--metrics,-m", metrics_path,
                 "metrics JSON (as `hil sim --metrics`, plus the rig's supervision; with --no-collect only the latter)");
  cli.add_option("--monitor-summary", options.monitor_summary,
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
    rig = hil::rig::load_rig(options.rig_path, options.overrides);
  } catch (const std::exception& e) {
    return config_error(e);
  }
  if (print_scenario) {
    if (rig.scenario_path.empty()) {
      std::cerr << "hil launch: " << rig.source << ": the scenario is inline (no file to print)\n";
      return 2;
    }
    std::cout << rig.scenario_path << "\n";
    return 0;
  }

  options.collect = !no_collect;
  if (level_opt->count() > 0) options.log_level = log_level;

  // ---- set-up: everything checked before the first child starts ------------
  // This launch's id (rig_identity.h), in every child's environment and RigStatus.
  const std::uint64_t rig_id = hil::rig::new_rig_id();
  std::optional<hil::launch::LaunchPlan> plan_storage;
  std::optional<hil::launch::RigObserver> observer_storage;
  try {
    hil::app::setup_logging("launch", log_level);
    // Before any participant: the launcher's own RigStatus carries it too.
    ::setenv(hil::rig::kRigIdEnvironment, hil::rig::rig_id_text(rig_id).c_str(), 1);
    hil::app::install_stop_handlers();
    std::signal(SIGPIPE, SIG_IGN);
    plan_storage.emplace(hil::launch::make_plan(std::move(rig), options, self_dir(argv[0])));
    hil::launch::RigObserver::Options oo;
    oo.collect = options.collect;
    oo.csv_path = options.out_csv;
    oo.loop_latency = loop_latency;
    oo.plant_name = plan_storage->plant_name;
    oo.rig_id = rig_id;
    observer_storage.emplace(plan_storage->rig, oo);
  } catch (const std::exception& e) {
    return config_error(e);
  }
  const hil::launch::LaunchPlan& plan = *plan_storage;
  hil::launch::RigObserver& observer = *observer_storage;
  spdlog::info("rig '{}' ({}): {} mode, scenario '{}' ({} steps at {} Hz), domain {}, {} processes", plan.rig.name,
               plan.rig.source, hil::rig::to_string(plan.rig.mode), plan.rig.scenario.name, plan.rig.step_count(),
               plan.rig.scenario.sim.rate_hz, plan.rig.domain_id, plan.children.size());
  spdlog::info("{}", hil::run::describe_valve(plan.rig.scenario.plant));
  if (plan.plant_name.empty()) {
    spdlog::warn("no process has role: plant (rig file, processes.<name>.role): the run ends when every process "
                 "of the loop has exited; no progress watchdog, no safe-state column, no end-of-run counts");
  }
  spdlog::info("rig id {} (HIL_RIG_ID of every process)", hil::rig::rig_id_text(rig_id));

  // ---- the run -------------------------------------------------------------------
  hil::transport::ShmSweep shm(plan.rig.domain_id);
  hil::launch::Supervisor sup(plan.children);
  hil::launch::RunOutcome outcome =
      hil::launch::RunPhases(plan, sup, observer, shm, {grace_s, progress_s}).run();
  const bool interrupted = outcome.stop_signal != 0;

  // ---- after every child is gone ---------------------------------------------
  // The collector and the launcher's participant go within a bound
  // (hil::app::ExitDeadline: Fast DDS 2.9.1 can hang deleting a writer).
  std::optional<hil::app::ExitDeadline> teardown;
  teardown.emplace(std::chrono::seconds(15), 1,
                   "hil launch: the collector's and the launcher's own DDS teardown (the run's result is unknown)",
                   [] { (void)hil::transport::ShmSweep::remove_own_families(); });
  bool csv_ok = true;
  try {
    observer.stop(std::chrono::milliseconds(interrupted ? 200 : 2000));
  } catch (const std::exception& e) {
    csv_ok = false;
    outcome.failures.push_back(std::string("run CSV: ") + e.what());
  }
  hil::launch::RunEnd end;
  end.counts = observer.counts();
  end.summary = observer.summary();
  end.reports = observer.processes();
  end.reports_at_end = observer.processes_at_end_of_run();
  end.latency = observer.latency();
  end.loop_wall_s = observer.loop_wall_s();
  end.collector_safe_entries = observer.safe_state_entries();
  observer_storage.reset();  // the launcher's participant: its /dev/shm files go with it
  teardown.reset();
  end.shm_removed = shm.sweep();
  end.shm_left = shm.left_by_children();

  // ---- summary ------------------------------------------------------------------
  const hil::launch::RunSummary summary = hil::launch::summarize(plan, options, sup.children(), outcome, end);
  int rc = summary.verdict.exit_code;
  std::cout << summary.text << std::flush;
  for (const auto& f : summary.failures) std::cerr << "hil launch: " << f << "\n";
  if (!metrics_path.empty()) {
    try {
      hil::run::write_json_file(metrics_path, summary.metrics);
      spdlog::info("wrote {}", metrics_path);
    } catch (const std::exception& e) {
      std::cerr << "hil launch: " << e.what() << "\n";
      if (rc == 0) rc = 1;
    }
  }
  if (!options.out_csv.empty() && csv_ok && end.counts.rows > 0) spdlog::info("wrote {}", options.out_csv);
  return rc;
}
