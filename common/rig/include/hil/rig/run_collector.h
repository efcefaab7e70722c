#pragma once
/// @file run_collector.h
/// RunCollector: a passive observer of a running rig that joins what the
/// processes publish per frame into hil::run::RunRow, the row `hil sim`
/// writes, and hands complete rows to a sink in frame order. Used by
/// `hil launch --out` and by the integration tests (a lockstep rig's rows
/// equal `hil sim`'s bit for bit).
///
/// Row k = make_row(truth_k, state_k, demand_k, command_k, gains in force at k)
///   truth_k    hil/plant_truth    stamp.frame_seq == k
///   state_k    hil/plant_state    "
///   demand_k   hil/force_demand   "
///   command_k  hil/valve_command  "
///   gains      hil/gains: the set in force at step k, i.e. a GainGuard
///              started with the scenario's controller.gains and offered
///              every set stamped < k in arrival order (exactly what the
///              controllers do); in type1/type2 row k >= 1 waits for the set
///              stamped k - 1. passive / open_loop rows carry hil::Gains{}
///              (as `hil sim`'s do).
///   safe_state 1 from the frame at which the plant reported PROCESS_SAFE_STATE
///              (RigStatus of `plant_name`) until it reported another state.
///
/// Valve commands enter through a CommandIntake as at the plant (finite,
/// within the spool stroke, within `window` frames of the newest plant
/// truth, from the writer that owns the topic; the owner is released when
/// the plant reports its safe state): a forged or second writer's command
/// never reaches a row (counted in CollectorCounts::rejected_commands).
///
/// A row still missing a part when a frame `window` frames newer is complete
/// is counted incomplete and dropped (never handed on half-filled); so are
/// the frames still missing at finish().
///
/// The collector reads every data topic with observer_qos() (deep history,
/// no data sharing), so it loses nothing while its DDS receive thread keeps
/// up. Start handshake: each writer of the rig waits for `timing.observers`
/// readers before its process declares itself ready (the writer side of the
/// match), and once every reader of the collector has matched its writer
/// (the reader side), poll() publishes RigStatus RUNNING "observer ready"
/// under its name (again every 0.5 s until the first frame arrives); the
/// plant waits for `timing.observers` of those. Run the
/// rig with `--set timing.observers=1` (hil launch --out does) and the
/// collector sees frame 0 (the data topics' writers then also keep
/// timing.observer_depth samples, so a sample the collector lost in transport
/// is sent again when it asks, at the writer's next heartbeat).
///
/// Threading: one thread calls poll()/run()/finish(); interrupt() may be
/// called from any thread. Not real-time (allocates per frame).

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "hil/control/gains.h"
#include "hil/metrics/ride_metrics.h"
#include "hil/rig/command_intake.h"
#include "hil/rig/inputs.h"
#include "hil/rig/rig_config.h"
#include "hil/rig/shutdown_receipts.h"
#include "hil/rig/topic_types.h"
#include "hil/run/run_csv.h"
#include "hil/run/run_row.h"
#include "hil/transport/transport.h"

namespace hil::rig {

struct CollectorCounts {
  std::uint64_t rows = 0;             ///< complete rows handed to the sink
  std::uint64_t incomplete_rows = 0;  ///< frames given up (a part never arrived)
  std::uint64_t duplicates = 0;       ///< a second sample of one topic for one frame (ignored)
  std::uint64_t late_samples = 0;     ///< samples of frames already handed on or given up
  std::uint64_t gains_sets = 0;       ///< gain sets received
  std::uint64_t samples = 0;          ///< every sample taken
  std::uint64_t rejected_commands = 0;  ///< valve commands the intake refused (forged, a second writer)
};

class RunCollector {
 public:
  using RowSink = std::function<void(const run::RunRow&)>;

  struct Options {
    std::string name = "collector";     ///< participant name
    std::string plant_name = "plant";   ///< whose RigStatus tells safe state and the end of the run
    std::uint64_t window = 2000;        ///< frames a row may wait for a missing part
    std::int32_t reader_depth = 4096;   ///< history of each reader (observer_qos)
    /// After the plant reported the end: how long a silence ends the run.
    std::chrono::milliseconds drain_after_finish{1000};
  };

  /// Creates its own participant (rig.participant(options.name)) and a
  /// reader of every data topic plus hil/rig_status.
  /// @throws std::runtime_error / ConfigError as hil::transport does
  RunCollector(const RigConfig& rig, RowSink sink, Options options);
  RunCollector(const RigConfig& rig, RowSink sink) : RunCollector(rig, std::move(sink), Options{}) {}
  ~RunCollector();
  RunCollector(const RunCollector&) = delete;
  RunCollector& operator=(const RunCollector&) = delete;

  /// Waits until every reader has matched its writer, then announces the
  /// collector (as poll() would). @return false on timeout
  bool wait_matched(std::chrono::nanoseconds timeout);
  /// The "observer ready" RigStatus went out.
  bool announced() const noexcept { return announced_; }

  /// Waits up to `timeout` for data, takes everything available and hands
  /// complete rows on. @return rows handed on by this call
  std::size_t poll(std::chrono::nanoseconds timeout);

