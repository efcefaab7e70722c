#pragma once
/// @file service_runtime.h
/// What every rig service shares, so that a service's main() is only its
/// topic <-> library mapping:
///
///  - the command line: --rig FILE (required), --set key=value (repeatable;
///    scenario.key=value goes onto the scenario), --name (default: the role),
///    --log-level, --help; a service adds its own options to cli();
///  - logging (hil::app) and the SIGINT/SIGTERM stop flag;
///  - the rig file and its scenario, loaded exactly as every other process
///    loads them (load_rig);
///  - the DDS Participant and every endpoint (owned here, QoS from the rig's
///    table, counters tracked for Health);
///  - the start handshake: announce_ready() waits until every endpoint has
///    its expected peers, then publishes RigStatus RUNNING; the plant's
///    wait_for_peers_ready() waits for every process of timing.wait_for;
///  - real-time set-up of the cyclic thread (enter_realtime());
///  - supervision: RigCommand stop/shutdown ends running(); housekeeping()
///    publishes RigStatus (on change and every timing.status_period_s) and
///    Health (cycle count, deadline misses per topic from the transport
///    counters, rejected inputs in total and per reason code, compute time p50/p99/max per cycle, CPU and
///    RSS from /proc/self) and runs the service's reporters (rate-limited
///    logging of rejected inputs).
///
///     int main(int argc, char** argv) {
///       hil::rig::ServiceRuntime rt(hil::rig::Role::ingest, "hil-ingest: ...");
///       return rt.main(argc, argv, [](hil::rig::ServiceRuntime& rt) {
///         auto& in = rt.reader<Topic::sensor_frame>();
///         auto& out = rt.writer<Topic::plant_state>();
///         rt.announce_ready();
///         rt.enter_realtime();
///         while (rt.running()) { ...; rt.housekeeping(); }
///         return 0;
///       });
///     }
///
/// Threading: one thread (the cyclic one) calls everything. The cyclic step
/// itself only touches stats() (plain fields, fixed-size histogram);
/// housekeeping() runs between steps and may allocate and log.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hil/rig/cpu_watchdog.h"
#include "hil/rig/inputs.h"
#include "hil/rig/rig_config.h"
#include "hil/ingest/plausibility.h"
#include "hil/rig/shutdown_receipts.h"
#include "hil/rig/stats.h"
#include "hil/rig/topic_types.h"
#include "hil/transport/transport.h"

namespace hil::rig {

/// Counters a service updates in its cyclic step (one thread, plain fields).
struct CycleStats {
  std::uint64_t cycles = 0;          ///< steps computed
  FrameStamp last{};                 ///< frame of the last step
  std::uint64_t rejected_inputs = 0; ///< inputs rejected (invalid, non-finite, out of range, beyond the frame window, ...)
  FaultCounts rejected_by_fault{};   ///< the same per reason (InputFault code), for Health::rejected_by_reason
  InputFault last_rejection = InputFault::none;  ///< reason of the last rejected input (Health::last_rejection)
  /// Plausibility findings per reason code (ingest::PlausibilityCheck), for
  /// Health::detected_by_check; all 0 in a process that checks nothing.
  std::array<std::uint64_t, ingest::kPlausibilityCheckCount> detected_by_check{};
  ingest::PlausibilityCheck last_detection = ingest::PlausibilityCheck::none;
  std::uint64_t stale_inputs = 0;    ///< inputs older than expected (dropped)
  std::uint64_t skipped_frames = 0;  ///< frames never answered because a newer one came first
  std::uint64_t held_cycles = 0;     ///< steps run on a held input (zero-order hold)
  std::uint64_t missed = 0;          ///< plant: commands that did not arrive in time
  LatencyHistogram compute;          ///< compute time per step [ns] since the last Health

  /// One input rejected for `f` (none: nothing): counted in total and per reason.
  void reject(InputFault f) noexcept {
    if (f == InputFault::none) return;
    ++rejected_inputs;
    ++rejected_by_fault[static_cast<std::size_t>(f) % kInputFaultCount];
    last_rejection = f;
  }
};

class ServiceRuntime {
 public:
  using Body = std::function<int(ServiceRuntime&)>;

  /// @param summary  first line of --help
  ServiceRuntime(Role role, std::string summary);
  ~ServiceRuntime();
  ServiceRuntime(const ServiceRuntime&) = delete;
  ServiceRuntime& operator=(const ServiceRuntime&) = delete;

