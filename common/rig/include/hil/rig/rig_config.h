#pragma once
/// @file rig_config.h
/// A rig file: which scenario the rig runs, in which timing mode, on which
/// DDS domain and transport, with which per-topic QoS, safe state, real-time
/// settings and processes. Loaded strictly like a scenario (hil_config's
/// YamlReader): an unknown key, a wrong type or an out-of-range value is an
/// error naming the key and the file, and nothing runs.
///
///     name: default                       # default: the file's stem
///     description: "..."
///     scenario: ../scenarios/paper_road1.yaml   # relative to the rig file; or an inline scenario map
///     mode: lockstep                      # lockstep | realtime
///     domain_id: 0                        # 0..232
///     transport:                          # hil::transport::ParticipantConfig without domain_id / name
///       transport: default                # default | udp | shm
///       profiles_file: ../../deploy/profiles/shm.xml   # relative to the rig file
///       profile: hil_shm
///       interfaces: [127.0.0.1]
///       initial_peers: [127.0.0.1]
///       discovery_servers: [10.0.0.1:11811]
///       properties: {dds.sec.auth.plugin: builtin.PKI-DH, ...}   # DDS Security etc.
///     timing:
///       observers: 0           # passive readers (hil launch --out, recorder): every writer waits for them,
///                              # and the plant for as many RigStatus RUNNING "observer ..." (RunCollector sends one)
///       match_timeout_s: 30    # (0, 3600] s; start: how long a process waits for its peers
///       command_timeout_s: 1.0 # (0, 3600] s; lockstep: the plant's wait for command k (a timeout is a miss)
///       gains_timeout_s: 0.5   # (0, 3600] s; lockstep, type1/type2: a controller's wait for the gains of k-1
///       lease_s: 2.0           # liveliness lease of every topic
///       depth: 8               # KEEP_LAST depth of the data topics
///       observer_depth: 1024   # observers > 0: the data topics' writers keep this many samples (readers keep
///                              # their depth), so a sample an observer lost in transport is sent again
///       status_period_s: 0.5   # [0.01, 3600] s; RigStatus + Health period
///       frame_window: 2        # [1, 1e6] frames; default 2 in lockstep, 50 in realtime: an input claiming a
///                              # frame more than this beyond the expected one is rejected (frame_window.h)
///       wait_for: [ingest, force_controller, valve_controller, tuner]  # the plant starts when these are ready
///     qos:                     # per topic, on top of the defaults of topics.h (only the keys given change)
///       plant_state: {depth: 4, deadline_s: 0.003}
///     safe_state:
///       max_missed_commands: 10   # consecutive misses before the safe state (>= 1)
///       safe_i_sv_m: 0.0          # valve command held first [m spool], |.| <= actuator.spool_stroke
///       hold_s: 0.5               # how long, then the actuator is disabled (passive, f_a -> 0)
///       resume_after: 3           # consecutive fresh commands that end the safe state (>= 1)
///     realtime:
///       sched_fifo_priority: 0    # 1..99: SCHED_FIFO for the cyclic thread; 0: normal scheduling
///       cpu: -1                   # pin the cyclic thread to this CPU; -1: no pinning
///       mlockall: false           # lock all memory (no page faults in the cycle)
///       deadline_periods: 5       # real-time mode: QoS deadline of the data topics in periods
///     processes:                  # for hil launch
///       plant: {executable: hil-plant, role: plant, args: [], restart: never, max_restarts: 0, cpu: -1}
///     record: {...}               # passed through to a recorder, not checked here
///
/// `--set key=value` overrides apply to the rig file; `--set scenario.key=value`
/// is forwarded onto the scenario (e.g. scenario.duration=1,
/// scenario.controller.mode=passive) whether it is a file or inline.

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hil/config/scenario.h"
#include "hil/core/problems.h"
#include "hil/rig/topics.h"
#include "hil/sim/safe_state.h"
#include "hil/transport/participant.h"
#include "hil/transport/qos.h"

namespace hil::rig {

struct TimingConfig {
  /// Largest timeout or period accepted [s] (1e12 s is a typo, and overflows the ns clocks).
  static constexpr double kMaxTimeoutS = 3600.0;

