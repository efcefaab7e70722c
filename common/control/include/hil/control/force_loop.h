#pragma once
/// @file force_loop.h
/// Step 1 of the cascade: the dynamic sliding-mode force loop (eq. 15-25, in
/// the coherent reading in docs/model.md §4). It computes the desired
/// actuator force f_d so that body displacement, velocity and acceleration go
/// to zero; the valve loop (valve_loop.h) makes f_a follow it.
///
/// Surface (eq. 15), x1 = z_s, x2 = ż_s, x3 = z̈_s (body accelerometer):
///   s = λ1 x1 + λ2 x2 + λ3 x3,          λ3 p² + λ2 p + λ1 Hurwitz (eq. 16)
/// or, with a reference height r (body_reference.h; r ≡ 0 in paper mode),
///   s = λ1 (x1 − r) + λ2 (x2 − ṙ) + λ3 (x3 − r̈)
/// which adds −(λ1 ṙ + λ2 r̈ + λ3 r⃛) to K below, −(λ1 r̈ + λ2 r⃛ + λ3 r⁗) to K̇
/// and −(λ1 r⃛ + λ2 r⁗ + λ3 r⁽⁵⁾) to K̈ (none depends on ḟ_d but r⁽⁵⁾ through z⃛_u).
/// Body (eq. 1 differentiated), with the cascade assumption ḟ_a = ḟ_d:
///   m_s ẋ3 = −b_s (x3 − z̈_u) − k_s (x2 − ż_u) + ḟ_d                    (18)
///   ṡ = K + (λ3/m_s) ḟ_d,
///   K = λ1 x2 + λ2 x3 + (λ3/m_s)(−b_s x3 + b_s z̈_u − k_s x2 + k_s ż_u)
/// Law (eq. 24 with its minus sign restored; the printed expansions 19-22 are
/// not used, the law is derived from the line above; see "Discretisation" for
/// the sampled form actually used):
///   ḟ_d = −(m_s/λ3) (K + η sat(s/φ))   ⇒   ṡ = −η sat(s/φ) + r
/// r collects what the law cannot know (model error; with the modelled z̈_u the
/// road term (λ3 b_s/m_s) f_dis). Reaching gain:
///   measured z̈_u:  η = ε
///   modelled z̈_u:  η = ε + (λ3 b_s/m_s) f_dis_bound        (so |r| <= η − ε)
/// and V = s²/2 gives V̇ <= −ε|s| outside the layer: |s| <= φ is reached within
/// t <= |s(0)|/ε (Theorem 1; with sat it is (|s(0)| − φ)/ε) and never left.
///
/// f_d = ∫ ḟ_d dt, forward Euler at the controller period T:
///   f_d[k+1] = f_d[k] + T ḟ_d[k]
/// Update k publishes f_d[k] together with ḟ_d[k]: between samples the demand
/// is the ramp f_d[k] + (t − t_k) ḟ_d[k], whose slope is exactly the published
/// ḟ_d — what the valve loop's surface s_f assumes. (Trapezoid would need
/// ḟ_d[k+1], not yet known.) The integrator is the low-pass that makes f_d
/// chattering-free: sat() acts on ḟ_d, not on f_d.
///
/// Discretisation of the law (midpoint_correction, default on): along that ramp
/// the state moves and K with it, so eq. (24) evaluated at t_k gives the surface
/// a mean slope of −η sat + ½ΔK per period, an O(T) error (≈ 5 % of ε at wheel
/// hop with T = 1 ms; inside the layer it biases s by ½ΔK φ/(Tη), and z_s by s/λ1:
/// with λ1 = 1 that is centimetres). With K̇ = K̇0 + b ḟ_d along the model below,
///   b = (λ2 − λ3 b_s/m_s)/m_s − λ3 b_s/(m_s m_u),
/// the law asks K + (T/2) K̇ + (λ3/m_s) ḟ_d = −η sat(s/φ), i.e.
///   ḟ_d = −(K + (T/2) K̇0 + η sat(s/φ)) / (λ3/m_s + (T/2) b)
/// and the mean slope is −η sat(s/φ) to O(T²) (tested). What no sampled law can
/// see remains: on a moving road the road's share of the wheel jerk,
/// ½T (λ3 b_s/m_s)|k_t ż_r + b_t z̈_r|/m_u.
///
/// Anti-windup: see AntiWindupParams (clamp at margin·P_s A_p, stop integrating
/// in the saturating direction, optional back-calculation toward measured f_a).
/// The published ḟ_d is the rate f_d really moves with after both.
///
/// f̈_d (for the valve loop, eq. 28) is the ANALYTIC derivative of the law
/// along the closed-loop model, not a difference: no lag, no noise gain of
/// 1/T, and exact whenever the model is (tested against finite differences):
///   f̈_d = −(K̇ + η [|s| < φ] ṡ/φ + (T/2) K̈0) / (λ3/m_s + (T/2) b)
///   K̇   = λ1 x3 + λ2 ẋ3 + (λ3/m_s)(−b_s ẋ3 + b_s z⃛_u − k_s x3 + k_s z̈_u)
///   ẋ3  = (−b_s(x3 − z̈_u) − k_s(x2 − ż_u) + ḟ_d)/m_s                (cascade: ḟ_a = ḟ_d)
///   z⃛_u = (b_s x3 + k_s x2 − (b_s+b_t) z̈_u − (k_s+k_t) ż_u − ḟ_d)/m_u   (eq. 2 differentiated)
///   ṡ   = K + (λ3/m_s) ḟ_d                                         (= −η sat(s/φ) without bleed)
///   K̈0  = d/dt K̇0 along the same model (the correction's own rate; 0 without it)
/// Neglected: the road-rate part of the wheel jerk ḟ_dis = (b_t z̈_r + k_t ż_r)/m_u
/// (bounded on smooth roads: k_t ż_r/m_u ≤ 140 m/s³ for |ż_r| ≤ 5 cm/s; an
/// impulse at a road jump), the actuator's tracking error ḟ_a − ḟ_d, the
/// derivative of the back-calculation term (zero under the cascade: ė = 0), and
/// the gains' time variation. The wheel jerk itself is NOT neglected: at wheel
/// hop b_s z⃛_u dominates f̈_d (≈ 375 N·s/m × 10³ m/s³ after a 5 cm jump).
/// When the clamp holds f_d at a limit, ḟ_d = f̈_d = 0.
///
/// Ports:   PlantState, Gains  ──► update() ──►  ForceDemand {f_d, ḟ_d, f̈_d, s, saturated}
/// State:   f_d (the integrator) [N].
/// Units:   with λ3 dimensionless s is in m/s², λ2 in 1/s, λ1 in 1/s², ε_force in m/s³,
///          φ_force in m/s².
///
/// Lifecycle: construct (validates, may throw) → reset(f_d0) (activate; pass
/// the measured f_a for a bumpless start) → update() every period (real-time:
/// no allocation, no lock, no exception, no logging).

