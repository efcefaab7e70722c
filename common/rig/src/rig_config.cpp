#include "hil/rig/rig_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "hil/config/yaml_reader.h"

namespace hil::rig {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || base_dir.empty()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string node_text(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "<empty>";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

/// A list of strings at `key` of `s` (marks it used); problems name each entry.
std::vector<std::string> read_string_list(const config::Section& s, const std::string& key,
                                          const std::vector<std::string>& fallback) {
  if (!s.has(key)) return fallback;
  s.accept(key);
  const YAML::Node n = s.node()[key];
  std::vector<std::string> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence()) {
    s.add_problem(key, node_text(n), "must be a list of strings");
    return fallback;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      s.add_problem(key + "[" + std::to_string(i) + "]", node_text(n[i]), "must be a string");
      continue;
    }
    out.push_back(n[i].Scalar());
  }
  return out;
}

void read_timing(const config::Section& s, TimingConfig& t) {
  t.observers = s.get_int("observers", t.observers);
  t.match_timeout_s = s.get_double("match_timeout_s", t.match_timeout_s);
  t.command_timeout_s = s.get_double("command_timeout_s", t.command_timeout_s);
  t.gains_timeout_s = s.get_double("gains_timeout_s", t.gains_timeout_s);
  t.lease_s = s.get_double("lease_s", t.lease_s);
  t.depth = s.get_int("depth", t.depth);
  t.observer_depth = s.get_int("observer_depth", t.observer_depth);
  t.status_period_s = s.get_double("status_period_s", t.status_period_s);
  t.frame_window = s.get_int("frame_window", t.frame_window);
  t.stall_timeout_s = s.get_double("stall_timeout_s", t.stall_timeout_s);
  t.wait_for = read_string_list(s, "wait_for", t.wait_for);
}

void read_safe_state(const config::Section& s, sim::SafeStateConfig& c) {
  c.max_missed_commands = s.get_int("max_missed_commands", c.max_missed_commands);
  c.safe_i_sv_m = s.get_double("safe_i_sv_m", c.safe_i_sv_m);
  c.hold_s = s.get_double("hold_s", c.hold_s);
  c.resume_after = s.get_int("resume_after", c.resume_after);
}

void read_realtime(const config::Section& s, RealtimeConfig& c) {
  c.sched_fifo_priority = s.get_int("sched_fifo_priority", c.sched_fifo_priority);
  c.dds_thread_priority = s.get_int("dds_thread_priority", c.dds_thread_priority);
  c.cpu = s.get_int("cpu", c.cpu);
  c.mlockall = s.get_bool("mlockall", c.mlockall);
  c.deadline_periods = s.get_double("deadline_periods", c.deadline_periods);
  c.cpu_budget = s.get_double("cpu_budget", c.cpu_budget);
  c.cpu_budget_window_s = s.get_double("cpu_budget_window_s", c.cpu_budget_window_s);
}

void read_processes(const config::Section& s, std::vector<ProcessConfig>& out) {
  for (const std::string& name : s.keys()) {
    const config::Section p = s.child(name);
    ProcessConfig pc;
    pc.name = name;
    if (!p.has("executable")) p.add_problem("executable", "<absent>", "every process needs an executable");
    pc.executable = p.get_string("executable", "");
    pc.args = read_string_list(p, "args", {});
    const std::string role = p.get_choice("role", "loop", {"plant", "loop", "recorder", "monitor", "auxiliary"});
    for (const auto r : {ProcessRole::plant, ProcessRole::loop, ProcessRole::recorder, ProcessRole::monitor,
                         ProcessRole::auxiliary}) {
      if (to_string(r) == role) pc.role = r;
    }
    if (pc.role == ProcessRole::plant) {
      for (const auto& other : out) {
        if (other.role == ProcessRole::plant) {
          p.add_problem("role", role, "process '" + other.name + "' is the plant already (at most one role: plant)");
        }
      }
    }
    const std::string restart = p.get_choice("restart", "never", {"never", "on_failure"});
    pc.restart = restart == "on_failure" ? RestartPolicy::on_failure : RestartPolicy::never;
    pc.max_restarts = p.get_int("max_restarts", pc.max_restarts);
    pc.cpu = p.get_int("cpu", pc.cpu);
    if (pc.max_restarts < 0) p.add_problem("max_restarts", std::to_string(pc.max_restarts), "must be >= 0");
    if (pc.cpu < -1) p.add_problem("cpu", std::to_string(pc.cpu), "must be a CPU index >= 0, or -1 (no pinning)");
    if (name.empty() || name.size() > 64) s.add_problem(name, name, "a process name must have 1..64 characters");
    out.push_back(std::move(pc));
  }
}