  std::int32_t observers = 0;
  double match_timeout_s = 30.0;
  double command_timeout_s = 1.0;
  double gains_timeout_s = 0.5;
  double lease_s = 2.0;
  std::int32_t depth = 8;
  /// With observers (either timing mode): the KEEP_LAST depth of the data
  /// topics' writers (at least the topic's own), so a sample an observer
  /// lost in transport on a loaded machine can still be sent again when the
  /// observer asks for it, at the writer's next heartbeat (0.1 s: 100 samples
  /// at 1 kHz, far beyond `depth`). Readers keep the topic's depth: the loop
  /// wants the newest samples, not a backlog (RigConfig::writer_qos_of).
  std::int32_t observer_depth = 1024;
  double status_period_s = 0.5;
  /// hil launch's progress watchdog: once the plant has started stepping, a
  /// cycle count (its RigStatus) that does not advance for this long stops
  /// the rig with result `failed` naming the plant and its last frame (a
  /// stopped, livelocked or starved plant; the loop itself has no end
  /// otherwise). [s]; 0: off, else in [2 status periods, 3600].
  double stall_timeout_s = 10.0;
  /// Default of frame_window per mode: lockstep answers every frame in
  /// order (nothing genuine is ever more than one frame ahead); in real
  /// time a stalled process or an overwritten KEEP_LAST history skips
  /// frames (50 = 50 ms at 1 kHz; longer jumps resynchronise, frame_window.h).
  static constexpr std::int32_t kLockstepFrameWindow = 2;
  static constexpr std::int32_t kRealtimeFrameWindow = 50;
  /// An input whose frame is more than this many frames beyond the one its
  /// receiver expects is rejected (InputFault::future_frame) [frames, 1..1e6].
  std::int32_t frame_window = kLockstepFrameWindow;
  std::vector<std::string> wait_for{"ingest", "force_controller", "valve_controller", "tuner"};

  Problems validate(const std::string& prefix = "timing") const;
};


struct RealtimeConfig {
  int sched_fifo_priority = 0;  ///< the cyclic thread; 0: normal scheduling
  /// Every other thread of the process (Fast DDS's receive, event and
  /// data-sharing threads carry each sample to the cyclic thread): -1 = one
  /// below sched_fifo_priority, 0 = normal scheduling, 1..99 = this
  /// priority, which must be below sched_fifo_priority: a middleware thread
  /// that spins must not be able to starve the cyclic one (cpu_watchdog.h).
  int dds_thread_priority = -1;
  int cpu = -1;
  bool mlockall = false;
  double deadline_periods = 5.0;
  /// CPU watchdog (cpu_watchdog.h), with sched_fifo_priority > 0: a
  /// real-time thread that runs more than this share of a window is
  /// demoted to SCHED_OTHER [0..1; 0: no watchdog].
  double cpu_budget = 0.8;
  double cpu_budget_window_s = 1.0;  ///< the window [s, 0.05..60]

