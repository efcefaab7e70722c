#pragma once
/// @file valve_loop.h
/// Step 2 of the cascade: the valve command i_sv that makes the actuator force
/// f_a follow the force loop's demand f_d. Two laws behind one interface, so
/// the simulator and the valve service select `valve_law: dynamic | ordinary`:
///
///  - ValveLoop: the dynamic sliding-mode law of eq. (26)-(34), derived from
///    docs/model.md §4 (the printed expansions 29-31 are not used);
///  - OrdinarySmcValve: the ordinary sliding-mode comparator of eq. (36).
///
/// Both see the valve through the controllers' own model (ValveLoopParams:
/// actuator, optional play) and the measured f_a, x_sp, ż_s, ż_u, z̈_s, z̈_u.
///
/// The play (backlash) B of eq. (4): the opening that reaches the orifice is
/// x_v = B(x_sp). x_v is not measured; both laws run a replica of the play
/// operator (model/play_operator.h) driven by the measured x_sp, with the
/// model's half-width h. Because i_sv is held over a period, x_sp is monotone
/// within it and the sampled replica equals the plant's play exactly when h
/// is right.
///
/// Lifecycle: construct (validates, may throw) → reset(x_sp) → update() every
/// period (real-time: no allocation, no lock, no exception, no logging).

#include <cmath>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "hil/control/bypass_blend.h"
#include "hil/control/control_params.h"
#include "hil/core/signals.h"

namespace hil::control {

/// Common interface of the valve laws.
class ValveLaw {
 public:
  virtual ~ValveLaw() = default;
  ValveLaw() = default;
  ValveLaw(const ValveLaw&) = delete;
  ValveLaw& operator=(const ValveLaw&) = delete;

  /// Restarts the play replica at the opening consistent with x_sp_m (x_v = x_sp,
  /// the plant's convention) and forgets the last command.
  virtual void reset(double x_sp_m = 0.0) noexcept = 0;

  /// One controller period. `gains` must have passed check_gains(); a set that
  /// does not, an invalid state or any non-finite input holds the last command
  /// and counts a hold. The output carries state.stamp.
  virtual ValveCommand update(const PlantState& state, const ForceDemand& demand,
                              const Gains& gains) noexcept = 0;