/// The participant block: hil::transport's own parser, with profiles_file
/// resolved against the rig file and domain_id / name refused (they are the
/// rig's and the process's).
transport::ParticipantConfig read_transport(const config::Section& top, const std::string& base_dir) {
  if (!top.has("transport")) return {};
  top.accept("transport");
  YAML::Node n = YAML::Clone(top.node()["transport"]);
  if (n.IsNull()) return {};
  if (!n.IsMap()) {
    top.add_problem("transport", node_text(n), "must be a map (hil::transport participant keys)");
    return {};
  }
  if (n["domain_id"]) top.add_problem("transport.domain_id", node_text(n["domain_id"]), "set domain_id at the top level of the rig file");
  if (n["name"]) top.add_problem("transport.name", node_text(n["name"]), "the participant name is the process name");
  n.remove("domain_id");
  n.remove("name");
  if (n["profiles_file"] && n["profiles_file"].IsScalar()) {
    n["profiles_file"] = resolve(base_dir, n["profiles_file"].Scalar());
  }
  Problems problems;
  transport::ParticipantConfig c = transport::ParticipantConfig::parse(n, problems, "transport.");
  for (const auto& p : problems) top.add_problem(p.key, p.value, p.why);
  return c;
}

/// `qos:` overrides on top of the defaults: the default as YAML, the user's
/// keys replacing its keys, parsed by hil::transport (so the merged result is
/// validated as a whole and every problem names qos.<topic>.<key>).
void read_qos(const config::Section& top, const QosDefaults& defaults,
              std::array<transport::QosConfig, kTopicCount>& out) {
  for (std::size_t i = 0; i < kTopicCount; ++i) out[i] = default_qos(static_cast<Topic>(i), defaults);
  if (!top.has("qos")) return;
  top.accept("qos");
  const YAML::Node q = top.node()["qos"];
  if (q.IsNull()) return;
  if (!q.IsMap()) {
    top.add_problem("qos", node_text(q), "must be a map of topic: {qos keys}");
    return;
  }
  std::string known;
  for (const auto& t : kTopics) known += (known.empty() ? "" : ", ") + std::string(t.key);
  for (const auto& kv : q) {
    const std::string key = kv.first.Scalar();
    const auto topic = topic_from_key(key);
    if (!topic) {
      top.add_problem("qos." + key, node_text(kv.second), "unknown topic (known: " + known + ")");
      continue;
    }
    if (!kv.second.IsMap()) {
      top.add_problem("qos." + key, node_text(kv.second), "must be a map of QoS keys");
      continue;
    }
    const std::size_t idx = static_cast<std::size_t>(*topic);
    YAML::Node merged = YAML::Load(qos_to_yaml(out[idx]));
    for (const auto& e : kv.second) merged[e.first.Scalar()] = e.second;
    const YAML::Node h = kv.second["history"];
    if (h && h.IsScalar() && h.Scalar() == "keep_all" && !kv.second["depth"]) merged.remove("depth");
    Problems problems;
    out[idx] = transport::QosConfig::parse(merged, problems, "qos." + key + ".");
    for (const auto& p : problems) top.add_problem(p.key, p.value, p.why);
  }
}

config::Scenario read_scenario(const config::Section& top, const std::string& where, const std::string& base_dir,
                               const std::vector<std::string>& scenario_overrides, std::string& scenario_path) {
  if (!top.has("scenario")) {
    top.add_problem("scenario", "<absent>", "a rig needs a scenario (a file relative to the rig file, or a map)");
    return {};
  }
  top.accept("scenario");
  const YAML::Node n = top.node()["scenario"];
  if (n.IsScalar()) {
    scenario_path = resolve(base_dir, n.Scalar());
    if (!fs::is_regular_file(scenario_path)) {
      top.add_problem("scenario", n.Scalar(), "no such file (" + scenario_path + ")");
      return {};
    }
    // Errors inside name the scenario file and its keys.
    return config::load_scenario(scenario_path, scenario_overrides);
  }
  if (n.IsMap()) {
    YAML::Node inline_root = YAML::Clone(n);
    for (const auto& o : scenario_overrides) config::apply_override(inline_root, o);
    return config::parse_scenario(inline_root, where + " (scenario:)", base_dir);
  }
  top.add_problem("scenario", node_text(n), "must be a file path or a scenario map");
  return {};
}

}  // namespace

std::string_view to_string(RestartPolicy p) noexcept { return p == RestartPolicy::never ? "never" : "on_failure"; }

std::string_view to_string(ProcessRole r) noexcept {
  switch (r) {
    case ProcessRole::plant: return "plant";
    case ProcessRole::loop: return "loop";
    case ProcessRole::recorder: return "recorder";
    case ProcessRole::monitor: return "monitor";
    case ProcessRole::auxiliary: return "auxiliary";
  }
  return "loop";
}