  /// poll() until every expected row is handed on or given up, or the plant
  /// reported the end and nothing arrived for `drain_after_finish`, or
  /// nothing arrived for `idle_timeout`, or `keep_going` returned false;
  /// then finish().
  /// @return true if every expected row was handed on
  bool run(std::chrono::nanoseconds idle_timeout, const std::function<bool()>& keep_going = {});

  /// Hands on the remaining complete rows in order, counts every other
  /// expected frame incomplete. Idempotent.
  void finish();

  /// Wakes a poll() in progress from another thread.
  void interrupt();

  const CollectorCounts& counts() const noexcept { return counts_; }
  /// The scenario's step count: the rows a complete run has.
  std::uint64_t expected_rows() const noexcept { return expected_; }
  /// The plant published RigStatus STOPPED (the run is over).
  bool plant_finished() const noexcept { return plant_finished_; }
  /// Times the plant entered its safe state (from its RigStatus).
  std::uint64_t safe_state_entries() const noexcept { return safe_entries_; }
  /// Next frame to hand on.
  std::uint64_t next_frame() const noexcept { return next_; }
  transport::Participant& participant() noexcept { return *participant_; }

 private:
  struct Partial {
    std::uint8_t have = 0;  // bit per part
    PlantTruth truth;
    PlantState state;
    ForceDemand demand;
    ValveCommand command;
  };
  template <class Sig>
  void put(std::uint64_t seq, std::uint8_t bit, const Sig& value, Sig Partial::*field);
  bool complete(std::uint64_t k, const Partial& p) const;
  void emit(std::uint64_t k, const Partial& p);
  std::size_t drain();
  bool take_all();
  bool readers_matched() const noexcept;
  void announce(hil_idl::ProcessState state, const char* detail);
  FrameCounts receipts() noexcept;

  RigConfig rig_;
  RowSink sink_;
  Options options_;
  std::uint64_t expected_ = 0;
  bool cascade_ = false;
  bool tuned_ = false;

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Reader<hil_idl::SensorFrame>> frame_r_;
  std::unique_ptr<transport::Reader<hil_idl::PlantTruth>> truth_r_;
  std::unique_ptr<transport::Reader<hil_idl::RoadSample>> road_r_;
  std::unique_ptr<transport::Reader<hil_idl::PlantState>> state_r_;
  std::unique_ptr<transport::Reader<hil_idl::ForceDemand>> demand_r_;
  std::unique_ptr<transport::Reader<hil_idl::ValveCommand>> command_r_;
  std::unique_ptr<transport::Reader<hil_idl::Gains>> gains_r_;
  std::unique_ptr<transport::Reader<hil_idl::RigStatus>> status_r_;
  std::unique_ptr<transport::Writer<hil_idl::RigStatus>> status_w_;
  std::unique_ptr<transport::Waiter> waiter_;

  std::map<std::uint64_t, Partial> partial_;
  std::uint64_t next_ = 0;
  std::uint64_t newest_complete_ = 0;
  bool any_complete_ = false;
  control::GainGuard guard_;
  GainsInbox inbox_;
  /// Frames at which the plant's safe state began (true) or ended (false).
  std::map<std::uint64_t, bool> safe_changes_;
  bool plant_safe_ = false;
  std::uint64_t safe_entries_ = 0;
  bool plant_finished_ = false;
  bool finished_ = false;
  bool announced_ = false;
  std::uint64_t truths_ = 0;  ///< plant truth samples taken (the plant is stepping)
  std::uint64_t newest_truth_ = 0;  ///< frame of the newest plant truth (the plant's clock as seen here)
  CommandIntake commands_;
  std::uint64_t rig_id_ = 0;  ///< HIL_RIG_ID, in its RigStatus (rig_identity.h)
  std::chrono::steady_clock::time_point last_announce_{};
  /// Receipts (shutdown_receipts.h) of the topics a row is made of.
  ReceiptTracker receipts_;
  bool receipt_asked_ = false;   ///< a stopping process asked: answer at the next poll
  ReceiptAnswers receipt_answers_;
  CollectorCounts counts_;
};

/// The usual sink: the run CSV (optional) and the ride metrics, exactly as
/// `hil sim` computes them.
class RunRecorder {
 public:
  /// @param csv_path  empty: no CSV
  /// @throws std::runtime_error naming the path if the CSV cannot be opened
  explicit RunRecorder(const config::Scenario& scenario, const std::string& csv_path = {});
  void add(const run::RunRow& row);
  /// A RowSink that adds to this recorder (which must outlive it).
  RunCollector::RowSink sink() {
    return [this](const run::RunRow& r) { add(r); };
  }
  /// Closes the CSV. @throws std::runtime_error on a write error
  void close();
  metrics::RideSummary summary() const { return metrics_.summary(); }
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  std::unique_ptr<run::RunCsvWriter> csv_;
  metrics::RideMetrics metrics_;
  double static_load_n_;
  std::uint64_t rows_ = 0;
};

}  // namespace hil::rig
