#pragma once
/// @file sensor_faults.h
/// Faults of the plant's sensor channels (issue 17): what a sensor, its
/// wiring or the DAQ delivers to ingest when something breaks, applied to
/// the measured value in SI units, after the sensor model and before its raw
/// conversion (so a fault reads in the channel's own unit whatever the
/// calibration):
///
///   si     = raw · gain + offset                 (the value the sensor measured)
///   si'    = fault(si, t)                        (below, in list order)
///   raw'   = (si' − offset) / gain
///
///   stuck       si' = si(t_start)                 the value at the fault's first sample, held
///   offset      si' = si + value                  [unit]
///   drift       si' = si + value · (t − t_start)  [unit/s]
///   gain        si' = si · value                  [1]
///   noise       si' = si + n, n ~ N(0, value²)    [unit], seeded (the scenario's sensors.seed)
///   spikes      si' = si + value at the first sample of every period_s from t_start, else si
///   non_finite  si' = NaN
///
/// A fault is active for start_s <= t < start_s + duration_s (duration_s
/// infinite: to the end of the run), edges to within 1 ns. The plant side of a step (PlantStep)
/// applies them, so `hil sim`, the lockstep rig and the real-time rig run the
/// same faults, bit for bit where the timing is the same. Pure and
/// deterministic; apply() allocates nothing.

#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "hil/core/problems.h"
#include "hil/model/fault_window.h"
#include "hil/core/signals.h"
#include "hil/model/sensor_model.h"

namespace hil::model {

enum class SensorFaultKind : std::uint8_t { stuck, offset, drift, gain, noise, spikes, non_finite };
inline constexpr std::size_t kSensorFaultKindCount = 7;

/// Config spelling ("stuck", "offset", ...).
std::string_view to_string(SensorFaultKind kind) noexcept;
std::optional<SensorFaultKind> sensor_fault_kind(std::string_view name) noexcept;

struct SensorFault {
  SensorFaultKind kind = SensorFaultKind::offset;
  SensorChannel channel = SensorChannel::body_accel;
  double start_s = 0.0;                                         ///< >= 0
  double duration_s = std::numeric_limits<double>::infinity();  ///< > 0; infinite: to the end
  double value = 0.0;     ///< per kind (see the file comment); unused by stuck and non_finite
  double period_s = 0.0;  ///< spikes: > 0

  bool active(double t_s) const noexcept {
    return t_s >= start_s - kTimeTolerance_s && t_s < start_s + duration_s - kTimeTolerance_s;
  }
  /// A sample instant (k / rate, rounded) on a fault's edge counts as on it:
  /// a fault from 0.3 s starts at sample 300 of a 1 kHz run, whichever way
  /// 300 × 0.001 rounds.
  static constexpr double kTimeTolerance_s = kFaultTimeTolerance_s;
};

/// Problems of a list of faults, keyed `keys[i].key` (keys[i]: the item's
/// place in its file, "faults[3]"; missing: prefix[i]): ranges per kind, and
/// a stuck or non_finite fault overlapping in time any other fault of its
/// channel (which of them the sensor shows would depend on list order).
Problems validate_sensor_faults(const std::vector<SensorFault>& faults, const std::vector<std::string>& keys = {},
                                const std::string& prefix = "faults");

class SensorFaults {
 public:
  /// @param calibration  the sensor model's (raw <-> SI), and the noise seed
  SensorFaults(std::vector<SensorFault> faults, const SensorParams& calibration);

  /// Applies every fault active at t_s to `frame` (raw units in, raw units out).
  void apply(double t_s, SensorFrame& frame) noexcept;
  /// Bit i set: faults()[i] is active at t_s (the first 32).
  std::uint32_t active_mask(double t_s) const noexcept;
  /// Back to before the first sample (stuck values forgotten, noise restarted).
  void reset() noexcept;

  const std::vector<SensorFault>& faults() const noexcept { return faults_; }
  bool empty() const noexcept { return faults_.empty(); }

 private:
  std::vector<SensorFault> faults_;
  SensorParams calibration_;
  std::vector<double> held_;          ///< stuck: the value latched at the fault's first sample
  std::vector<char> latched_;         ///< stuck: held_ is set
  std::vector<std::int64_t> spiked_;  ///< spikes: the last period index that had its spike
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
};

}  // namespace hil::model