Problems TimingConfig::validate(const std::string& k) const {
  Problems p;
  require(p, observers >= 0 && observers <= 64, k + ".observers", observers, "must be in [0, 64]");
  // Upper bounds: beyond an hour a timeout is a typo (1e12 s would overflow the ns clocks).
  require(p, std::isfinite(match_timeout_s) && match_timeout_s > 0.0 && match_timeout_s <= kMaxTimeoutS,
          k + ".match_timeout_s", match_timeout_s, "must be in (0, 3600] s");
  require(p, std::isfinite(command_timeout_s) && command_timeout_s > 0.0 && command_timeout_s <= kMaxTimeoutS,
          k + ".command_timeout_s", command_timeout_s, "must be in (0, 3600] s");
  require(p, std::isfinite(gains_timeout_s) && gains_timeout_s > 0.0 && gains_timeout_s <= kMaxTimeoutS,
          k + ".gains_timeout_s", gains_timeout_s, "must be in (0, 3600] s");
  require(p, std::isfinite(lease_s) && lease_s >= 0.01 && lease_s < 1e6, k + ".lease_s", lease_s,
          "must be in [0.01, 1e6) s");
  require(p, depth >= 1 && depth <= 100000, k + ".depth", depth, "must be in [1, 100000]");
  require(p, observer_depth >= 1 && observer_depth <= 100000, k + ".observer_depth", observer_depth,
          "must be in [1, 100000]");
  require(p, std::isfinite(status_period_s) && status_period_s >= 0.01 && status_period_s <= kMaxTimeoutS,
          k + ".status_period_s", status_period_s, "must be in [0.01, 3600] s");
  require(p, frame_window >= 1 && frame_window <= 1000000, k + ".frame_window", frame_window,
          "must be in [1, 1e6] frames");
  require(p,
          stall_timeout_s == 0.0 || (std::isfinite(stall_timeout_s) && stall_timeout_s >= 2.0 * status_period_s &&
                                     stall_timeout_s <= kMaxTimeoutS),
          k + ".stall_timeout_s", stall_timeout_s,
          "must be 0 (off) or in [2 × status_period_s, 3600] s (the plant reports its cycles every status period)");
  for (std::size_t i = 0; i < wait_for.size(); ++i) {
    if (wait_for[i].empty() || wait_for[i].size() > 64) {
      p.push_back({k + ".wait_for[" + std::to_string(i) + "]", wait_for[i], "must be a process name of 1..64 characters"});
    }
  }
  return p;
}

Problems RealtimeConfig::validate(const std::string& k) const {
  Problems p;
  require(p, sched_fifo_priority >= 0 && sched_fifo_priority <= 99, k + ".sched_fifo_priority", sched_fifo_priority,
          "must be in [0, 99] (0: normal scheduling)");
  require(p, dds_thread_priority >= -1 && dds_thread_priority <= 99, k + ".dds_thread_priority", dds_thread_priority,
          "must be in [-1, 99] (-1: one below sched_fifo_priority, 0: normal scheduling)");
  require(p, dds_thread_priority <= 0 || sched_fifo_priority <= 0 || dds_thread_priority < sched_fifo_priority,
          k + ".dds_thread_priority", dds_thread_priority,
          "must be below " + k + ".sched_fifo_priority (" + std::to_string(sched_fifo_priority) +
              "): a middleware thread that spins at the cyclic thread's priority or above starves it");
  require(p, std::isfinite(cpu_budget) && cpu_budget >= 0.0 && cpu_budget <= 1.0, k + ".cpu_budget", cpu_budget,
          "must be in [0, 1] (share of a window; 0: no CPU watchdog)");
  require(p, std::isfinite(cpu_budget_window_s) && cpu_budget_window_s >= 0.05 && cpu_budget_window_s <= 60.0,
          k + ".cpu_budget_window_s", cpu_budget_window_s, "must be in [0.05, 60] s");
  require(p, cpu >= -1, k + ".cpu", cpu, "must be a CPU index >= 0, or -1 (no pinning)");
  require(p, std::isfinite(deadline_periods) && deadline_periods >= 1.0 && deadline_periods <= 1e6,
          k + ".deadline_periods", deadline_periods, "must be in [1, 1e6] periods");
  return p;
}

transport::ParticipantConfig RigConfig::participant(const std::string& process_name) const {
  transport::ParticipantConfig c = transport;
  c.domain_id = domain_id;
  c.name = process_name;
  return c;
}

std::string RigConfig::plant_name() const {
  for (const auto& p : processes) {
    if (p.role == ProcessRole::plant) return p.name;
  }
  return "";
}

const ProcessConfig* RigConfig::process(const std::string& n) const {
  for (const auto& p : processes) {
    if (p.name == n) return &p;
  }
  return nullptr;
}