  virtual ValveLawKind kind() const noexcept = 0;
  /// Updates that held.
  virtual std::uint64_t hold_count() const noexcept = 0;
  /// The replica's x_v after the last update [m].
  virtual double x_v_estimate_m() const noexcept = 0;
};

/// Dynamic sliding-mode valve law (eq. 26-34), derived in docs/model.md §4 ("Valve loop").
///
/// Surface (eq. 26), λ4, λ5 > 0 (eq. 27), e = f_a − f_d:
///   s_f = λ4 (ḟ_a − ḟ_d) + λ5 e                                     [N/s with λ4 = 1]
/// ḟ_a is not measured: it is eq. (4) on the controller's model
/// (actuator_force_rate) with measured f_a, ż_s − ż_u and the replica's x_v.
/// Differentiating (eq. 28), with Φ = x_v g the flow term of eq. (4):
///   ṡ_f = λ4 (f̈_a − f̈_d) + λ5 (ḟ_a − ḟ_d)
///   f̈_a = −β ḟ_a − α A_p² (z̈_s − z̈_u) + γ A_p Φ̇,   Φ̇ = ẋ_v g + x_v ġ
///   g   = sqrt(P_s − sgn(x_v) f_a/A_p),   ġ = −sgn(x_v) ḟ_a/(2 A_p g)
///   ẋ_v = ẋ_sp = (i_sv − x_sp)/τ     (play engaged: slope 1)
/// so i_sv enters linearly with k15 = λ4 γ A_p g/τ, and the continuous law is
///   λ4 (A + γ A_p Φ̇ − f̈_d) + λ5 (ḟ_a − ḟ_d) = −η2 sat(s_f/φ2),
///   A = −β ḟ_a − α A_p² (z̈_s − z̈_u)   (the drift of f̈_a)
/// Reaching gain η2 = ε_valve + k |s_f| (k = reaching_rate_per_s; eq. 33's
/// η2 = |k18 f_dis| + ε with a state-dependent bound): V̇ = s_f ṡ_f <= −ε |s_f|
/// outside the layer, so |s_f| <= φ2 is reached within |s_f(0)|/ε (Theorem 2),
/// and faster: a large excursion decays at rate k. Inside the layer
/// λ4 ė + λ5 e = s_f, so |s_f| <= φ2 means |e| <= φ2/λ5 once the initial error
/// has decayed (time constant λ4/λ5).
///
/// Sampled law. i_sv is held over the period T = 1 ms, and the drift A does not
/// hold still meanwhile: the closed valve's oil column is a spring of
/// α A_p² ≈ 4.9e6 N/m between body and wheel, ω = sqrt(α A_p²(1/m_s + 1/m_u))
/// ≈ 360 rad/s, so A turns by ωT ≈ 0.36 rad per period, and the tyre, body and
/// suspension forces move it too (at 1 kHz the frozen-drift law leaves errors
/// of tens of N on 100 N). The law therefore plans the period:
///  1. prediction: the quarter car (eq. 1-2) and the actuator (eq. 4) as a
///     linear system in X = [z_s, ż_s, z_u, ż_u, f_a, Φ, d_s, d_u] with the flow
///     term ramping, Φ(t) = Φ[k] + t w, integrated exactly over T (matrix
///     exponential, once at construction): ḟ_a(T) = r_df·X + b_df w and
///     f_a(T) = r_f·X + b_f w. d_s, d_u are the parts of the measured z̈_s, z̈_u the
///     model does not explain (road, model error), held over the period.
///     predict_mechanics = false freezes the accelerations instead (a bench with
///     blocked mechanics);
///  2. disturbance estimate: the residual r of the last period's prediction,
///     taken with the flow change that really happened (so lost authority —
///     play, stroke limit — is not mistaken for disturbance), is assumed to
///     repeat: it carries the road's rate, model error, the spool's exponential
///     instead of linear path. This turns the O(T) error of the sampled law into
///     O(T²) (Su, Drakunov and Özgüner's one-step-delayed estimate);
///  3. reaching step: w such that s_f(t_k + T) = s_f[k] − T η2 sat(s_f[k]/φ2),
///     with the demand continued by its Taylor polynomial from (f_d, ḟ_d, f̈_d):
///       w = (s_f[k] − T η2 sat − r − λ4(r_df·X − ḟ_d(T)) − λ5(r_f·X − f_d(T))) / (λ4 b_df + λ5 b_f)
///     (b_df ≈ γ A_p T > 0, so the divisor never vanishes); as T → 0 this is the
///     continuous law above;
///  4. opening: Φ(T) = Φ[k] + T w is inverted at the end of the period,
///     x_v(T) = Φ(T)/g(sgn Φ(T), f_a(T)), with f_a(T) predicted — this carries the
///     ġ term and the g switch where x_v crosses 0 (g = sqrt(P_s ∓ f_a/A_p) differs
///     by up to ±35 % between the two sides at 1 kN);
///  5. spool: i_sv = x_sp + travel / c, c = 1 − e^{−T/τ} the spool's exact step
///     under a held command, i.e. k15 = λ4 γ A_p g c/T → λ4 γ A_p g/τ as T → 0.
///     c is measured online from the spool LVDT (least squares with forgetting,
///     spool_adaptation_memory_s): with τ off by a factor 2 the inversion would
///     move the spool twice as far as planned, against a drift of 1e6..1e7 N/s²,
///     and the loop breaks (the robustness rows perturb τ by ±50 %).
///
/// Guards:
///  - g → 0 (f_a at ±P_s A_p on the loading side, no pressure left across the
///    metering edge): the inversion divides by max(g, g_floor),
///    g_floor = sqrt(min_pressure_drop_pa); the command runs into the stroke
///    limit instead of overflowing. At the relief the disturbance estimate is
///    reset (the model's ḟ_a is cut there, the prediction is not).
///  - the play's dead band: inside the band (slope 0) i_sv has no authority over
///    x_v, and the planned travel alone would crawl across it at the force
///    tracking rate (≈ 1e-4 m/s: 0.2 s for a 20 µm band). The spool is also driven
///    toward the edge that moves x_v the wanted way:
///      x_sp,edge = x_v + h sat(ẋ_v*/band),   travel += (T/T_c)(x_sp,edge − x_sp)
///    (T_c = deadband_crossing_time_s, ẋ_v* the planned opening rate). Engaged
///    (x_sp = x_v ± h) with |ẋ_v*| >= band the extra term is 0. sat() keeps the
///    inverse continuous: rates below `band` are not realised (a small rate dead
///    zone the reaching term absorbs) instead of throwing the spool edge to edge.
///  - |i_sv| <= i_sv_limit_m (ValveCommand::limited).
///
/// Ports:  PlantState, ForceDemand {f_d, ḟ_d, f̈_d}, Gains {λ4, λ5, ε_valve, φ_valve}
///         ──► update() ──► ValveCommand {i_sv [m], s_f [N/s], limited, bypass_cmd [0..1]}
///  - saturation-aware blend (bypass_blend.h, ValveLoopParams::blend, with a
///    bypass in the model): bypass_cmd from the valve's predicted utilisation;
///    i_sv is scaled by (1 − bypass_cmd), and while it blends the disturbance
///    estimate is reset and the prediction not trusted (it has no bypass).
/// State:  the play replica's x_v [m]; the last prediction and the disturbance
///         estimate [N/s]; the spool step estimate; the blend; the last command (held on
///         invalid input).
/// Units:  λ4 dimensionless, λ5 [1/s], s_f [N/s], ε_valve [N/s²], φ_valve [N/s];
///         parameter units and ranges in ValveLoopParams.
class ValveLoop final : public ValveLaw {
 public:
  /// @throws ConfigError listing every invalid parameter.
  explicit ValveLoop(const ValveLoopParams& params);

