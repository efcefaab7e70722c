#pragma once
/// @file control_params.h
/// Parameters of the two cascaded controllers (force loop, eq. 15-25; valve
/// loop, eq. 26-34; ordinary SMC comparator, eq. 36), one struct per loop and
/// the library's aggregate `ControlParams`.
///
/// The controllers carry their OWN copy of the plant model (`vehicle`,
/// `actuator`): robustness runs perturb the plant (±20 % m_s, k_s, ±50 % τ)
/// while the controllers keep the nominal values, so nothing here is shared
/// with the simulated plant by reference.
///
/// Every `validate()` returns every problem as {key, value, why}; the loops'
/// constructors throw `ConfigError` on any. Keys are `<prefix>.<field>`, e.g.
/// `force_loop.anti_windup.force_limit_margin`.

#include <cstdint>
#include <string>
#include <string_view>

#include "hil/control/body_reference.h"
#include "hil/control/bypass_blend.h"
#include "hil/core/problems.h"
#include "hil/model/plant_params.h"

namespace hil::control {

/// Where the controllers take the wheel acceleration z̈_u from.
enum class WheelAccelSource : std::uint8_t {
  /// PlantState::ddz_u_mps2, the wheel accelerometer (what a rig has). The road
  /// then needs no bound: it is inside the measurement. Default.
  measured,
  /// Eq. (7) corrected (docs/model.md §1): z̈_u = (b_s ż_s + k_s z_s
  /// − (b_s+b_t) ż_u − (k_s+k_t) z_u − f_a)/m_u + f_dis with the road term
  /// f_dis = (b_t ż_r + k_t z_r)/m_u unknown (taken as 0) and dominated by the
  /// reaching gain through a configured bound |f_dis| <= f_dis_bound_mps2.
  /// Paper-faithful; note that f_dis contains the absolute road HEIGHT
  /// (k_t z_r/m_u ≈ 2769 z_r m/s²), so the bound is large.
  model,
};

/// Which valve law drives i_sv.
enum class ValveLawKind : std::uint8_t {
  dynamic,   ///< dynamic SMC on s_f = λ4(ḟ_a−ḟ_d) + λ5(f_a−f_d), eq. (26)-(33): smooth i_sv
  ordinary,  ///< ordinary SMC on s_f = λ5(f_a−f_d), eq. (36): x_sp computed, chatters (comparator)
};

std::string_view to_string(WheelAccelSource source);
std::string_view to_string(ValveLawKind law);
/// Inverse of to_string ("measured" | "model"). @throws ConfigError naming `key`.
WheelAccelSource parse_wheel_accel_source(std::string_view text, const std::string& key = "wheel_accel_source");
/// Inverse of to_string ("dynamic" | "ordinary"). @throws ConfigError naming `key`.
ValveLawKind parse_valve_law(std::string_view text, const std::string& key = "valve_law");

/// Anti-windup of the force loop's integrator f_d = ∫ ḟ_d dt.
///
/// 1. Clamp (always on): |f_d| <= force_limit_margin · P_s A_p. When the next
///    integration step would leave that band, f_d stops at the limit and the
///    published rate ḟ_d is the rate that actually happened (0 once at the
///    limit), so integration stops in the saturating direction only.
/// 2. Back-calculation (optional, default on): when the actuator cannot follow
///    (valve too slow at a road discontinuity, oil column at the relief limit),
///    the law keeps pushing because s does not fall, and f_d runs away from the
///    force that exists; once the actuator recovers, the stored excess comes out
///    as an overshoot and a slow drift of the body. The integrator is therefore
///    bled toward the measured force:
///        ḟ_d += dz(f_a − f_d, back_calc_threshold_n) / back_calc_time_s
///    with the dead zone dz(e, E) = e − E sgn(e) for |e| > E, else 0. The dead
///    zone leaves normal tracking (|e| of tens of N) untouched and keeps the
///    reaching law exact there; the time constant makes the bleed act on errors
///    that persist ("large for a long time"): a short transient moves f_d by
///    only ∫dz/T. The term is continuous in e (no timer, no switch, no jump).
struct AntiWindupParams {
  double force_limit_margin = 0.95;     ///< fraction of P_s A_p the demand may reach, (0, 1]
  bool back_calculation = true;         ///< bleed f_d toward the measured f_a (see above)
  double back_calc_threshold_n = 200.0; ///< dead zone of the bleed [N], finite, >= 0
  double back_calc_time_s = 0.1;        ///< bleed time constant [s], finite, >= period

