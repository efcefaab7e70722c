#include "hil/recording/record_config.h"

#include <set>
#include <sstream>

#include "hil/config/yaml_reader.h"
#include "hil/rig/rig_config.h"
#include "hil/rig/topics.h"

namespace hil::recording {

namespace {

std::vector<std::string> string_list(const config::Section& s, const std::string& key) {
  std::vector<std::string> out;
  if (!s.has(key)) return out;
  s.accept(key);
  const YAML::Node n = s.node()[key];
  if (!n.IsSequence()) {
    s.add_problem(key, YAML::Dump(n), "must be a list of strings");
    return out;
  }
  for (const auto& e : n) {
    if (!e.IsScalar()) {
      s.add_problem(key, YAML::Dump(e), "must be a list of strings");
      continue;
    }
    out.push_back(e.Scalar());
  }
  return out;
}

std::string known_topics() {
  std::string s;
  for (const auto& t : rig::kTopics) s += (s.empty() ? "" : ", ") + std::string(t.key);
  return s;
}

std::string known_type_names() {
  std::string s;
  for (const auto* t : recording::known_types()) s += (s.empty() ? "" : ", ") + std::string(t->type_name);
  return s;
}

/// A rig topic by key or name.
std::optional<rig::Topic> rig_topic(const std::string& text) {
  if (auto t = rig::topic_from_key(text)) return t;
  for (const auto& t : rig::kTopics) {
    if (t.name == text) return t.topic;
  }
  return std::nullopt;
}

std::string_view type_of(rig::Topic t) {
  switch (t) {
    case rig::Topic::sensor_frame: return "hil_idl::SensorFrame";
    case rig::Topic::plant_truth: return "hil_idl::PlantTruth";
    case rig::Topic::road_sample: return "hil_idl::RoadSample";
    case rig::Topic::plant_state: return "hil_idl::PlantState";
    case rig::Topic::force_demand: return "hil_idl::ForceDemand";
    case rig::Topic::valve_command: return "hil_idl::ValveCommand";
    case rig::Topic::gains: return "hil_idl::Gains";
    case rig::Topic::rig_command: return "hil_idl::RigCommand";
    case rig::Topic::rig_status: return "hil_idl::RigStatus";
    case rig::Topic::health: return "hil_idl::Health";
  }
  return {};
}

std::string json_gains(const Gains& g) {
  std::ostringstream os;
  os.precision(17);
  os << "{\"lambda1\":" << g.lambda1 << ",\"lambda2\":" << g.lambda2 << ",\"lambda3\":" << g.lambda3
     << ",\"lambda4\":" << g.lambda4 << ",\"lambda5\":" << g.lambda5 << ",\"eps_force\":" << g.eps_force
     << ",\"phi_force\":" << g.phi_force << ",\"eps_valve\":" << g.eps_valve << ",\"phi_valve\":" << g.phi_valve
     << "}";
  return os.str();
}

}  // namespace

RecordConfig RecordConfig::parse(const YAML::Node& node, const std::string& where) {
  RecordConfig c;
  if (!node || node.IsNull()) return c;
  YAML::Node root;
  root["record"] = node;
  config::YamlReader reader(root, where);
  auto top = reader.root();
  if (!node.IsMap()) {
    top.add_problem("record", YAML::Dump(node), "must be a map (enabled, file, topics, ...)");
    reader.finish();
    return c;
  }
  auto s = top.child("record");
  c.enabled = s.get_bool("enabled", c.enabled);
  c.file = s.get_string("file", c.file);
  c.topics = string_list(s, "topics");
  c.exclude = string_list(s, "exclude");
  c.extra = string_list(s, "extra");
  c.flush_ms = s.get_int("flush_ms", c.flush_ms);
  c.queue = s.get_int("queue", static_cast<int>(c.queue));
  c.max_size_mb = s.get_double("max_size_mb", c.max_size_mb);
  c.paused = s.get_bool("paused", c.paused);
  c.overwrite = s.get_bool("overwrite", c.overwrite);
  c.sync_full = s.get_choice("sync", "normal", {"normal", "full"}) == "full";
  if (c.flush_ms < 1 || c.flush_ms > 1000) s.add_problem("flush_ms", std::to_string(c.flush_ms), "must be in [1, 1000]");
  if (c.queue < 1024) s.add_problem("queue", std::to_string(c.queue), "must be >= 1024");
  if (c.max_size_mb < 0) s.add_problem("max_size_mb", std::to_string(c.max_size_mb), "must be >= 0 (0: no cap)");
  if (c.enabled && c.file.empty()) s.add_problem("file", "<absent>", "a recording needs a session file");
  for (const auto& t : c.topics) {
    if (!rig_topic(t)) s.add_problem("topics", t, "unknown rig topic (known: " + known_topics() + ")");
  }
  for (const auto& t : c.exclude) {
    if (!rig_topic(t)) s.add_problem("exclude", t, "unknown rig topic (known: " + known_topics() + ")");
  }
  for (const auto& e : c.extra) {
    const auto colon = e.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == e.size()) {
      s.add_problem("extra", e, "must be name:Type (e.g. bench/fast:SensorFrame)");
    } else if (find_type(e.substr(colon + 1)) == nullptr) {
      s.add_problem("extra", e, "unknown type (known: " + known_type_names() + ")");
    }
  }
  reader.finish();
  return c;
}

