#pragma once
/// @file topics.h
/// The rig's topics in ONE place: name, YAML key, who writes and reads each,
/// and the default QoS every process uses (a rig file's `qos:` block
/// overrides it key by key, see rig_config.h).
///
/// | topic             | writer            | readers (besides observers)            |
/// |-------------------|-------------------|----------------------------------------|
/// | hil/sensor_frame  | plant             | ingest                                 |
/// | hil/plant_truth   | plant             | -                                      |
/// | hil/road_sample   | plant             | -                                      |
/// | hil/plant_state   | ingest            | force, valve, tuner (type1/type2)      |
/// | hil/force_demand  | force controller  | valve, tuner (type1/type2)             |
/// | hil/valve_command | valve controller  | plant, tuner (type1/type2)             |
/// | hil/gains         | tuner             | force, valve                           |
/// | hil/rig_command   | plant, launcher   | every service                          |
/// | hil/rig_status    | every process     | plant (start handshake), monitor       |
/// | hil/health        | every process     | monitor                                |
///
/// Observers (RunCollector, a recorder) read every data topic; the rig's
/// `timing.observers` says how many every writer waits for before it
/// declares itself ready, and how many RigStatus RUNNING "observer ..." the
/// plant waits for (an observer publishes it once its readers have matched:
/// the reader side of the match), so no frame is lost at the start.
///
/// Default QoS (the table of defaults documented in configs/rigs/default.yaml):
///  - data topics (sensor_frame .. valve_command): RELIABLE, KEEP_LAST
///    `timing.depth` (8; with observers, the writers keep
///    `timing.observer_depth`, 1024: RigConfig::writer_qos_of), VOLATILE,
///    liveliness AUTOMATIC with lease
///    `timing.lease_s`, and in real-time mode a deadline of
///    `realtime.deadline_periods` x the control period (none in lockstep,
///    where the rig runs as fast as its slowest process).
///  - gains: RELIABLE, KEEP_LAST depth, TRANSIENT_LOCAL (a late joiner, e.g.
///    a restarted controller, gets the sets in force), no deadline (fixed
///    mode publishes once).
///  - rig_command: RELIABLE, KEEP_LAST 16, VOLATILE (a restarted process must
///    not replay an old shutdown).
///  - rig_status: RELIABLE, KEEP_LAST 16, TRANSIENT_LOCAL (the plant and a
///    late monitor see every process's last state).
///  - health: RELIABLE, KEEP_LAST 16, VOLATILE.
///  - every topic: writers heartbeat every 0.1 s (Fast DDS's default is
///    3 s), so a sample a reader lost in transport on a loaded machine is
///    asked for and sent again within a tenth of a second, and the
///    acknowledgements a process waits for before it exits (ServiceRuntime)
///    come within its shutdown budget.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "hil/transport/qos.h"

namespace hil::config {
struct Scenario;
}

namespace hil::rig {

enum class Topic : std::uint8_t {
  sensor_frame = 0,
  plant_truth,
  road_sample,
  plant_state,
  force_demand,
  valve_command,
  gains,
  rig_command,
  rig_status,
  health,
};
inline constexpr std::size_t kTopicCount = 10;

/// The rig's processes by what they do (a process name may differ: --name).
enum class Role : std::uint8_t { plant, ingest, force_controller, valve_controller, tuner, observer };

struct TopicInfo {
  Topic topic;
  std::string_view key;   ///< YAML key under `qos:` ("plant_state")
  std::string_view name;  ///< DDS topic name ("hil/plant_state")
  bool data;              ///< a per-frame data topic (observers read it)
};

inline constexpr std::array<TopicInfo, kTopicCount> kTopics{{
    {Topic::sensor_frame, "sensor_frame", "hil/sensor_frame", true},
    {Topic::plant_truth, "plant_truth", "hil/plant_truth", true},
    {Topic::road_sample, "road_sample", "hil/road_sample", true},
    {Topic::plant_state, "plant_state", "hil/plant_state", true},
    {Topic::force_demand, "force_demand", "hil/force_demand", true},
    {Topic::valve_command, "valve_command", "hil/valve_command", true},
    {Topic::gains, "gains", "hil/gains", true},
    {Topic::rig_command, "rig_command", "hil/rig_command", false},
    {Topic::rig_status, "rig_status", "hil/rig_status", false},
    {Topic::health, "health", "hil/health", false},
}};

constexpr const TopicInfo& info(Topic t) noexcept { return kTopics[static_cast<std::size_t>(t)]; }
/// "hil/plant_state".
constexpr std::string_view topic_name(Topic t) noexcept { return info(t).name; }
/// "plant_state".
constexpr std::string_view topic_key(Topic t) noexcept { return info(t).key; }
/// The topic of a `qos:` key, or nullopt.
std::optional<Topic> topic_from_key(std::string_view key) noexcept;

/// An observer's RigStatus detail starts with this ("observer ready"): the
/// plant counts such RUNNING statuses against timing.observers.
inline constexpr std::string_view kObserverDetailPrefix = "observer";

/// Default role name ("plant", "ingest", "force_controller", ...).
std::string_view role_name(Role r) noexcept;

enum class TimingMode : std::uint8_t { lockstep, realtime };
std::string_view to_string(TimingMode m) noexcept;

/// What the default QoS depends on (the rig's `timing:` and `realtime:` keys).
struct QosDefaults {
  TimingMode mode = TimingMode::lockstep;
  double period_s = 1e-3;         ///< control period 1 / sim.rate_hz
  double deadline_periods = 5.0;  ///< real-time deadline in periods
  double lease_s = 2.0;           ///< liveliness lease of every topic
  std::int32_t depth = 8;         ///< KEEP_LAST depth of the data topics
  double heartbeat_period_s = 0.1;  ///< reliable writers' heartbeat (every topic)
};

/// The documented default QoS of a topic (see the file comment).
transport::QosConfig default_qos(Topic t, const QosDefaults& d);

/// The QoS of a topic for an observer's reader (RunCollector, recorder):
/// `qos` with a deep history (so a slow observer never loses a frame while
/// the DDS receive thread keeps up) and data sharing off (an observer must
/// not depend on the writer's shared pool, whose slots a KEEP_LAST writer
/// reuses). Matching is unaffected: depth and data sharing are not RxO.
transport::QosConfig observer_qos(const transport::QosConfig& qos, std::int32_t depth = 4096);

/// How many readers a writer of `t` waits for before its process declares
/// itself ready: the processes of the standard rig that read it (tuner only
/// in type1/type2 modes) plus `observers`.
std::int32_t expected_readers(Topic t, bool tuned, std::int32_t observers) noexcept;
/// How many writers a reader of `t` waits for (1 for data topics, 0 for
/// supervision topics: those have any number).
std::int32_t expected_writers(Topic t) noexcept;

}  // namespace hil::rig