  Problems validate(const std::string& prefix, double period_s) const;
};

/// Force loop (step 1): the controller's model and its options.
struct ForceLoopParams {
  model::VehicleParams vehicle;    ///< m_s, b_s, k_s (law); m_u, b_t, k_t (z̈_u model, f̈_d wheel jerk)
  model::ActuatorParams actuator;  ///< only P_s and A_p are used: the force limit P_s A_p
  double period_s = 1.0e-3;        ///< controller period [s], (0, 0.1]; the integrator's step
  WheelAccelSource wheel_accel_source = WheelAccelSource::measured;
  /// Bound on |f_dis| = |b_t ż_r + k_t z_r|/m_u [m/s²], finite, >= 0; used only
  /// with WheelAccelSource::model. Default: |z_r| <= 5 cm, |ż_r| <= 5 cm/s on the
  /// Table 1 tyre: 124600·0.05/45 + 415·0.05/45 = 138.9 → 140 m/s².
  double f_dis_bound_mps2 = 140.0;
  /// Discretisation of the law (see force_loop.h): true = midpoint-corrected
  /// rate, the surface's mean slope over a period is −η sat(s/φ) to O(T²);
  /// false = plain eq. (24) evaluated at t_k, O(T) error (≈ 5 % of ε at wheel hop
  /// with T = 1 ms, which biases s inside the layer and makes z_s drift).
  bool midpoint_correction = true;
  AntiWindupParams anti_windup;
  /// The height the body is regulated to (body_reference.h): paper (r ≡ 0) or road_following.
  ReferenceParams reference;

  Problems validate(const std::string& prefix = "force_loop") const;
};

/// Valve loop (step 2), for both laws.
struct ValveLoopParams {
  model::VehicleParams vehicle;    ///< only for WheelAccelSource::model (eq. 7)
  model::ActuatorParams actuator;  ///< β, A_p, τ, α, P_s, γ, stroke, play: the controller's copy
  /// Whether the actuator has a bypass to blend (only `enabled` is read).
  model::BypassParams bypass;
  double period_s = 1.0e-3;        ///< controller period [s], (0, 0.1]; i_sv is held over it
  ValveLawKind law = ValveLawKind::dynamic;
  /// Dynamic law: saturation-aware blend of the bypass (bypass_blend.h); off
  /// without a bypass. The spool command is scaled by (1 − o_cmd).
  BypassBlendParams blend;
  /// z̈_u in f̈_a = ... − α A_p²(z̈_s − z̈_u). `model` is supported for symmetry
  /// with the force loop, but there the road term enters ṡ_f with the gain
  /// λ4 α A_p² ≈ 4.9e6 N/m: a 5 cm road is ≈ 7e8 N/s², far beyond the valve's
  /// authority (≈ 5e7 N/s² at full stroke). Use `measured`.
  WheelAccelSource wheel_accel_source = WheelAccelSource::measured;
  /// Floor on the valve's pressure drop used for the control gain [Pa],
  /// (0, P_s): g = sqrt(P_s − sgn(x_v) f_a/A_p) is replaced by
  /// max(g, sqrt(min_pressure_drop_pa)) in the denominator of the law
  /// (k15 = λ4 γ A_p g/τ → 0 as f_a → ±P_s A_p). 1e5 Pa = 1 bar ≈ 1 % of P_s:
  /// below it the valve model (turbulent orifice) is not trusted anyway, and the
  /// command goes to the stroke limit instead of to infinity.
  double min_pressure_drop_pa = 1.0e5;
  /// |i_sv| limit [m of spool], (0, actuator.spool_stroke_m]. ValveCommand::limited
  /// reports clipping. Default: the default valve's full stroke (a scenario
  /// that does not set `valve_loop.i_sv_limit_m` takes its own valve's stroke).
  double i_sv_limit_m = model::ActuatorParams{}.spool_stroke_m;
  /// Dynamic law, play compensation: time constant [s] (>= period) with which
  /// the spool is driven across the play's dead band toward the edge that
  /// moves x_v in the wanted direction. period = deadbeat (one step).
  double deadband_crossing_time_s = 2.0e-3;
  /// Dynamic law, play compensation: the wanted edge is x_v + h sat(ẋ_v*/band);
  /// `band` [m/s] > 0 makes the inverse continuous so that ẋ_v* ≈ 0 (force-rate
  /// reversals, noise) does not throw the spool from edge to edge.
  double deadband_rate_band_mps = 2.0e-6;
  /// Ordinary law: boundary layer of s_f = λ5(f_a−f_d) [N/s], finite, >= 0;
  /// 0 = pure sign(s_f) (the textbook law, chattering by design).
  double ordinary_phi_nps = 0.0;

