#pragma once
/// @file qos.h
/// The QoS contract of one topic endpoint, as written in the rig's YAML, and
/// its mapping onto Fast DDS 2.9.1 DataWriterQos / DataReaderQos.
///
/// YAML (every key optional; unknown keys are errors):
///
///     reliability: reliable          # reliable | best_effort
///     history: keep_last             # keep_last | keep_all
///     depth: 1                       # >= 1, keep_last only
///     durability: volatile           # volatile | transient_local
///     deadline_s: 0.002              # > 0, or none (no deadline)
///     liveliness: automatic          # automatic | manual_by_participant | manual_by_topic
///     lease_duration_s: 1.0          # > 0, or infinite
///     data_sharing: auto             # auto | off; absent: as the XML default profile / Fast DDS (auto)
///
/// Matching rules (DDS): a writer and a reader match only if offered
/// reliability >= requested, offered durability >= requested, offered
/// deadline <= requested, offered liveliness kind >= requested and offered
/// lease <= requested. Deadline and liveliness are what make a late or dead
/// peer a counted event instead of silence.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "hil/core/problems.h"

namespace YAML {
class Node;
}

namespace hil::transport {

enum class Reliability : std::uint8_t { reliable, best_effort };
enum class History : std::uint8_t { keep_last, keep_all };
enum class Durability : std::uint8_t { volatile_, transient_local };
enum class Liveliness : std::uint8_t { automatic, manual_by_participant, manual_by_topic };
enum class DataSharing : std::uint8_t { automatic, off };

/// YAML spelling of each value ("reliable", "keep_last", "volatile", ...).
std::string_view to_string(Reliability v) noexcept;
std::string_view to_string(History v) noexcept;
std::string_view to_string(Durability v) noexcept;
std::string_view to_string(Liveliness v) noexcept;
std::string_view to_string(DataSharing v) noexcept;

/// QoS of one topic endpoint. Defaults: reliable, keep_last 1, volatile, no
/// deadline, automatic liveliness with infinite lease, data sharing as the
/// base QoS has it.
///
/// Data sharing is Fast DDS's same-host path through /dev/shm; it is
/// independent of the transports, so a participant with transport `udp`
/// turns it off for its endpoints whatever this says.
struct QosConfig {
  Reliability reliability = Reliability::reliable;
  History history = History::keep_last;
  std::int32_t depth = 1;                    ///< samples kept per instance (keep_last), >= 1
  Durability durability = Durability::volatile_;
  std::optional<double> deadline_s;          ///< max period between samples [s]; nullopt: none
  Liveliness liveliness = Liveliness::automatic;
  std::optional<double> lease_duration_s;    ///< liveliness lease [s]; nullopt: infinite
  std::optional<DataSharing> data_sharing;   ///< nullopt: keep the base QoS's (Fast DDS default: auto)
  /// A reliable writer's heartbeat period [s]: how soon a reader that lost a
  /// sample in transport (a full socket buffer or shared-memory port on a
  /// loaded machine) learns of it and asks for it again. Writers only;
  /// nullopt: keep the base QoS's (Fast DDS default 3 s).
  std::optional<double> heartbeat_period_s;

  /// Every problem of the values (not the YAML spelling), keys relative to
  /// the QoS node ("depth", "deadline_s", ...).
  [[nodiscard]] Problems validate() const;

  /// Reads a QoS map; appends every problem (unknown key, wrong type, bad
  /// value, and validate()'s) to `problems` with `key_prefix` in front of
  /// each key (e.g. "topics.plant_state.qos."). Keys absent keep defaults.
  static QosConfig parse(const YAML::Node& node, Problems& problems, const std::string& key_prefix = "");

  /// parse() and throw hil::ConfigError naming `where` (file or topic) and
  /// every problem when there is any.
  /// @throws hil::ConfigError
  static QosConfig from_yaml(const YAML::Node& node, const std::string& where, const std::string& key_prefix = "");

  /// Same from YAML text. @throws hil::ConfigError (also on a YAML syntax error)
  static QosConfig from_yaml_string(const std::string& yaml, const std::string& where);

  friend bool operator==(const QosConfig&, const QosConfig&) = default;
};

/// `base` with every policy of `qos` applied (reliability, history,
/// durability, deadline, liveliness with announcement period = lease / 3,
/// data sharing and, for writers, the heartbeat period if set). Policies QosConfig does not cover keep `base`'s value, so
/// an XML default profile can tune them. Does not validate.
eprosima::fastdds::dds::DataWriterQos to_writer_qos(const QosConfig& qos,
                                                    eprosima::fastdds::dds::DataWriterQos base);
eprosima::fastdds::dds::DataReaderQos to_reader_qos(const QosConfig& qos,
                                                    eprosima::fastdds::dds::DataReaderQos base);

/// Seconds to a DDS Duration_t (nullopt -> infinite).
eprosima::fastrtps::Duration_t to_duration(std::optional<double> seconds) noexcept;

}  // namespace hil::transport
