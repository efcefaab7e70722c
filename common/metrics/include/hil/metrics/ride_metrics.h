#pragma once
/// @file ride_metrics.h
/// Ride, handling and actuator figures of one run, accumulated online.
///
/// Inputs (one RideSample per control step, equally spaced at
/// MetricsParams::sample_rate_hz): body acceleration z̈_s, body and wheel
/// displacement z_s, z_u, suspension travel z_s - z_u, dynamic tyre force
/// k_t(z_r - z_u) + b_t(ż_r - ż_u) with the static tyre load (m_s + m_u) g,
/// actuator force f_a and valve command i_sv.
///
/// Outputs (RideSummary):
/// - rms_body_accel_mps2, peak_body_accel_mps2: RMS and max |z̈_s|;
/// - rms_wk_body_accel_mps2: RMS of z̈_s weighted by ISO 2631-1 Wk (wk_filter.h),
///   the comfort figure; the filter starts at rest with the first sample and
///   nothing is discarded (its 0.4 Hz high-pass settles in ~2 s);
/// - rms_z_s_m, peak_z_s_m: RMS and max |z_s|;
/// - max_susp_travel_m: max |z_s - z_u| (compare with the travel limit);
/// - peak_tyre_load_ratio: max |dynamic tyre force| / static load; < 1 keeps
///   the wheel on the road (samples with a static load <= 0 are skipped);
/// - peak_f_a_n: max |f_a|;
/// - time_at_force_limit_s: time with |f_a| >= force_limit_fraction · force_limit_n
///   (only if force_limit_n > 0 is given, e.g. P_s A_p);
/// - chattering_index (dimensionless, 0..~1): the fraction of the valve
///   command's AC power above chatter_cutoff_hz,
///
///     CI = mean(HP_fc[i_sv - i_sv(0)]²) / var(i_sv),
///
///   HP_fc a 2nd-order Butterworth high-pass (|HP| <= 1). It is invariant to the
///   command's scale and offset (a ratio of powers, the mean removed), 0 for a
///   constant command, ~0 for smooth commands below fc (measured at 1 kHz with
///   the default 25 Hz: 1 Hz sine 3e-6, 5 Hz sine 0.0016 ≈ (5/25)⁴), ~1 for a
///   command that switches sign every few steps (alternating ±1: 1.00, random
///   signs: 0.95, 50 Hz square: 0.95), and small for a slow relay (1 Hz square:
///   0.018, its harmonics above fc). A slow sine carrying a sign(s) switching
///   component of 10 % of its amplitude gives 0.019: CI is the switching
///   component's share of the power, sqrt(CI) its share of the RMS.
///   The cut-off sits above the body (~1 Hz) and wheel-hop (~10 Hz) modes
///   a suspension command legitimately follows, so what it counts is the
///   switching the paper's dynamic SMC is meant to remove. See
///   common/metrics/README.md for the justification and the alternatives.
///
/// Lifecycle: construct (validates, may throw) → add() once per control step
/// (real-time safe: no allocation, no lock, no throw) → summary() at any time.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hil/metrics/wk_filter.h"

namespace hil::metrics {

/// One invalid parameter: configuration key, offending value as text, and why.
struct Problem {
  std::string key;
  std::string value;
  std::string why;
};

/// The parameter struct of hil_metrics.
struct MetricsParams {
  double sample_rate_hz = 1000.0;       ///< control-step rate [Hz], 100..100000
  double force_limit_n = 0.0;           ///< actuator force limit [N], 0 = not given, >= 0
  double force_limit_fraction = 0.99;   ///< "at the limit" threshold, (0, 1]
  double chatter_cutoff_hz = 25.0;      ///< chattering high-pass cut-off [Hz], 0 < fc < 0.4 fs
  /// Every problem (keys "metrics.<field>"); empty = valid.
  std::vector<Problem> validate() const;
};

/// What the plant/rig reports once per control step.
struct RideSample {
  double t_s = 0.0;                  ///< scenario time [s]
  double body_accel_mps2 = 0.0;      ///< z̈_s
  double z_s_m = 0.0;                ///< body displacement
  double z_u_m = 0.0;                ///< wheel displacement (kept for completeness)
  double susp_travel_m = 0.0;        ///< z_s - z_u
  double tyre_force_dyn_n = 0.0;     ///< dynamic tyre force (0 at static equilibrium)
  double tyre_load_static_n = 0.0;   ///< static tyre load (m_s + m_u) g, > 0
  double f_a_n = 0.0;                ///< actuator force
  double i_sv_m = 0.0;               ///< valve command (spool metres, see hil::ValveCommand)
};

/// The figures of one run (all 0 before the first sample).
struct RideSummary {
  std::size_t samples = 0;
  double duration_s = 0.0;  ///< samples / sample_rate_hz
  double t_first_s = 0.0;
  double t_last_s = 0.0;
  double rms_body_accel_mps2 = 0.0;
  double peak_body_accel_mps2 = 0.0;
  double rms_wk_body_accel_mps2 = 0.0;
  double rms_z_s_m = 0.0;
  double peak_z_s_m = 0.0;
  double max_susp_travel_m = 0.0;
  double peak_tyre_load_ratio = 0.0;
  double peak_f_a_n = 0.0;
  double chattering_index = 0.0;
  std::optional<double> time_at_force_limit_s;  ///< set iff force_limit_n > 0
};

/// One figure for tables and JSON: name (= the RideSummary field, unit in the
/// name), value, unit text ("m/s^2", "m", "N", "s", "1").
struct MetricEntry {
  std::string name;
  double value = 0.0;
  std::string unit;
};

/// The summary as a list, in a fixed order, so tools print and serialise it
/// without knowing the fields. time_at_force_limit_s appears only when set.
std::vector<MetricEntry> metric_entries(const RideSummary& summary);

class RideMetrics {
 public:
  /// @throws std::invalid_argument listing every problem of params.
  explicit RideMetrics(const MetricsParams& params);

  /// Accumulate one control step. Real-time safe. Non-finite inputs propagate
  /// (NaN in, NaN out), they are not hidden.
  void add(const RideSample& sample) noexcept;
  /// The figures so far.
  RideSummary summary() const;
  /// Forget everything (filters back at rest).
  void reset() noexcept;

  const MetricsParams& params() const { return p_; }

 private:
  MetricsParams p_;
  WkFilter wk_;
  Biquad chatter_hp_;
  std::array<double, 2> chatter_state_{};
  std::size_t n_ = 0;
  double t_first_s_ = 0.0;
  double t_last_s_ = 0.0;
  double sum_a2_ = 0.0;
  double peak_a_ = 0.0;
  double sum_wk2_ = 0.0;
  double sum_zs2_ = 0.0;
  double peak_zs_ = 0.0;
  double max_travel_ = 0.0;
  double peak_tyre_ratio_ = 0.0;
  double peak_fa_ = 0.0;
  std::size_t n_at_limit_ = 0;
  double isv_first_ = 0.0;
  double isv_mean_ = 0.0;  ///< Welford, of i_sv - i_sv(0)
  double isv_m2_ = 0.0;
  double sum_hp2_ = 0.0;
};

}  // namespace hil::metrics
