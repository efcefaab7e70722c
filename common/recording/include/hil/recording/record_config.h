#pragma once
/// @file record_config.h
/// The rig file's `record:` block (hil_rig passes it through unchecked; it is
/// checked here, as strictly as the rest of the rig file), and the choice of
/// topics a recorder subscribes to.
///
///     record:
///       enabled: false           # hil launch starts `hil-record` as process "recorder" when true
///       file: out/session.db3    # session file (relative to the working directory); required when enabled
///       topics: []               # allow list (rig keys "plant_state" or names "hil/plant_state"); empty: every rig topic
///       exclude: []              # block list, applied after `topics`
///       extra: []                # more topics of a known type, "name:Type" (e.g. "bench/fast:SensorFrame")
///       flush_ms: 100            # commit at least this often [ms], 1..1000
///       queue: 65536             # samples the queue holds (>= 1024)
///       max_size_mb: 0           # size cap of the file [MiB]; reaching it stops the recording like a full disk; 0: none
///       paused: false            # start paused (resume with RigCommand RESUME to the recorder)
///       overwrite: false         # replace an existing file
///       sync: normal             # normal (crash-safe) | full (power-loss-safe, fsync every commit)
///
/// Unknown keys, wrong types and out-of-range values are errors naming the key
/// and the rig file.

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hil/recording/recorder.h"

namespace hil::rig {
struct RigConfig;
}

namespace hil::recording {

struct RecordConfig {
  bool enabled = false;
  std::string file;
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  std::vector<std::string> extra;
  int flush_ms = 100;
  std::int64_t queue = 65536;
  double max_size_mb = 0.0;
  bool paused = false;
  bool overwrite = false;
  bool sync_full = false;

  /// @param where  the rig file, for messages
  /// @throws hil::ConfigError listing every problem (keys prefixed "record.")
  static RecordConfig parse(const YAML::Node& node, const std::string& where);
};

/// The topics to record from `rig`: every rig topic (or those of `allow`),
/// minus `block`, plus `extra` ("name:Type"); each with the rig's QoS and a
/// reader QoS of observer_qos(qos, reader_depth).
/// @throws hil::ConfigError naming an unknown topic or type (and the known ones)
std::vector<RecordTopic> select_topics(const rig::RigConfig& rig, const std::vector<std::string>& allow,
                                       const std::vector<std::string>& block, const std::vector<std::string>& extra,
                                       std::int32_t reader_depth = 4096);

/// What a session's metadata says about the rig it recorded (rig file, name,
/// scenario, mode, domain, controller mode and initial gains, ...).
std::map<std::string, std::string> rig_metadata(const rig::RigConfig& rig);

}  // namespace hil::recording
