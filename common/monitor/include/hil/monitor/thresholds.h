#pragma once
/// @file thresholds.h
/// `--fail-on` conditions over a snapshot's `metrics` object:
///
///     deadline_miss>0   loop_p99_ms>2   liveliness_lost>0   processes_alive<5
///     deadline_miss.valve_command>=1    rate_hz.sensor_frame<900
///
/// Grammar: METRIC OP NUMBER, OP one of > >= < <= == !=; several conditions
/// may be given in one argument separated by commas. METRIC is any key of
/// the snapshot's `metrics` (docs/monitoring.md lists them). A metric that
/// is absent or null (e.g. no loop sample yet) never trips a `>`/`>=`/`==`
/// condition and always trips a `<`/`<=`/`!=` one: "rate < 900" with no rate
/// at all is a failure.

#include <string>
#include <vector>

#include "hil/monitor/monitor.h"

namespace hil::monitor {

struct Threshold {
  std::string text;    ///< as written
  std::string metric;
  std::string op;      ///< ">", ">=", "<", "<=", "==", "!="
  double value = 0.0;
};

/// @throws std::invalid_argument naming the condition and why
std::vector<Threshold> parse_thresholds(const std::string& text);
std::vector<Threshold> parse_thresholds(const std::vector<std::string>& texts);

struct Violation {
  Threshold threshold;
  std::optional<double> actual;  ///< nullopt: the metric is absent
};

/// Conditions of `thresholds` that `snapshot` trips.
std::vector<Violation> evaluate(const std::vector<Threshold>& thresholds, const Json& snapshot);

/// `{"expr", "metric", "actual", "violated"}` per threshold (the snapshot's `thresholds` array).
Json thresholds_json(const std::vector<Threshold>& thresholds, const Json& snapshot);

}  // namespace hil::monitor
