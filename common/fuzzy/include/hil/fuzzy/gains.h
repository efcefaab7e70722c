#pragma once
/// @file gains.h
/// Mapping of the network outputs onto sliding-surface gains that are Hurwitz
/// by construction (eq. 16 and eq. 27).
///
/// The force-loop surface s = λ1 x1 + λ2 x2 + λ3 x3 (eq. 15) is Hurwitz iff
/// λ3 p² + λ2 p + λ1 (eq. 16) has both roots in the open left half plane, i.e.
/// iff λ1, λ2, λ3 > 0 (second-order Routh–Hurwitz). The valve-loop surface
/// (eq. 26) needs λ4 p + λ5 (eq. 27) Hurwitz, i.e. λ4, λ5 > 0.
///
/// The network output y_k is unbounded; each tuned gain is
///
///   linear scale: g_k = lo_k + (hi_k - lo_k) · logistic(y_k)
///   log scale:    g_k = lo_k · (hi_k / lo_k)^logistic(y_k)
///
/// with 0 < lo_k < hi_k < inf. Since logistic(y) ∈ [0, 1] in floating point
/// (it saturates, never overflows), g_k ∈ [lo_k, hi_k] ⊂ (0, ∞) for every finite
/// or infinite y_k: no weight of the network can produce a non-Hurwitz surface.
/// A NaN output is mapped to the middle of the range (logistic = 1/2) so that a
/// NaN can never reach a controller; GainTuner additionally holds the last good
/// set when that happens.
///
/// Outputs (order of the network's outputs):
///   0..4  λ1..λ5 (always tuned)
///   5..8  eps_force, phi_force, eps_valve, phi_valve (tuned only when the
///         network has 9 outputs; otherwise copied from a base Gains)
/// Units: those of hil::Gains (λ per the surface's state units, eps in surface
/// units per second, phi in surface units).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "hil/core/signals.h"
#include "hil/fuzzy/problem.h"

namespace hil::fuzzy {

inline constexpr std::size_t kLambdaCount = 5;  ///< λ1..λ5
inline constexpr std::size_t kGainCount = 9;    ///< λ1..λ5, eps_force, phi_force, eps_valve, phi_valve

/// Names of the gains in output order ("lambda1", ..., "phi_valve"), as in hil::Gains and the weights file.
[[nodiscard]] const char* gain_name(std::size_t index) noexcept;

/// Read / write one gain of a hil::Gains by output index (0..8).
[[nodiscard]] double gain_value(const hil::Gains& gains, std::size_t index) noexcept;
void set_gain_value(hil::Gains& gains, std::size_t index, double value) noexcept;

enum class GainScale { linear, log };

/// Admissible interval of one gain.
struct GainRange {
  double lo = 0.1;  ///< lower bound, > 0 (strict: this is what makes the surface Hurwitz)
  double hi = 100.0;  ///< upper bound, > lo, finite
  GainScale scale = GainScale::log;  ///< log suits ranges spanning decades
};

/// Ranges of all nine gains. Defaults bracket the paper's starting set (37)
/// λ = (1, 6, 6, 10, 0.2) and the feasibility sketch's λ = (25, 10, 1) of
/// docs/model.md (§5) with room on both sides; scenarios set their own.
struct GainRanges {
  std::array<GainRange, kGainCount> range{{
      {0.1, 200.0, GainScale::log},   // lambda1
      {0.1, 100.0, GainScale::log},   // lambda2
      {0.05, 20.0, GainScale::log},   // lambda3
      {0.1, 100.0, GainScale::log},   // lambda4
      {0.01, 100.0, GainScale::log},  // lambda5
      {1.0, 500.0, GainScale::log},   // eps_force
      {0.01, 10.0, GainScale::log},   // phi_force
      {1.0, 1e5, GainScale::log},     // eps_valve
      {0.1, 1e4, GainScale::log},     // phi_valve
  }};

  /// Every problem: lo finite and > 0, hi finite and > lo. Keys "gain_ranges.<name>.lo|hi".
  [[nodiscard]] std::vector<Problem> validate(const std::string& prefix = "gain_ranges.") const;
};

/// Logistic 1/(1+e^-y), saturating cleanly at 0 and 1 (no overflow, no NaN for ±inf).
[[nodiscard]] double logistic(double y) noexcept;

/// Gain for one output value (NaN -> middle of the range). Real-time safe.
[[nodiscard]] double map_output(const GainRange& range, double y) noexcept;
/// d gain / d y at y (0 for NaN). Chains a gain-space error into dJ/dy.
[[nodiscard]] double map_output_derivative(const GainRange& range, double y) noexcept;
/// Inverse of map_output, for initialising a network at given gains. Values
/// outside (lo, hi) are clamped to 1e-9 inside the range (finite result).
[[nodiscard]] double gain_to_output(const GainRange& range, double gain) noexcept;

/// Maps n_outputs (5 or 9) network outputs to a full gain set; entries the
/// network does not tune come from `base` (as do gains_seq and stamp).
/// Real-time safe. Precondition: n_outputs is 5 or 9 (other counts: only the
/// first min(n, 9) are mapped).
[[nodiscard]] hil::Gains map_to_gains(const GainRanges& ranges, const double* y, std::size_t n_outputs,
                                      const hil::Gains& base) noexcept;

/// True iff λ1..λ5 are all finite and > 0 (both surfaces Hurwitz) and eps/phi finite and > 0.
[[nodiscard]] bool gains_admissible(const hil::Gains& gains) noexcept;

}  // namespace hil::fuzzy