std::vector<RecordTopic> select_topics(const rig::RigConfig& rig, const std::vector<std::string>& allow,
                                       const std::vector<std::string>& block, const std::vector<std::string>& extra,
                                       std::int32_t reader_depth) {
  Problems problems;
  std::set<rig::Topic> chosen;
  if (allow.empty()) {
    for (const auto& t : rig::kTopics) chosen.insert(t.topic);
  }
  for (const auto& a : allow) {
    if (auto t = rig_topic(a)) {
      chosen.insert(*t);
    } else {
      problems.push_back({"topics", a, "unknown rig topic (known: " + known_topics() + ")"});
    }
  }
  for (const auto& b : block) {
    if (auto t = rig_topic(b)) {
      chosen.erase(*t);
    } else {
      problems.push_back({"exclude", b, "unknown rig topic (known: " + known_topics() + ")"});
    }
  }
  std::vector<RecordTopic> out;
  for (const auto& t : rig::kTopics) {
    if (!chosen.count(t.topic)) continue;
    RecordTopic r;
    r.name = std::string(t.name);
    r.type = find_type(type_of(t.topic));
    r.qos = rig.qos_of(t.topic);
    r.reader_qos = rig::observer_qos(r.qos, reader_depth);
    out.push_back(std::move(r));
  }
  for (const auto& e : extra) {
    const auto colon = e.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == e.size()) {
      problems.push_back({"extra", e, "must be name:Type (e.g. bench/fast:SensorFrame)"});
      continue;
    }
    RecordTopic r;
    r.name = e.substr(0, colon);
    r.type = find_type(e.substr(colon + 1));
    if (r.type == nullptr) {
      problems.push_back({"extra", e, "unknown type (known: " + known_type_names() + ")"});
      continue;
    }
    bool dup = false;
    for (const auto& o : out) dup = dup || o.name == r.name;
    if (dup) {
      problems.push_back({"extra", e, "topic already recorded"});
      continue;
    }
    r.qos = rig.qos_of(rig::Topic::plant_truth);  // a data topic's QoS
    r.reader_qos = rig::observer_qos(r.qos, reader_depth);
    out.push_back(std::move(r));
  }
  if (out.empty() && problems.empty()) problems.push_back({"topics", "<none>", "nothing left to record"});
  throw_if_any(problems, "topic selection");
  return out;
}

std::map<std::string, std::string> rig_metadata(const rig::RigConfig& rig) {
  std::map<std::string, std::string> m;
  const auto& c = rig.scenario.controller;
  m["rig_file"] = rig.source;
  m["rig_name"] = rig.name;
  m["scenario"] = rig.scenario.name;
  m["scenario_file"] = rig.scenario_path;
  m["mode"] = std::string(rig::to_string(rig.mode));
  m["domain_id"] = std::to_string(rig.domain_id);
  {
    std::ostringstream os;
    os.precision(17);
    os << rig.scenario.sim.rate_hz;
    m["rate_hz"] = os.str();
  }
  m["step_count"] = std::to_string(rig.step_count());
  m["controller_mode"] = config::to_string(c.mode);
  m["controller_cascade"] = c.uses_cascade() ? "1" : "0";
  m["controller_tuned"] = c.uses_tuner() ? "1" : "0";
  m["initial_gains"] = json_gains(c.gains);
  m["plant_process"] = rig.plant_name();  // role: plant (rig_config.h); empty: none
  return m;
}

}  // namespace hil::recording
