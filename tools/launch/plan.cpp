#include "plan.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "hil/core/problems.h"
#include "hil/recording/record_config.h"

namespace hil::launch {

namespace fs = std::filesystem;

namespace {

/// Restarts of the launcher's own monitor after a failure (it only watches).
constexpr int kObserverMaxRestarts = 3;

bool is_executable(const fs::path& p) { return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0; }

/// Inserts a process the launcher adds itself, started first, under a name
/// the rig file must leave free.
void add_own_process(rig::RigConfig& rig, const char* name, const char* executable, rig::ProcessRole role,
                     std::vector<std::string> args, const char* taken_by, int max_restarts) {
  for (const auto& p : rig.processes) {
    if (p.name == name) {
      throw ConfigError(rig.source + ": processes." + name + ": the name is taken by " + taken_by +
                        " (rename the process)");
    }
  }
  rig::ProcessConfig own;
  own.name = name;
  own.executable = executable;
  own.role = role;
  own.args = std::move(args);
  if (max_restarts > 0) {
    own.restart = rig::RestartPolicy::on_failure;
    own.max_restarts = max_restarts;
  }
  rig.processes.insert(rig.processes.begin(), std::move(own));
}

}  // namespace

std::string resolve_executable(const rig::ProcessConfig& p, const fs::path& bin_dir, const rig::RigConfig& rig) {
  const std::string key = "processes." + p.name + ".executable";
  const auto fail = [&](const std::string& why) {
    return ConfigError(rig.source + ": " + key + " = " + p.executable + ": " + why);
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

LaunchPlan make_plan(rig::RigConfig rig, const LaunchOptions& options, const fs::path& bin_dir) {
  LaunchPlan plan;
  plan.collect = options.collect;
  if (rig.processes.empty()) throw ConfigError(rig.source + ": processes: the rig has no process to launch");
  if (!plan.collect && !options.out_csv.empty()) {
    throw std::invalid_argument("--out needs the collector (drop --no-collect)");
  }
  // The rig's own processes (not the recorder the launcher may add, which
  // waits for a plant's SHUTDOWN): one of them must end on its own.
  if (std::none_of(rig.processes.begin(), rig.processes.end(), [](const rig::ProcessConfig& p) {
        return p.role == rig::ProcessRole::plant || p.role == rig::ProcessRole::loop;
      })) {
    throw ConfigError(rig.source + ": processes: no process has role plant or loop (the others have no end of " +
                      "their own, so the run would never end)");
  }
  plan.plant_name = rig.plant_name();
  // `record: {enabled: true, ...}`: hil-record joins the rig as process
  // "recorder"; the block is checked here (and again by hil-record, which
  // reads it from the rig file), so a bad key starts nothing. Never
  // restarted: a second hil-record would start a second session file; the
  // first keeps everything up to the failure (it opens as an unfinalized
  // session) and the run's result says so.
  if (rig.record && !rig.record.IsNull()) {
    if (recording::RecordConfig::parse(rig.record, rig.source).enabled) {
      add_own_process(rig, kRecorderName, "hil-record", rig::ProcessRole::recorder, {}, "record.enabled", 0);
      plan.records = true;
    }
  }
  // --monitor-summary: hil-monitor as process "monitor", outside the loop,
  // from the start (a participant that joins a running rig late can miss it:
  // docs/monitoring.md); stopped once the rig's processes are done, it prints
  // its final view and writes the summary on SIGTERM. Lockstep: normal
  // priority (not the monitor's nice 19), since there is no deadline to
  // protect and a niced monitor on a busy machine can miss a short run.
  if (!options.monitor_summary.empty()) {
    std::vector<std::string> args = {"--quiet", "--plain", "--summary-out",
                                     fs::absolute(options.monitor_summary).string()};
    if (rig.mode == rig::TimingMode::lockstep) args.insert(args.end(), {"--nice", "0"});
    add_own_process(rig, kMonitorName, "hil-monitor", rig::ProcessRole::monitor, std::move(args),
                    "--monitor-summary", kObserverMaxRestarts);
  }
  // Passive readers every writer waits for (so they see frame 0): the
  // collector and the recorder.
  const int added_observers = (plan.collect ? 1 : 0) + (plan.records ? 1 : 0);
  const std::string rig_abs = fs::absolute(options.rig_path).lexically_normal().string();
  // Lockstep with the collector: the collector is outside the loop, so a
  // writer's KEEP_LAST history is all that stands between a collector that
  // lags (a loaded machine, a lost shared-memory notification repaired at
  // the next heartbeat) and a lost row. In lockstep one sample per topic is
  // in flight, so a deeper history changes nothing in the loop itself.
  const int deep_depth = plan.collect && rig.mode == rig::TimingMode::lockstep ? kLockstepObserverDepth : 0;
  for (const auto& p : rig.processes) {
    ChildSpec s;
    s.name = p.name;
    s.role = p.role;
    s.path = resolve_executable(p, bin_dir, rig);
    s.restart = p.restart;
    s.max_restarts = p.max_restarts;
    // The project's programs take --rig/--name/--set (the hil-* command-line
    // convention, docs/architecture.md); any other program gets only its args.
    if (fs::path(s.path).filename().string().rfind("hil-", 0) == 0) {
      s.args = {"--rig", rig_abs, "--name", p.name};
      for (const auto& o : options.overrides) s.args.insert(s.args.end(), {"--set", o});
      if (added_observers > 0) {
        s.args.insert(s.args.end(),
                      {"--set", "timing.observers=" + std::to_string(rig.timing.observers + added_observers)});
      }
      if (deep_depth > rig.timing.depth) {
        s.args.insert(s.args.end(), {"--set", "timing.depth=" + std::to_string(deep_depth)});
      }
      if (options.log_level) s.args.insert(s.args.end(), {"--log-level", *options.log_level});
    }
    s.args.insert(s.args.end(), p.args.begin(), p.args.end());
    plan.children.push_back(std::move(s));
  }
  // The rig as its processes see it. (The deeper history needs nothing
  // here: the collector's and the recorder's readers are deep anyway.)
  rig.timing.observers += added_observers;
  plan.rig = std::move(rig);
  return plan;
}

}  // namespace hil::launch
