#pragma once
/// @file monitor.h
/// A passive observer of a running rig: what `hil monitor` shows and what
/// `hil launch` can store as the run's monitor summary.
///
///     hil::monitor::MonitorOptions o;  o.rig = hil::rig::load_rig("configs/rigs/realtime.yaml");
///     hil::monitor::Monitor m(o);        // participant + readers; discovery starts
///     for (;;) { sleep(1 s); auto snap = m.tick(); ... }   // one snapshot per refresh period
///     auto summary = m.tick();           // totals since attach are in every snapshot
///
/// What it measures (every figure is the monitor's own or a rig process's Health):
///  - discovery: each participant (process name = participant name, host and
///    pid from Fast DDS's physical-data properties, else its locators), each
///    remote writer and reader per topic (DomainParticipantListener
///    on_participant / on_publisher / on_subscriber_discovery);
///  - per topic: samples the monitor received, its rate against the rig's
///    configured rate, transport latency = reception - source timestamp at
///    the monitor's reader, deadline misses (offered by the writers, requested
///    by the readers: the per-topic counts of every process's Health, counted
///    from when the monitor first saw that process), liveliness lost (the
///    monitor's readers request the rig's lease, so a dead writer is reported
///    by DDS within its lease), samples the monitor itself missed;
///  - the loop: hil/sensor_frame k joined with hil/valve_command k by
///    frame_seq; latency = source timestamp of the command - source
///    timestamp of the frame (the controllers' chain, 3 hops + compute), and
///    "rx" = the command's reception at the monitor - the frame's source
///    timestamp (one more hop: what a plant-side reader sees);
///  - per process (Health, RigStatus): state, cycles, compute p50/p99/max,
///    CPU, RSS, samples lost, rejected inputs;
///  - key signals for the page: z_s, f_a (plant_truth), f_d (force_demand),
///    i_sv (valve_command), lambda1..5 (gains).
///
/// Cost on the rig: one more reader per topic, best effort by default (no
/// acknowledgements for the writers to handle), no data sharing (a slow
/// monitor never holds a writer's pool); bench/monitor measures it.
///
/// Threading: DDS threads call the readers' callbacks and the discovery
/// listener (short critical sections under one mutex); a sampler thread
/// polls liveliness every 20 ms; tick(), snapshot(), history() and signals()
/// may be called from any thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "hil/rig/rig_config.h"
#include "hil/transport/participant.h"

namespace hil::monitor {

using Json = nlohmann::ordered_json;

/// Name and version of the snapshot format (schema/snapshot.schema.json).
inline constexpr const char* kSchemaName = "hil-monitor-snapshot";
inline constexpr int kSchemaVersion = 1;

struct MonitorOptions {
  /// The rig file: domain, transport, QoS (the monitor requests the rig's
  /// liveliness lease) and configured rates. Without one, `participant`
  /// says where to look and every topic is read with a lease of `lease_s`.
  std::optional<rig::RigConfig> rig;
  /// Used without `rig` (domain id, transport); its name is replaced by `name`.
  transport::ParticipantConfig participant;
  std::string name = "monitor";  ///< participant name (other monitors show it as a process)
  double lease_s = 2.0;          ///< without a rig: requested liveliness lease [s] (>= every writer's)
  bool reliable = false;         ///< readers RELIABLE instead of BEST_EFFORT (costs the writers more)
  /// Same-host data sharing for the monitor's readers. Off (default): each
  /// writer sends the monitor its samples through the transport. On, a
  /// best-effort monitor reading from the writers' shared pools stalled the
  /// rig's valve commands in bench_monitor (Fast DDS 2.9.1), so it stays off.
  bool data_sharing = false;
  /// false: read only what the loop and the process table need
  /// (sensor_frame, valve_command, gains, rig_command, rig_status, health);
  /// the other data topics then show discovery and Health figures but no
  /// measured rate or latency, and the page has no z_s / f_a / f_d. Cheaper.
  bool all_topics = true;
  std::size_t history_points = 300;   ///< snapshots kept for the latency-over-time chart
  double signal_window_s = 10.0;      ///< key signals kept for the page [s of rig time]
  std::size_t signal_points = 1000;   ///< per signal (decimated to fit the window)
};

class Monitor {
 public:
  /// Creates the participant (with the discovery listener) and one reader
  /// per rig topic. @throws hil::ConfigError / std::runtime_error (DDS)
  explicit Monitor(MonitorOptions options);
  ~Monitor();
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;

  /// Closes the current window and returns its snapshot (window figures
  /// since the previous tick, totals since the monitor started). Also kept
  /// as snapshot() and appended to history().
  Json tick();
  /// The newest snapshot (null before the first tick).
  Json snapshot() const;
  /// {t_s: [...], loop_p50_us, loop_p99_us, loop_max_us, loop_rx_p99_us, deadline_missed}: one entry per tick.
  Json history() const;
  /// {period_s, t_s: {...}, series: {z_s_m: [[t, v], ...], f_a_n, f_d_n, i_sv_m, lambda1..5}}.
  Json signals() const;

  /// Seconds since construction.
  double uptime_s() const;
  const MonitorOptions& options() const noexcept { return options_; }

  struct Impl;

 private:
  MonitorOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// The participant config the monitor uses for `options` (the rig's, or
/// options.participant, named options.name).
transport::ParticipantConfig monitor_participant(const MonitorOptions& options);

}  // namespace hil::monitor