QosDefaults RigConfig::qos_defaults() const {
  QosDefaults d;
  d.mode = mode;
  d.period_s = period_s();
  d.deadline_periods = realtime.deadline_periods;
  d.lease_s = timing.lease_s;
  d.depth = timing.depth;
  return d;
}

transport::QosConfig RigConfig::writer_qos_of(Topic t) const {
  transport::QosConfig q = qos_of(t);
  if (info(t).data && timing.observers > 0 && q.history == transport::History::keep_last) {
    q.depth = std::max(q.depth, timing.observer_depth);
  }
  return q;
}

void split_overrides(const std::vector<std::string>& overrides, std::vector<std::string>& rig_overrides,
                     std::vector<std::string>& scenario_overrides) {
  static const std::string prefix = "scenario.";
  for (const auto& o : overrides) {
    if (o.rfind(prefix, 0) == 0) {
      scenario_overrides.push_back(o.substr(prefix.size()));
    } else {
      rig_overrides.push_back(o);
    }
  }
}

RigConfig parse_rig(const YAML::Node& root, const std::string& where, const std::string& base_dir,
                    const std::vector<std::string>& scenario_overrides) {
  config::YamlReader reader(root, where);
  config::Section top = reader.root();
  RigConfig rig;
  rig.source = where;
  rig.base_dir = base_dir;
  rig.name = top.get_string("name", fs::path(where).stem().string());
  rig.description = top.get_string("description", "");
  const std::string mode = top.get_choice("mode", "lockstep", {"lockstep", "realtime"});
  rig.mode = mode == "realtime" ? TimingMode::realtime : TimingMode::lockstep;
  const int domain = top.get_int("domain_id", 0);
  if (domain < 0 || domain > 232) {
    top.add_problem("domain_id", std::to_string(domain), "must be in [0, 232]");
  } else {
    rig.domain_id = static_cast<std::uint32_t>(domain);
  }
  rig.transport = read_transport(top, base_dir);
  rig.timing.frame_window =
      rig.mode == TimingMode::realtime ? TimingConfig::kRealtimeFrameWindow : TimingConfig::kLockstepFrameWindow;
  read_timing(top.child("timing"), rig.timing);
  read_safe_state(top.child("safe_state"), rig.safe_state);
  read_realtime(top.child("realtime"), rig.realtime);
  read_processes(top.child("processes"), rig.processes);
  if (top.has("record")) {
    top.accept("record");
    rig.record = YAML::Clone(top.node()["record"]);
  }
  reader.add(rig.timing.validate());
  reader.add(rig.realtime.validate());

  // The scenario (its own file and messages) before the keys that depend on it.
  bool scenario_ok = true;
  try {
    rig.scenario = read_scenario(top, where, base_dir, scenario_overrides, rig.scenario_path);
  } catch (const ConfigError& e) {
    scenario_ok = false;
    // Keep the scenario's own lines (they name its file) and the rig's problems together.
    std::string text = e.what();
    if (!text.empty() && text.back() == '\n') text.pop_back();
    top.add_problem("scenario", rig.scenario_path.empty() ? "<inline>" : rig.scenario_path,
                    "invalid scenario:\n" + text);
  }
  if (scenario_ok) reader.add(rig.safe_state.validate(rig.scenario.plant.actuator.spool_stroke_m));
  read_qos(top, rig.qos_defaults(), rig.qos);
  reader.finish();
  return rig;
}

RigConfig load_rig(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> rig_overrides;
  std::vector<std::string> scenario_overrides;
  split_overrides(overrides, rig_overrides, scenario_overrides);
  YAML::Node root = config::load_yaml_file(path);
  for (const auto& o : rig_overrides) config::apply_override(root, o);
  const std::string base = fs::path(path).parent_path().string();
  return parse_rig(root, path, base, scenario_overrides);
}

std::string qos_to_yaml(const transport::QosConfig& q) {
  std::ostringstream os;
  os << "{reliability: " << transport::to_string(q.reliability) << ", history: " << transport::to_string(q.history);
  if (q.history == transport::History::keep_last) os << ", depth: " << q.depth;
  os << ", durability: " << transport::to_string(q.durability)
     << ", deadline_s: " << (q.deadline_s ? num(*q.deadline_s) : std::string("none"))
     << ", liveliness: " << transport::to_string(q.liveliness)
     << ", lease_duration_s: " << (q.lease_duration_s ? num(*q.lease_duration_s) : std::string("infinite"));
  if (q.data_sharing) os << ", data_sharing: " << transport::to_string(*q.data_sharing);
  if (q.heartbeat_period_s) os << ", heartbeat_period_s: " << num(*q.heartbeat_period_s);
  os << "}";
  return os.str();
}

}  // namespace hil::rig
