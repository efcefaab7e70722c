#include "hil/transport/qos.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

#include "yaml_util.h"

namespace hil::transport {

namespace dds = eprosima::fastdds::dds;

namespace {

constexpr std::array<std::pair<std::string_view, Reliability>, 2> kReliability{{
    {"reliable", Reliability::reliable},
    {"best_effort", Reliability::best_effort},
}};
constexpr std::array<std::pair<std::string_view, History>, 2> kHistory{{
    {"keep_last", History::keep_last},
    {"keep_all", History::keep_all},
}};
constexpr std::array<std::pair<std::string_view, Durability>, 2> kDurability{{
    {"volatile", Durability::volatile_},
    {"transient_local", Durability::transient_local},
}};
constexpr std::array<std::pair<std::string_view, Liveliness>, 3> kLiveliness{{
    {"automatic", Liveliness::automatic},
    {"manual_by_participant", Liveliness::manual_by_participant},
    {"manual_by_topic", Liveliness::manual_by_topic},
}};
constexpr std::array<std::pair<std::string_view, DataSharing>, 2> kDataSharing{{
    {"auto", DataSharing::automatic},
    {"off", DataSharing::off},
}};

template <class E, std::size_t N>
std::string_view name_of(const std::array<std::pair<std::string_view, E>, N>& names, E v) noexcept {
  for (const auto& [name, value] : names) {
    if (value == v) return name;
  }
  return "?";
}

// Largest history depth accepted: far above any sane rig value, small
// enough that the preallocated history cannot exhaust memory.
constexpr std::int32_t kMaxDepth = 100000;
// DDS Duration_t holds int32 seconds.
constexpr double kMaxSeconds = 2.0e9;

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

template <class QosT>
void apply_common(const QosConfig& q, QosT& out) {
  out.reliability().kind = q.reliability == Reliability::reliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                  : dds::BEST_EFFORT_RELIABILITY_QOS;
  if (q.history == History::keep_last) {
    out.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    out.history().depth = q.depth;
    // Keyless topics have one instance: resource limits must hold `depth`.
    auto& rl = out.resource_limits();
    if (rl.max_samples_per_instance > 0 && rl.max_samples_per_instance < q.depth) {
      rl.max_samples_per_instance = q.depth;
    }
    if (rl.max_samples > 0 && rl.max_samples < q.depth) rl.max_samples = q.depth;
  } else {
    out.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  }
  out.durability().kind = q.durability == Durability::volatile_ ? dds::VOLATILE_DURABILITY_QOS
                                                                : dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  out.deadline().period = to_duration(q.deadline_s);
  switch (q.liveliness) {
    case Liveliness::automatic:
      out.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
      break;
    case Liveliness::manual_by_participant:
      out.liveliness().kind = dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
      break;
    case Liveliness::manual_by_topic:
      out.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      break;
  }
  out.liveliness().lease_duration = to_duration(q.lease_duration_s);
  // Fast DDS requires announcement_period < lease_duration.
  out.liveliness().announcement_period =
      q.lease_duration_s ? to_duration(*q.lease_duration_s / 3.0) : to_duration(std::nullopt);
  if (q.data_sharing == DataSharing::automatic) {
    out.data_sharing().automatic();
  } else if (q.data_sharing == DataSharing::off) {
    out.data_sharing().off();
  }
}

}  // namespace

std::string_view to_string(Reliability v) noexcept { return name_of(kReliability, v); }
std::string_view to_string(History v) noexcept { return name_of(kHistory, v); }
std::string_view to_string(Durability v) noexcept { return name_of(kDurability, v); }
std::string_view to_string(Liveliness v) noexcept { return name_of(kLiveliness, v); }
std::string_view to_string(DataSharing v) noexcept { return name_of(kDataSharing, v); }

eprosima::fastrtps::Duration_t to_duration(std::optional<double> seconds) noexcept {
  if (!seconds || !std::isfinite(*seconds) || *seconds >= kMaxSeconds) return eprosima::fastrtps::c_TimeInfinite;
  const double s = std::max(0.0, *seconds);
  const double whole = std::floor(s);
  auto sec = static_cast<std::int32_t>(whole);
  auto nsec = static_cast<std::uint32_t>(std::llround((s - whole) * 1e9));
  if (nsec >= 1000000000U) {
    ++sec;
    nsec -= 1000000000U;
  }
  return eprosima::fastrtps::Duration_t(sec, nsec);
}

Problems QosConfig::validate() const {
  Problems p;
  if (history == History::keep_last && (depth < 1 || depth > kMaxDepth)) {
    p.push_back({"depth", std::to_string(depth), "must be in [1, " + std::to_string(kMaxDepth) + "] with keep_last"});
  }
  if (deadline_s && !(std::isfinite(*deadline_s) && *deadline_s > 0.0 && *deadline_s < kMaxSeconds)) {
    p.push_back({"deadline_s", number_text(*deadline_s), "must be > 0 s and finite (or none)"});
  }
  if (deadline_s && std::isfinite(*deadline_s) && *deadline_s > 0.0 && *deadline_s < 1e-6) {
    p.push_back({"deadline_s", number_text(*deadline_s), "must be >= 1 us (DDS timer resolution)"});
  }
  if (lease_duration_s &&
      !(std::isfinite(*lease_duration_s) && *lease_duration_s > 0.0 && *lease_duration_s < kMaxSeconds)) {
    p.push_back({"lease_duration_s", number_text(*lease_duration_s), "must be > 0 s and finite (or infinite)"});
  }
  if (heartbeat_period_s &&
      !(std::isfinite(*heartbeat_period_s) && *heartbeat_period_s >= 1e-3 && *heartbeat_period_s < kMaxSeconds)) {
    p.push_back({"heartbeat_period_s", number_text(*heartbeat_period_s), "must be >= 0.001 s and finite (or default)"});
  }
  if (liveliness != Liveliness::automatic && !lease_duration_s) {
    p.push_back({"lease_duration_s", "infinite",
                 "a manual liveliness (" + std::string(to_string(liveliness)) + ") needs a finite lease"});
  }
  return p;
}

QosConfig QosConfig::parse(const YAML::Node& node, Problems& problems, const std::string& key_prefix) {
  QosConfig q;
  if (!node.IsDefined() || node.IsNull()) return q;
  if (!node.IsMap()) {
    problems.push_back({detail::node_key(key_prefix, "qos"), detail::node_text(node), "must be a map of QoS keys"});
    return q;
  }
  detail::check_unknown_keys(node,
                             {"reliability", "history", "depth", "durability", "deadline_s", "liveliness",
                              "lease_duration_s", "data_sharing", "heartbeat_period_s"},
                             key_prefix, problems);
  const auto& k = key_prefix;
  if (const auto n = node["reliability"]) detail::read_enum(n, k + "reliability", kReliability, q.reliability, problems);
  if (const auto n = node["history"]) detail::read_enum(n, k + "history", kHistory, q.history, problems);
  if (const auto n = node["depth"]) {
    if (detail::read_int<std::int32_t>(n, k + "depth", 1, kMaxDepth, q.depth, problems) &&
        q.history == History::keep_all) {
      problems.push_back({k + "depth", n.Scalar(), "depth applies to history keep_last only (history is keep_all)"});
    }
  }
  if (const auto n = node["durability"]) detail::read_enum(n, k + "durability", kDurability, q.durability, problems);
  if (const auto n = node["deadline_s"]) detail::read_optional_double(n, k + "deadline_s", "none", q.deadline_s, problems);
  if (const auto n = node["liveliness"]) detail::read_enum(n, k + "liveliness", kLiveliness, q.liveliness, problems);
  if (const auto n = node["lease_duration_s"]) {
    detail::read_optional_double(n, k + "lease_duration_s", "infinite", q.lease_duration_s, problems);
  }
  if (const auto n = node["data_sharing"]) {
    DataSharing d = DataSharing::automatic;
    if (detail::read_enum(n, k + "data_sharing", kDataSharing, d, problems)) q.data_sharing = d;
  }
  if (const auto n = node["heartbeat_period_s"]) {
    detail::read_optional_double(n, k + "heartbeat_period_s", "default", q.heartbeat_period_s, problems);
  }

  // Value checks, but not twice for a key already reported (depth's range).
  for (auto& p : q.validate()) {
    const std::string key = k + p.key;
    const bool already = std::any_of(problems.begin(), problems.end(), [&](const Problem& e) { return e.key == key; });
    if (!already) problems.push_back({key, std::move(p.value), std::move(p.why)});
  }
  return q;
}

QosConfig QosConfig::from_yaml(const YAML::Node& node, const std::string& where, const std::string& key_prefix) {
  Problems problems;
  QosConfig q = parse(node, problems, key_prefix);
  throw_if_any(problems, where);
  return q;
}

QosConfig QosConfig::from_yaml_string(const std::string& yaml, const std::string& where) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(Problems{{"<yaml>", "", e.what()}}, where);
  }
  return from_yaml(node, where);
}

dds::DataWriterQos to_writer_qos(const QosConfig& qos, dds::DataWriterQos base) {
  apply_common(qos, base);
  if (qos.heartbeat_period_s) base.reliable_writer_qos().times.heartbeatPeriod = to_duration(qos.heartbeat_period_s);
  return base;
}

dds::DataReaderQos to_reader_qos(const QosConfig& qos, dds::DataReaderQos base) {
  apply_common(qos, base);
  return base;
}

}  // namespace hil::transport
