#pragma once
/// @file plan.h
/// What `hil launch` starts, from the rig file and its command line, all
/// checked before the first child starts (no DDS, no process started): each
/// process's resolved executable and arguments, the processes the launcher
/// adds itself (hil-record for `record.enabled`, hil-monitor for
/// --monitor-summary), which process is the plant, and the rig as its
/// processes see it (timing.observers counts the collector and recorder).
/// What a process is to the run comes from its declared role
/// (rig::ProcessRole), never from its executable's name.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hil/rig/rig_config.h"
#include "supervisor.h"

namespace hil::launch {

/// The command-line choices the plan depends on.
struct LaunchOptions {
  std::string rig_path;                    ///< as given (children get it absolute)
  std::vector<std::string> overrides;      ///< --set, forwarded to every hil-* process
  std::string out_csv;                     ///< --out (needs the collector)
  std::string monitor_summary;             ///< --monitor-summary: the monitor's JSON
  bool collect = true;                     ///< false: --no-collect
  std::optional<std::string> log_level;    ///< --log-level, forwarded when given
};

/// The process hil launch adds for a rig file's `record: {enabled: true}`.
inline constexpr const char* kRecorderName = "recorder";
/// The process hil launch adds for --monitor-summary.
inline constexpr const char* kMonitorName = "monitor";
/// KEEP_LAST depth of the data topics in a collected lockstep run (plan.cpp).
inline constexpr int kLockstepObserverDepth = 4096;

struct LaunchPlan {
  rig::RigConfig rig;              ///< as its processes see it
  std::vector<ChildSpec> children; ///< in start order (the launcher's own first)
  std::string plant_name;          ///< the process with role: plant; empty: none
  bool collect = true;
  bool records = false;            ///< hil-record runs as process "recorder"
};

/// @throws hil::ConfigError or std::invalid_argument naming the key or option
LaunchPlan make_plan(rig::RigConfig rig, const LaunchOptions& options, const std::filesystem::path& bin_dir);

/// The executable of a process: a bare name from `bin_dir` (else PATH), a
/// path relative to the rig file, or an absolute path.
/// @throws hil::ConfigError naming processes.<name>.executable
std::string resolve_executable(const rig::ProcessConfig& p, const std::filesystem::path& bin_dir,
                               const rig::RigConfig& rig);

}  // namespace hil::launch
