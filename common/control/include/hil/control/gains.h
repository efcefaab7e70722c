#pragma once
/// @file gains.h
/// Checking, guarding and presets of the surface coefficients and reaching-law
/// parameters (hil::Gains) of both loops.
///
/// Conditions (docs/model.md §4, "Force loop" and "Gains"):
///   λ3 p² + λ2 p + λ1 Hurwitz (eq. 16)  ⇔  λ1, λ2, λ3 > 0  (all of one sign; we fix it positive)
///   λ4 p + λ5 Hurwitz (eq. 27)          ⇔  λ4, λ5 > 0
///   ε > 0 (eq. 24-25, 33-34) and φ > 0 per loop: ε, φ of the force loop are in
///   units of s (m/s² when λ3 is dimensionless), those of the valve loop in
///   units of s_f (N/s with λ4 dimensionless); one pair cannot serve both.
/// Every field must also be finite.
///
/// Gains may come from configuration, from the tuner or from a topic: a set
/// that breaks any condition is refused and the last good set stays in force
/// (GainGuard). The cyclic path never allocates: check_gains() returns a code,
/// text is produced only on request.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "hil/core/problems.h"
#include "hil/core/signals.h"

namespace hil::control {

/// The checked fields of hil::Gains, in declaration order.
enum class GainField : std::uint8_t {
  lambda1 = 0, lambda2, lambda3, lambda4, lambda5, eps_force, phi_force, eps_valve, phi_valve,
};
inline constexpr std::size_t kGainFieldCount = 9;

/// Why a field was refused.
enum class GainFault : std::uint8_t {
  none = 0,
  not_finite,    ///< NaN or ±Inf
  not_positive,  ///< <= 0 (Hurwitz condition for λ, reaching condition for ε, layer for φ)
};

/// Result of a non-allocating check: the first refused field, if any.
struct GainCheck {
  GainFault fault = GainFault::none;
  GainField field = GainField::lambda1;  ///< meaningful only when fault != none
  double value = 0.0;                    ///< the refused value

  bool ok() const noexcept { return fault == GainFault::none; }
};

/// Config key suffix of a field ("lambda1", ..., "phi_valve").
std::string_view gain_field_name(GainField field) noexcept;
/// The value of a field.
double gain_value(const Gains& gains, GainField field) noexcept;

/// First refused field in declaration order, or ok. Real-time safe: no
/// allocation, no throw.
GainCheck check_gains(const Gains& gains) noexcept;

/// Every refused field as {prefix.field, value, why}. Allocates: configuration time only.
Problems validate_gains(const Gains& gains, const std::string& prefix = "gains");

/// "gains.lambda3 = -1: must be > 0 (λ3 p² + λ2 p + λ1 Hurwitz)". Allocates.
std::string describe(const GainCheck& check, const std::string& prefix = "gains");

/// Holds the gains in force and refuses bad ones.
///
/// Lifecycle: construct with a valid set (configuration time, may throw), then
/// `offer()` from the cyclic path (no allocation, no throw, no lock: one owner
/// thread). A refused set leaves the gains in force untouched.
class GainGuard {
 public:
  /// @throws ConfigError listing every problem of `initial`.
  explicit GainGuard(const Gains& initial);

  /// Accepts `candidate` if it passes check_gains(), else keeps the last good
  /// set, counts the rejection and remembers why. Real-time safe.
  /// @return true if accepted.
  bool offer(const Gains& candidate) noexcept;

  /// The gains in force (always valid).
  const Gains& gains() const noexcept { return gains_; }
  std::uint64_t accepted_count() const noexcept { return accepted_; }
  std::uint64_t rejected_count() const noexcept { return rejected_; }
  /// Why the last rejection happened (ok() if there was none yet).
  const GainCheck& last_rejection() const noexcept { return last_rejection_; }
  /// gains_seq of the last rejected set.
  std::uint64_t last_rejected_seq() const noexcept { return last_rejected_seq_; }
  /// Text of the last rejection, formatted on request. Allocates: not for the cyclic path.
  std::string last_rejection_message() const;

 private:
  Gains gains_;
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
  GainCheck last_rejection_{};
  std::uint64_t last_rejected_seq_ = 0;
};

/// Eq. (37) as printed: λ = (1, 6, 6, 10, 0.2), ε = 20, φ = 0.3 for BOTH loops.
///
/// Faithful, and the tuner's starting point, but not a good fixed design
/// (docs/model.md §4, "Gains"): the force surface has roots −0.21 and −0.79 1/s (the
/// body drifts, 21 cm on road 1 in the feasibility sketch); the force error
/// decays at λ5/λ4 = 0.02 1/s; and ε = 20 in units of s_f (N/s²) would need
/// minutes for the valve loop to reach its surface from a 1 kN error. A single
/// ε, φ cannot serve loops whose surfaces have different units.
Gains paper_initial_gains();

/// A fixed design of this project, with the ValveLoopParams defaults
/// (reaching_rate_per_s = 200 1/s):
///   force loop  λ1, λ2, λ3 = 25 1/s², 10 1/s, 1: on s = 0 the body obeys
///               z̈ + 10 ż + 25 z = 0, a double root at −5 1/s (critically damped
///               0.8 Hz, below the 1.17 Hz body mode; feasibility sketch: 0.02 m/s²
///               RMS and 0.5 cm on road 1 with an ideal actuator; the printed
///               λ = (1, 6, 6) drifts 21 cm because a residual s maps to z_s = s/λ1).
///               ε = 20 m/s³ reaches from |s| ≈ 2 m/s² in 0.1 s; φ = 1 m/s² gives a
///               layer rate ε/φ = 20 1/s, an order below the valve loop's 200 1/s:
///               the inner loop is the faster one, as the cascade assumes.
///   valve loop  λ4, λ5 = 1, 10 1/s: force-error time constant λ4/λ5 = 0.1 s = 3τ,
///               inside the valve bandwidth 1/τ = 30 1/s (the law inverts the valve
///               lag, but a slower error dynamics keeps the spool motion it asks
///               for within what the valve and its stroke deliver).
///               φ = 500 N/s: |f_a − f_d| <= φ/λ5 = 50 N (1.5 % of P_s A_p) in the
///               layer. ε = 1e5 N/s²: layer rate ε/φ = 200 1/s (0.2 per 1 ms period,
///               well inside discrete stability, also with a valve gain error ρ = 2);
///               even without the τ estimate it keeps s_f inside the layer against
///               the residual (1−ρ)|D|, |D| ≈ 2e5 N/s², of a ±50 % τ error on a 1 kN,
///               2 Hz demand (tested).
///               The proportional reaching rate 200 1/s clears the s_f ≈ 1e5 N/s
///               excursions of a road jump in ≈ 25 ms instead of ≈ 1 s.
Gains recommended_fixed_gains();

}  // namespace hil::control
