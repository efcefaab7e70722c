#pragma once
/// @file run.h
/// The monitor as one call, for `hil monitor --duration S --json
/// --summary-out FILE` and for `hil launch` (write the monitor's final
/// summary next to a run's results):
///
///     hil::monitor::RunOptions ro;
///     ro.duration_s = 10;  ro.summary_out = "out/monitor.json";
///     ro.fail_on = hil::monitor::parse_thresholds("deadline_miss>0,loop_p99_ms>2");
///     auto r = hil::monitor::run(opts, ro, &stop_flag);   // blocks; r.exit_code 0 or 1
///
/// A launcher that already supervises its children rather constructs a
/// Monitor before starting them, calls tick() once a second (or not at all)
/// and at the end write_summary(path, monitor.tick()).

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "hil/monitor/monitor.h"
#include "hil/monitor/thresholds.h"

namespace hil::monitor {

struct RunOptions {
  double duration_s = 0.0;   ///< > 0: stop after this long; 0: until *stop (or forever)
  double period_s = 1.0;     ///< refresh period (one snapshot each)
  std::vector<Threshold> fail_on;
  std::string summary_out;   ///< write the final snapshot here (JSON), if not empty
  /// Called with every snapshot (the final one included), on the calling thread.
  std::function<void(const Json&)> on_snapshot;
};

struct RunResult {
  Json summary;                       ///< the final snapshot (with `thresholds` if any were given)
  std::vector<Violation> violations;  ///< of fail_on in the final snapshot
  int exit_code = 0;                  ///< 0, or 1 if a threshold tripped
};

/// Runs a monitor until duration_s passed or `*stop` turned true (checked
/// every 20 ms), ticking every period_s. @throws as Monitor's constructor
RunResult run(const MonitorOptions& options, const RunOptions& run_options, const std::atomic<bool>* stop = nullptr);

/// Runs on an existing monitor (it keeps running afterwards).
RunResult run(Monitor& monitor, const RunOptions& run_options, const std::atomic<bool>* stop = nullptr);

/// Writes `snapshot` to `path` (pretty JSON, via a temporary file and rename).
/// @throws std::runtime_error naming the path
void write_summary(const std::string& path, const Json& snapshot);

}  // namespace hil::monitor