  /// For the service's own options; call before main().
  CLI::App& cli() noexcept { return cli_; }

  /// Parses the command line, sets everything up, runs `body`, publishes a
  /// final RigStatus STOPPED and tears down (DDS entities deleted, nothing
  /// left in /dev/shm). Exit codes: body's; 0 for --help; 2 for a
  /// configuration or command-line error (message on stderr); 1 for any
  /// other failure (logged).
  int main(int argc, char** argv, const Body& body);

  // ---- inside body ---------------------------------------------------------
  Role role() const noexcept { return role_; }
  const std::string& name() const noexcept { return name_; }
  const RigConfig& rig() const noexcept { return rig_; }
  const config::Scenario& scenario() const noexcept { return rig_.scenario; }
  transport::Participant& participant() noexcept { return *participant_; }

  /// Creates (once per call) a writer of topic `t` with the rig's writer QoS
  /// (RigConfig::writer_qos_of, or `qos`), owned by the runtime and tracked
  /// for Health and the start handshake (expected readers: topics.h
  /// expected_readers()).
  template <Topic t>
  transport::Writer<IdlType<t>>& writer(std::optional<transport::QosConfig> qos = std::nullopt) {
    auto h = std::make_unique<Holder<transport::Writer<IdlType<t>>>>(
        *participant_, std::string(topic_name(t)), qos ? *qos : rig_.writer_qos_of(t));
    auto& w = h->endpoint;
    track_writer(t, &w.core(), expected_readers(t, rig_.tuned(), rig_.timing.observers));
    endpoints_.push_back(std::move(h));
    return w;
  }
  /// Same for a reader (expected writers: 1 for data topics).
  template <Topic t>
  transport::Reader<IdlType<t>>& reader(std::optional<transport::QosConfig> qos = std::nullopt) {
    auto h = std::make_unique<Holder<transport::Reader<IdlType<t>>>>(
        *participant_, std::string(topic_name(t)), qos ? *qos : rig_.qos_of(t));
    auto& r = h->endpoint;
    track_reader(t, &r.core(), expected_writers(t));
    endpoints_.push_back(std::move(h));
    return r;
  }

  /// Adds the rig_command reader to a service's Waiter, so a stop wakes it.
  void watch_commands(transport::Waiter& waiter) const;

  /// Waits (at most timing.match_timeout_s) until every endpoint has its
  /// expected peers, then publishes RigStatus RUNNING ("ready").
  /// @return false if some endpoint was still unmatched (logged; the service
  ///         continues: a restarted process joins a running rig this way)
  bool announce_ready();
  /// Plant: waits (at most timing.match_timeout_s) until every process of
  /// timing.wait_for has published RigStatus RUNNING. @return false on
  /// timeout or stop (the missing ones are logged)
  bool wait_for_peers_ready();

  /// SCHED_FIFO / CPU affinity / mlockall for the calling (cyclic) thread as
  /// the rig's realtime block says (processes.<name>.cpu overrides its cpu);
  /// refusals are logged as warnings.
  void enter_realtime();

  /// False once SIGINT/SIGTERM arrived or a RigCommand stop/shutdown for this
  /// process (or every process) was received.
  bool running() const noexcept;
  /// Why running() turned false ("" while running).
  std::string stop_reason() const;

  /// The state this process reports (RUNNING is shown as DEGRADED while
  /// inputs are rejected, late or missing). Published at the next
  /// housekeeping(); real-time safe (copies at most 255 characters).
  void set_state(hil_idl::ProcessState state, const char* detail = "") noexcept;
  hil_idl::ProcessState state() const noexcept { return base_state_; }

  CycleStats& stats() noexcept { return stats_; }

  /// Between steps: applies received RigCommands, publishes RigStatus on a
  /// change and with Health every status period, and then runs the reporters.
  void housekeeping();
  /// Called every status period from housekeeping() (may allocate and log).
  void on_report(std::function<void()> reporter) { reporters_.push_back(std::move(reporter)); }

  /// Plant: RigCommand SHUTDOWN to every process with `why` as its argument
  /// (e.g. "finished"), waiting up to 2 s until every process of
  /// timing.wait_for acknowledges it in its RigStatus (shutdown_receipts.h;
  /// a reader outside the rig is not waited for).
  void broadcast_shutdown(const std::string& why);