  /// Dynamic law, discretisation: predict the quarter car and the actuator over
  /// the period (linear model, exact matrix exponential) when choosing the held
  /// command. The closed valve's oil column is so stiff (α A_p² ≈ 4.9e6 N/m,
  /// ω = sqrt(α A_p² (1/m_s + 1/m_u)) ≈ 360 rad/s, ωT = 0.36 at 1 kHz) that the
  /// drift of ṡ_f changes a lot within one period. false: accelerations frozen
  /// over the period (the right model for blocked mechanics, PlantParams::hold_mechanics).
  bool predict_mechanics = true;
  /// Dynamic law: proportional part k [1/s] of the reaching gain,
  /// η2 = ε_valve + k |s_f|, so ṡ_f = −(ε + k|s_f|) sat(s_f/φ2): outside the layer
  /// −ε sgn(s_f) − k s_f (constant-plus-proportional reaching law, Gao & Hung
  /// 1993). V̇ <= −ε|s_f| still holds, so Theorem 2's reaching time |s_f(0)|/ε is
  /// kept, and a large excursion (≈ 1e5 N/s after a road jump) decays in a few
  /// 1/k instead of |s_f|/ε ≈ 1 s. 0 = the paper's constant η2. 0 <= k T <= 0.5.
  double reaching_rate_per_s = 200.0;
  /// Dynamic law: gain κ ∈ [0, 1] of the one-step disturbance estimate (0 = off,
  /// 1 = the last period's prediction error is assumed to repeat in full). It
  /// absorbs what the prediction cannot know — the road's rate, model error
  /// (τ, m_s, k_s), the ramp-vs-exponential spool shape — with one period of lag,
  /// which turns an O(T) residual of the sampled law into O(T²).
  double disturbance_gain = 1.0;
  /// Dynamic law: memory [s] of the least-squares estimate of the valve's step
  /// factor c = 1 − e^{−T/τ} from Δx_sp ≈ c (i_sv − x_sp) (0 = use the model's τ).
  /// The law inverts the valve lag every period; with τ wrong by a factor 2 that
  /// inversion moves the spool twice as far as planned, and against the oil
  /// column's drift (1e6..1e7 N/s² to cancel) that is fatal. The spool LVDT
  /// measures the answer directly, so τ is taken from it (bounded to [1/3, 3]×
  /// the model's c). >= period when on.
  double spool_adaptation_memory_s = 0.05;
  /// Prior weight of the model's τ, as a spool travel [m] (> 0): asked travels
  /// |i_sv − x_sp| well above it override the model, below it the model stays.
  double spool_adaptation_min_step_m = 2.0e-6;

  /// √(min_pressure_drop_pa), the floor on g [√Pa].
  double g_floor() const;
  /// ω of the oil column in the controller's model [rad/s] (0 if !predict_mechanics).
  double oil_column_omega() const;

  Problems validate(const std::string& prefix = "valve_loop") const;
};

/// The library's one parameter struct: both loops.
struct ControlParams {
  ForceLoopParams force;
  ValveLoopParams valve;

  /// Every problem of both loops (keys "force_loop.*", "valve_loop.*").
  Problems validate() const;
};

}  // namespace hil::control