  Problems validate(const std::string& prefix = "realtime") const;
  /// dds_thread_priority resolved: 0 (normal) or 1..99
  int effective_dds_thread_priority() const noexcept {
    return dds_thread_priority < 0 ? std::max(0, sched_fifo_priority - 1) : dds_thread_priority;
  }
};

enum class RestartPolicy : std::uint8_t { never, on_failure };
std::string_view to_string(RestartPolicy p) noexcept;

/// What a process is to the run, declared in the rig file (`role:`), so that
/// hil launch never guesses it from an executable's name:
///   plant      the plant side (hil-plant, or hil-bridge before real
///              hardware): its SHUTDOWN or exit 0 ends the run; at most one
///   loop       (default) a process of the loop: ends on its own after the run,
///              and its failure stops the rig
///   recorder   outside the loop, ends on its own after the run (hil-record):
///              its failure degrades the run instead of stopping it
///   monitor    outside the loop, no end of its own (hil-monitor): stopped once
///              the loop is done; its failure degrades the run
///   auxiliary  serves the loop, no end of its own (a discovery server):
///              stopped once the loop is done; its failure stops the rig
enum class ProcessRole : std::uint8_t { plant, loop, recorder, monitor, auxiliary };
std::string_view to_string(ProcessRole r) noexcept;
/// Ends on its own once the run is over (else it is stopped with SIGTERM).
constexpr bool ends_on_its_own(ProcessRole r) noexcept {
  return r == ProcessRole::plant || r == ProcessRole::loop || r == ProcessRole::recorder;
}
/// Outside the loop: no loop topic waits for it once the run is going.
constexpr bool outside_the_loop(ProcessRole r) noexcept {
  return r == ProcessRole::recorder || r == ProcessRole::monitor;
}

/// One process of the rig, for hil launch.
struct ProcessConfig {
  std::string name;        ///< the key under `processes:`
  std::string executable;  ///< as written: a name in the build's bin dir, or a path
  ProcessRole role = ProcessRole::loop;
  std::vector<std::string> args;
  RestartPolicy restart = RestartPolicy::never;
  int max_restarts = 0;    ///< >= 0; with on_failure
  int cpu = -1;            ///< overrides realtime.cpu for this process; -1: realtime.cpu
};

struct RigConfig {
  std::string name;
  std::string description;
  std::string source;     ///< the rig file (for messages)
  std::string base_dir;   ///< its directory (relative paths resolve against it)
  std::string scenario_path;  ///< resolved scenario file; empty if inline
  config::Scenario scenario;  ///< with the scenario.* overrides applied
  TimingMode mode = TimingMode::lockstep;
  std::uint32_t domain_id = 0;
  transport::ParticipantConfig transport;  ///< domain_id / name are set per process by participant()
  TimingConfig timing;
  sim::SafeStateConfig safe_state;
  RealtimeConfig realtime;
  std::vector<ProcessConfig> processes;
  YAML::Node record;      ///< the `record:` block as written (null if absent)
  /// QoS of every topic: the defaults with the rig's `qos:` overrides.
  std::array<transport::QosConfig, kTopicCount> qos{};

  /// The QoS of topic `t` for its readers, and for its writers unless writer_qos_of says otherwise.
  const transport::QosConfig& qos_of(Topic t) const { return qos[static_cast<std::size_t>(t)]; }
  /// The QoS of topic `t` for its writers: qos_of(t), with a data topic's
  /// KEEP_LAST depth raised to timing.observer_depth when the rig has
  /// observers (depth is not RxO: readers still match).
  transport::QosConfig writer_qos_of(Topic t) const;
  /// The participant of process `process_name` (domain id and name filled in).
  transport::ParticipantConfig participant(const std::string& process_name) const;
  /// The process named `name`, or nullptr.
  /// The process with role: plant (its end ends the run); empty if none says so.
  std::string plant_name() const;
  const ProcessConfig* process(const std::string& name) const;
  /// Control period [s].
  double period_s() const { return scenario.sim.period_s(); }
  /// The scenario's steps (the plant runs exactly this many).
  std::size_t step_count() const { return scenario.sim.step_count(); }
  bool tuned() const { return scenario.controller.uses_tuner(); }
  QosDefaults qos_defaults() const;
};

/// Splits `--set` assignments into rig overrides and scenario overrides
/// ("scenario.x=v" -> "x=v"; "scenario=path" stays a rig override).
void split_overrides(const std::vector<std::string>& overrides, std::vector<std::string>& rig_overrides,
                     std::vector<std::string>& scenario_overrides);

/// Loads a rig file with `--set` overrides (rig keys and scenario.* keys).
/// @throws ConfigError listing every problem, each with its key and file
RigConfig load_rig(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses an already-loaded rig tree (rig overrides already applied);
/// `where` names it in messages, `base_dir` resolves relative paths.
/// @throws ConfigError
RigConfig parse_rig(const YAML::Node& root, const std::string& where, const std::string& base_dir,
                    const std::vector<std::string>& scenario_overrides = {});

/// The effective QoS of a topic as YAML text (for logs, --print-config).
std::string qos_to_yaml(const transport::QosConfig& q);

}  // namespace hil::rig