  void reset(double x_sp_m = 0.0) noexcept override;
  ValveCommand update(const PlantState& state, const ForceDemand& demand, const Gains& gains) noexcept override;
  ValveLawKind kind() const noexcept override { return ValveLawKind::dynamic; }
  std::uint64_t hold_count() const noexcept override { return holds_; }
  double x_v_estimate_m() const noexcept override { return x_v_m_; }

  /// The model's ḟ_a at the last update [N/s] (for logging / tests).
  double df_a_estimate_nps() const noexcept { return df_a_nps_; }
  /// The disturbance estimate used at the last update [N/s of s_f per period].
  double disturbance_estimate() const noexcept { return disturbance_; }
  /// The bypass blend (its phase, utilisation, openings).
  const BypassBlend& blend() const noexcept { return blend_; }
  /// The valve time constant the law currently inverts [s] (τ of the model, or
  /// as measured from the spool with spool_adaptation_memory_s > 0).
  double tau_estimate_s() const noexcept { return -params_.period_s / std::log1p(-spool_step_); }
  const ValveLoopParams& params() const noexcept { return params_; }

 private:
  using PredictionVector = Eigen::Matrix<double, 8, 1>;
  void build_prediction();

  ValveLoopParams params_;
  double g_floor_ = 0.0;
  double spool_step_nominal_ = 1.0;  ///< 1 − e^{−T/τ} of the model
  double spool_step_ = 1.0;          ///< the same, as measured (adaptation)
  bool have_spool_sample_ = false;
  double spool_prev_ = 0.0, spool_cmd_prev_ = 0.0;
  double spool_forget_ = 0.0, spool_num_ = 0.0, spool_den_ = 0.0;
  /// One-period prediction: ḟ_a(T) = r_df·X + b_df w, f_a(T) = r_f·X + b_f w.
  PredictionVector r_df_ = PredictionVector::Zero(), r_f_ = PredictionVector::Zero();
  double b_df_ = 0.0, b_f_ = 0.0;
  // Disturbance estimate (one-step prediction error of s_f).
  bool have_prediction_ = false;
  double pred_free_ = 0.0, pred_gain_ = 0.0, pred_Phi_ = 0.0;
  double disturbance_ = 0.0;      ///< 1/(1 − e^{−T/τ}): command offset per metre of spool travel in one period
  double x_v_m_ = 0.0;   ///< play replica memory
  double df_a_nps_ = 0.0;
  ValveCommand last_{};
  std::uint64_t holds_ = 0;
  BypassBlend blend_;
  bool blend_on_ = false;
};

/// Ordinary (non-dynamic) sliding-mode comparator, eq. (36).
///
///   s_f = λ5 (f_a − f_d),   ṡ_f = λ5 (ḟ_a − ḟ_d) = −η sgn_φ(s_f),   η = ε_valve
/// with sgn_φ = sign (ordinary_phi_nps = 0) or sat(s_f/φ) for a thin layer.
/// ḟ_a = −α A_p²(ż_s − ż_u) − β f_a + γ A_p x_v g is algebraic in x_v, so the
/// law yields the OPENING directly (the paper: "x_sp is calculated instead of
/// i_sv"):
///   x_v g(x_v) = Q = (ḟ_d − η sgn_φ(s_f)/λ5 + α A_p²(ż_s − ż_u) + β f_a)/(γ A_p)
///   x_v* = Q / max(g_floor, sqrt(P_s − sgn(Q) f_a/A_p))     (sgn(x_v*) = sgn(Q))
/// The play is inverted in the simplest way (spool to the edge that drags x_v to
/// x_v*: x_sp* = x_v* + h sgn(x_v* − x_v)) and i_sv = clamp(x_sp*). The valve lag
/// τ is ignored, as in the paper's comparison: x_sp* jumps every time s_f
/// changes sign and i_sv chatters. That is its purpose. With the play on, the
/// ignored lag turns the chattering into a slow limit cycle of hundreds of N.
///
/// Ports:  as ValveLoop (only f_d, ḟ_d of the demand are used).
/// State:  the play replica's x_v [m]; the last command.
class OrdinarySmcValve final : public ValveLaw {
 public:
  /// @throws ConfigError listing every invalid parameter.
  explicit OrdinarySmcValve(const ValveLoopParams& params);

  void reset(double x_sp_m = 0.0) noexcept override;
  ValveCommand update(const PlantState& state, const ForceDemand& demand, const Gains& gains) noexcept override;
  ValveLawKind kind() const noexcept override { return ValveLawKind::ordinary; }
  std::uint64_t hold_count() const noexcept override { return holds_; }
  double x_v_estimate_m() const noexcept override { return x_v_m_; }
  const ValveLoopParams& params() const noexcept { return params_; }

 private:
  ValveLoopParams params_;
  double g_floor_;
  double x_v_m_ = 0.0;
  ValveCommand last_{};
  std::uint64_t holds_ = 0;
};

/// The law `params.law` selects (configuration time: allocates).
/// @throws ConfigError listing every invalid parameter.
std::unique_ptr<ValveLaw> make_valve_law(const ValveLoopParams& params);

}  // namespace hil::control