#include <cstdint>

#include "hil/control/body_reference.h"
#include "hil/control/control_params.h"
#include "hil/core/signals.h"

namespace hil::control {

class ForceLoop {
 public:
  /// @throws ConfigError listing every invalid parameter.
  explicit ForceLoop(const ForceLoopParams& params);

  /// Restarts the integrator at f_d0 [N] (clamped to the force limit).
  void reset(double f_d0_n = 0.0) noexcept;

  /// One controller period. `gains` must have passed check_gains() (hold them
  /// in a GainGuard); a set that does not, an invalid state
  /// (PlantState::valid == false) or any non-finite input holds f_d
  /// (ḟ_d = f̈_d = 0) and counts a hold. The output carries state.stamp.
  ForceDemand update(const PlantState& state, const Gains& gains) noexcept;

  /// The integrator's value, f_d[k+1] after the last update [N].
  double f_d_n() const noexcept { return f_d_n_; }
  /// margin · P_s A_p of the controller's model [N].
  double force_limit_n() const noexcept { return force_limit_n_; }
  /// Reaching gain η in use for these gains [units of s per second].
  double eta(const Gains& gains) const noexcept;
  /// Updates that held (invalid state, bad gains, non-finite result).
  std::uint64_t hold_count() const noexcept { return holds_; }
  const ForceLoopParams& params() const noexcept { return params_; }

 private:
  ForceDemand hold(const PlantState& state) noexcept;

  ForceLoopParams params_;
  double force_limit_n_;
  double f_d_n_ = 0.0;
  double last_s_ = 0.0;
  bool last_saturated_ = false;
  std::uint64_t holds_ = 0;
  BodyReference reference_;
};

}  // namespace hil::control