  /// An observer's receipts (shutdown_receipts.h): `received` gives, per
  /// topic, 1 + the highest frame_seq received (kNotRead: not read). From
  /// then on housekeeping() answers every stopping process's STOPPED status
  /// with a RigStatus carrying them, and again whenever they grow (at most
  /// every 10 ms), so the rig's writers stay until this observer has
  /// their last samples. Called until the body returns (then dropped).
  void provide_receipts(std::function<FrameCounts()> received) { receipts_ = std::move(received); }

  /// Seconds of timing.* as a duration.
  static std::chrono::nanoseconds seconds(double s) {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9));
  }

 private:
  struct EndpointBase {
    virtual ~EndpointBase() = default;
  };
  template <class E>
  struct Holder final : EndpointBase {
    template <class... A>
    explicit Holder(A&&... a) : endpoint(std::forward<A>(a)...) {}
    E endpoint;
  };
  struct Tracked {
    Topic topic;
    const transport::detail::WriterCore* writer = nullptr;
    const transport::detail::ReaderCore* reader = nullptr;
    std::int32_t expected = 0;
    std::uint64_t reported_write_failures = 0;  ///< writer: refused writes at the last report
  };

  /// Logs every writer's writes DDS refused since the last call (an error:
  /// a refused write is a frame its readers never get).
  void report_write_failures();
  void setup(const std::vector<std::string>& sets);
  void track_writer(Topic t, const transport::detail::WriterCore* w, std::int32_t expected);
  void track_reader(Topic t, const transport::detail::ReaderCore* r, std::int32_t expected);
  void take_commands();
  void publish_status();
  void publish_health(std::int64_t now_ns);
  hil_idl::ProcessState effective_state() const noexcept;
  /// Takes every RigStatus that arrived into peers_. @return true if one asked for receipts
  bool take_peer_statuses();
  /// Before exit: RigStatus STOPPED with sent_frames, then the writers stay
  /// until every observer's receipt covers them, within a 2 s budget.
  void stop_and_drain();
  /// Until every observer's receipt covers `sent` (kShutdownBudget at most).
  void wait_for_receipts(const FrameCounts& sent);
  /// Takes the peers' RigStatus into peers_ until `settled()` or `budget`
  /// has passed (the shutdown's acknowledgements and receipts). @return settled()
  bool observe_peers_until(std::chrono::seconds budget, const std::function<bool()>& settled);
  /// What a stopping process waits for its peers, each wait: the SHUTDOWN's
  /// acknowledgements, the observers' receipts (the launcher's grace is 5 s).
  static constexpr std::chrono::seconds kShutdownBudget{2};

  Role role_;
  std::string summary_;
  CLI::App cli_;
  std::string rig_path_;
  std::vector<std::string> sets_;
  std::string log_level_ = "info";
  std::string name_;
  RigConfig rig_;

  std::unique_ptr<transport::Participant> participant_;
  std::vector<std::unique_ptr<EndpointBase>> endpoints_;  // destroyed before participant_
  std::vector<Tracked> tracked_;
  transport::Writer<hil_idl::RigStatus>* status_writer_ = nullptr;
  transport::Writer<hil_idl::Health>* health_writer_ = nullptr;
  transport::Reader<hil_idl::RigCommand>* command_reader_ = nullptr;
  transport::Writer<hil_idl::RigCommand>* command_writer_ = nullptr;
  transport::Reader<hil_idl::RigStatus>* peer_status_reader_ = nullptr;

  hil_idl::RigStatus status_;
  hil_idl::Health health_;
  hil_idl::RigCommand command_;
  hil_idl::ProcessState base_state_ = hil_idl::PROCESS_STARTING;
  hil_idl::ProcessState published_state_ = hil_idl::PROCESS_STOPPED;
  char detail_[256] = {};
  bool detail_changed_ = false;
  bool degraded_ = false;
  std::uint64_t degraded_mark_ = 0;
  std::uint64_t last_command_seq_ = 0;
  std::uint64_t command_seq_ = 0;
  bool stop_command_ = false;
  std::string stop_reason_;
  std::int64_t next_status_ns_ = 0;
  ProcSample proc_last_{};
  CycleStats stats_;
  std::vector<std::function<void()>> reporters_;
  std::unique_ptr<CpuWatchdog> watchdog_;  // real time, cpu_budget > 0
  std::uint64_t demotions_seen_ = 0;
  PeerTable peers_{0};
  std::function<FrameCounts()> receipts_;  // observers only
  ReceiptAnswers receipt_answers_;
};

}  // namespace hil::rig
