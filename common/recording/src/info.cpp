#include "hil/recording/info.h"

#include <cstdio>
#include <ctime>
#include <sstream>

namespace hil::recording {

namespace {

std::string iso(std::int64_t ns) {
  if (ns == 0) return "-";
  const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char b[40];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[64];
  std::snprintf(out, sizeof out, "%s.%03lldZ", b, static_cast<long long>((ns % 1'000'000'000) / 1'000'000));
  return out;
}

std::string meta(const nlohmann::json& m, const char* key) {
  return m.contains(key) ? m[key].get<std::string>() : std::string("-");
}

}  // namespace

nlohmann::json session_info(const SessionReader& session, bool check) {
  nlohmann::json j;
  j["file"] = session.path();
  j["finalized"] = session.finalized();
  j["metadata"] = session.metadata();
  const auto [start, end] = session.time_range();
  j["start_ns"] = start;
  j["end_ns"] = end;
  j["duration_s"] = end > start ? static_cast<double>(end - start) * 1e-9 : 0.0;
  std::uint64_t total = 0, lost = 0;
  nlohmann::json topics = nlohmann::json::array();
  for (const auto& s : session.summaries()) {
    nlohmann::json t;
    t["name"] = s.topic->name;
    t["type"] = s.topic->type_name;
    t["known_type"] = s.topic->type != nullptr;
    t["count"] = s.count;
    t["rate_hz"] = s.rate_hz();
    t["first_ns"] = s.first_ns;
    t["last_ns"] = s.last_ns;
    t["writers"] = s.writers;
    t["lost"] = {{"sequence_gap", s.sequence_gap_samples},
                 {"dds_sample_lost", s.dds_samples_lost},
                 {"queue_overflow", s.queue_dropped}};
    t["paused_dropped"] = s.paused_dropped;
    t["received"] = s.received;
    t["qos"] = nlohmann::json::parse(s.topic->qos_json, nullptr, false);
    total += s.count;
    lost += s.sequence_gap_samples + s.dds_samples_lost + s.queue_dropped;
    topics.push_back(t);
  }
  j["messages"] = total;
  j["lost"] = lost;
  j["topics"] = topics;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : session.events()) events.push_back({{"time_ns", e.time_ns}, {"kind", e.kind}, {"detail", e.detail}});
  j["events"] = events;
  if (check) j["integrity"] = session.integrity_check();
  return j;
}

std::string format_info(const nlohmann::json& j) {
  std::ostringstream os;
  const auto& m = j["metadata"];
  char line[512];
  os << "file:       " << j["file"].get<std::string>()
     << (j["finalized"].get<bool>() ? "" : "  (NOT finalized: the recorder did not close it; holds what it had flushed)")
     << "\n";
  os << "format:     " << meta(m, "format") << " " << meta(m, "format_version") << ", recorded by "
     << meta(m, "recorder") << " " << meta(m, "version") << " on " << meta(m, "host") << "\n";
  os << "rig:        " << meta(m, "rig_name") << " (" << meta(m, "rig_file") << "), " << meta(m, "mode")
     << " mode, domain " << meta(m, "domain_id") << "\n";
  os << "scenario:   " << meta(m, "scenario") << ", controller " << meta(m, "controller_mode") << ", "
     << meta(m, "step_count") << " steps at " << meta(m, "rate_hz") << " Hz\n";
  std::snprintf(line, sizeof line, "duration:   %.6f s\n", j["duration_s"].get<double>());
  os << line;
  os << "start:      " << iso(j["start_ns"].get<std::int64_t>()) << "  (" << j["start_ns"].get<std::int64_t>()
     << " ns)\n";
  os << "end:        " << iso(j["end_ns"].get<std::int64_t>()) << "  (" << j["end_ns"].get<std::int64_t>() << " ns)\n";
  os << "messages:   " << j["messages"].get<std::uint64_t>() << " in " << j["topics"].size() << " topics; lost: "
     << j["lost"].get<std::uint64_t>() << "\n";
  if (j.contains("integrity")) os << "integrity:  " << j["integrity"].get<std::string>() << "\n";
  os << "\n";
  std::snprintf(line, sizeof line, "%-20s %-22s %9s %10s %8s %8s %8s %8s %8s\n", "topic", "type", "count", "rate_hz",
                "writers", "seq_gap", "dds_lost", "queue", "paused");
  os << line;
  for (const auto& t : j["topics"]) {
    std::snprintf(line, sizeof line, "%-20s %-22s %9llu %10.1f %8llu %8llu %8llu %8llu %8llu\n",
                  t["name"].get<std::string>().c_str(), t["type"].get<std::string>().c_str(),
                  static_cast<unsigned long long>(t["count"].get<std::uint64_t>()), t["rate_hz"].get<double>(),
                  static_cast<unsigned long long>(t["writers"].get<std::uint64_t>()),
                  static_cast<unsigned long long>(t["lost"]["sequence_gap"].get<std::uint64_t>()),
                  static_cast<unsigned long long>(t["lost"]["dds_sample_lost"].get<std::uint64_t>()),
                  static_cast<unsigned long long>(t["lost"]["queue_overflow"].get<std::uint64_t>()),
                  static_cast<unsigned long long>(t["paused_dropped"].get<std::uint64_t>()));
    os << line;
  }
  if (!j["events"].empty()) {
    os << "\nevents:\n";
    for (const auto& e : j["events"]) {
      os << "  " << iso(e["time_ns"].get<std::int64_t>()) << "  " << e["kind"].get<std::string>();
      const auto d = e["detail"].get<std::string>();
      if (!d.empty()) os << ": " << d;
      os << "\n";
    }
  }
  return os.str();
}

}  // namespace hil::recording
