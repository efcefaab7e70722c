#include "hil/rig/topics.h"

namespace hil::rig {

std::optional<Topic> topic_from_key(std::string_view key) noexcept {
  for (const auto& t : kTopics) {
    if (t.key == key) return t.topic;
  }
  return std::nullopt;
}

std::string_view role_name(Role r) noexcept {
  switch (r) {
    case Role::plant: return "plant";
    case Role::ingest: return "ingest";
    case Role::force_controller: return "force_controller";
    case Role::valve_controller: return "valve_controller";
    case Role::tuner: return "tuner";
    case Role::observer: return "observer";
  }
  return "?";
}

std::string_view to_string(TimingMode m) noexcept {
  return m == TimingMode::lockstep ? "lockstep" : "realtime";
}

transport::QosConfig default_qos(Topic t, const QosDefaults& d) {
  using namespace transport;
  QosConfig q;
  q.reliability = Reliability::reliable;
  q.history = History::keep_last;
  q.depth = d.depth;
  q.durability = Durability::volatile_;
  q.liveliness = Liveliness::automatic;
  q.lease_duration_s = d.lease_s;
  q.heartbeat_period_s = d.heartbeat_period_s;
  switch (t) {
    case Topic::sensor_frame:
    case Topic::plant_truth:
    case Topic::road_sample:
    case Topic::plant_state:
    case Topic::force_demand:
    case Topic::valve_command:
      if (d.mode == TimingMode::realtime) q.deadline_s = d.deadline_periods * d.period_s;
      break;
    case Topic::gains:
      q.durability = Durability::transient_local;
      break;
    case Topic::rig_command:
      q.depth = 16;
      break;
    case Topic::rig_status:
      q.depth = 16;
      q.durability = Durability::transient_local;
      break;
    case Topic::health:
      q.depth = 16;
      break;
  }
  return q;
}

transport::QosConfig observer_qos(const transport::QosConfig& qos, std::int32_t depth) {
  transport::QosConfig q = qos;
  if (q.history == transport::History::keep_last && q.depth < depth) q.depth = depth;
  q.data_sharing = transport::DataSharing::off;
  return q;
}

std::int32_t expected_readers(Topic t, bool tuned, std::int32_t observers) noexcept {
  const std::int32_t tuner = tuned ? 1 : 0;
  switch (t) {
    case Topic::sensor_frame: return 1 + observers;
    case Topic::plant_truth: return observers;
    case Topic::road_sample: return observers;
    case Topic::plant_state: return 2 + tuner + observers;
    case Topic::force_demand: return 1 + tuner + observers;
    case Topic::valve_command: return 1 + tuner + observers;
    case Topic::gains: return 2 + observers;
    case Topic::rig_command:
    case Topic::rig_status:
    case Topic::health: return 0;
  }
  return 0;
}

std::int32_t expected_writers(Topic t) noexcept { return info(t).data ? 1 : 0; }

}  // namespace hil::rig
