#pragma once
/// @file fault_window.h
/// What every scripted fault has (sensor_faults.h, actuator_faults.h): a time
/// window start_s <= t < start_s + duration_s, edges to within 1 ns, and a
/// key in messages (its place in the scenario file).

#include <cmath>
#include <string>
#include <vector>

#include "hil/core/problems.h"

namespace hil::model {

/// A sample instant on a fault's edge counts as on it (a fault from 0.3 s
/// starts at sample 300 of a 1 kHz run, whichever way 300 × 0.001 rounds).
inline constexpr double kFaultTimeTolerance_s = 1e-9;

/// The key of fault i in messages: keys[i] ("faults[3]") or prefix[i].
inline std::string fault_key(const std::vector<std::string>& keys, const std::string& prefix, std::size_t i) {
  return i < keys.size() ? keys[i] : prefix + "[" + std::to_string(i) + "]";
}

/// start_s finite and >= 0, duration_s > 0 (infinite: to the end), keyed `k` + "start_s" / "duration_s".
inline void validate_fault_window(Problems& p, const std::string& k, double start_s, double duration_s) {
  require(p, std::isfinite(start_s) && start_s >= 0.0, k + "start_s", start_s, "must be finite and >= 0");
  require(p, !std::isnan(duration_s) && duration_s > 0.0, k + "duration_s", duration_s,
          "must be > 0 (absent: to the end of the run)");
}

/// Two windows share more than their edges' tolerance (0.1 + 0.2 meets 0.3 back to back).
inline bool fault_windows_overlap(double a_start_s, double a_duration_s, double b_start_s, double b_duration_s) {
  return a_start_s < b_start_s + b_duration_s - kFaultTimeTolerance_s &&
         b_start_s < a_start_s + a_duration_s - kFaultTimeTolerance_s;
}

}  // namespace hil::model
