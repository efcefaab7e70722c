#pragma once
/// @file observer.h
/// The launcher's own DDS participant: the RunCollector (rows -> CSV and
/// ride metrics, as `hil sim`), every process's RigStatus (state, counters,
/// safe-state entries), the plant's SHUTDOWN broadcast (the end of the run),
/// and optionally the loop latency of every cycle.
///
/// Loop latency of frame k = reception time of valve command k at the
/// launcher - the stamp of sensor frame k it carries (both CLOCK_REALTIME:
/// meaningful in real-time mode, where frames are stamped with the wall
/// clock; in lockstep the stamp is simulated time). The launcher's reader
/// receives the command from the same writer at the same moment as the
/// plant's (one more reader of the same sample), so this is the plant's
/// sensor-to-command latency up to the delivery order of the two readers.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hil/rig/rig.h"

namespace hil::launch {

struct ProcessReport {
  bool seen = false;
  hil_idl::RigStatus last;          ///< the newest RigStatus of this process
  std::uint64_t safe_entries = 0;   ///< transitions into PROCESS_SAFE_STATE
  std::string safe_detail;          ///< detail of the last safe-state report
};

struct LatencyStats {
  std::size_t samples = 0;   ///< commands received (one per answered frame)
  double p50_us = 0, p90_us = 0, p99_us = 0, p999_us = 0, max_us = 0, mean_us = 0;
  std::size_t over_period = 0;  ///< cycles whose command came back later than one control period
};
LatencyStats latency_stats(std::vector<std::int64_t> ns, std::int64_t period_ns);


class RigObserver {
 public:
  struct Options {
    bool collect = true;         ///< run the RunCollector (the rig must count one more observer)
    std::string csv_path;        ///< with collect: the run CSV (empty: none)
    bool loop_latency = false;   ///< measure the loop latency of every cycle
    std::string plant_name = "plant";
    std::string participant_name = "launch";
    std::uint64_t rig_id = 0;    ///< this launch's id (rig_identity.h): another one is a second rig
  };

  /// Creates the participant and every reader (before the children start).
  /// @throws std::runtime_error / ConfigError (e.g. the CSV cannot be opened)
  RigObserver(const rig::RigConfig& rig, Options options);
  ~RigObserver();
  RigObserver(const RigObserver&) = delete;
  RigObserver& operator=(const RigObserver&) = delete;

  /// Starts the collector thread.
  void start();
  /// Lets the collector drain for up to `drain`, then stops it and closes
  /// the CSV. @throws std::runtime_error on a CSV write error
  void stop(std::chrono::milliseconds drain);

  bool collecting() const noexcept { return collector_ != nullptr; }
  /// Every reader the plant must not start before has matched its writer:
  /// with loop_latency, the latency reader (a bystander nobody waits for:
  /// matched late on a loaded machine, it lost every cycle of a 1 s run).
  /// The collector has its own handshake (run_collector.h). True if none.
  bool ready_for_plant() const noexcept;
  /// A RigCommand SHUTDOWN was seen (the plant finished the scenario), and its argument.
  bool shutdown_seen() const noexcept { return shutdown_seen_.load(); }
  std::string shutdown_reason() const;
  std::map<std::string, ProcessReport> processes() const;
  /// RigStatus reports of another rig on the domain (another non-zero rig id,
  /// or a process name this rig does not have), one sentence per process.
  std::vector<std::string> foreign_rigs() const;
  /// The reports as they were when the plant's SHUTDOWN arrived (the run's
  /// own counts, before the shutdown phase); empty if it never did.
  std::map<std::string, ProcessReport> processes_at_end_of_run() const;

  // Progress, while running (any thread).
  std::uint64_t rows() const noexcept { return rows_.load(); }
  double last_t_s() const noexcept { return last_t_s_.load(); }
  std::uint64_t expected_rows() const noexcept { return expected_; }

  // After stop().
  rig::CollectorCounts counts() const;
  metrics::RideSummary summary() const;
  std::uint64_t safe_state_entries() const;
  /// Wall time from the first row to the last row [s] (0 with fewer than 2 rows).
  double loop_wall_s() const noexcept;
  std::optional<LatencyStats> latency() const;

 private:
  rig::RigConfig rig_;
  Options options_;
  std::uint64_t expected_ = 0;
  std::unique_ptr<rig::RunRecorder> recorder_;
  std::unique_ptr<rig::RunCollector> collector_;
  std::unique_ptr<transport::Participant> own_participant_;  // without a collector
  std::unique_ptr<transport::Reader<hil_idl::RigStatus>> status_r_;
  std::unique_ptr<transport::Reader<hil_idl::RigCommand>> command_r_;
  std::unique_ptr<transport::Reader<hil_idl::ValveCommand>> latency_r_;
  std::thread thread_;
  std::atomic<bool> abort_{false};
  std::atomic<bool> done_{false};

  mutable std::mutex mutex_;
  std::map<std::string, ProcessReport> processes_;
  std::map<std::string, ProcessReport> processes_at_end_;
  std::map<std::string, std::string> foreign_;  ///< "<process>@<rig id>" -> sentence
  std::string shutdown_reason_;
  std::vector<std::int64_t> latency_ns_;
  std::atomic<bool> shutdown_seen_{false};

  std::atomic<std::uint64_t> rows_{0};
  std::atomic<double> last_t_s_{0.0};
  std::chrono::steady_clock::time_point first_row_{};
  std::chrono::steady_clock::time_point last_row_{};
  bool stopped_ = false;
};

}  // namespace hil::launch
