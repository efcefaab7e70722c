#pragma once
/// @file plant_params.h
/// Parameters of the quarter car (eq. 1-2), servo valve (eq. 3) and hydraulic
/// actuator (eq. 4), Table 1 of the paper, with the corrections of
/// docs/model.md (τ = 1/30 s; the play element in metres of spool travel).

#include "hil/core/problems.h"

namespace hil::model {

/// Quarter-car masses, springs and dampers (Table 1). validate() refuses a
/// value outside its sane range (far outside, it is a typo, and the plant
/// would diverge or overflow instead of naming the key).
struct VehicleParams {
  static constexpr double kMinMassKg = 1e-3;
  static constexpr double kMaxMassKg = 1e5;
  static constexpr double kMaxDampingNspm = 1e7;
  static constexpr double kMaxSuspensionStiffnessNpm = 1e8;
  static constexpr double kMaxTyreStiffnessNpm = 1e9;

  double m_s_kg = 240.0;       ///< sprung (body) mass [kg], [1e-3, 1e5]
  double b_s_nspm = 375.0;     ///< suspension damping [N·s/m], [0, 1e7]
  double k_s_npm = 14600.0;    ///< suspension stiffness [N/m], (0, 1e8]
  double m_u_kg = 45.0;        ///< unsprung (wheel) mass [kg], [1e-3, 1e5]
  double b_t_nspm = 415.0;     ///< tyre damping [N·s/m], [0, 1e7]
  double k_t_npm = 124600.0;   ///< tyre stiffness [N/m], (0, 1e9]
  double g_mps2 = 9.81;        ///< gravity [m/s²], (0, 100]; only for the static tyre load (9.81: the notes' 2795.9 N)

  /// Static tyre load (m_s + m_u) g [N]; dynamic tyre load is reported against it.
  double static_tyre_load_n() const { return (m_s_kg + m_u_kg) * g_mps2; }

  Problems validate(const std::string& prefix = "vehicle") const;
};

/// A servo valve as its datasheet rates it: the flow at full stroke with a
/// given pressure drop across the valve (both metering edges, no load), e.g.
/// "38 L/min at 70 bar" (Moog G761/G771-class sizes: 4, 10, 19, 38, 63 L/min).
/// In eq. (4) the flow is Q = (γ/α) x_v sqrt(ΔP): with γ and α fixed (Table 1),
/// the rating IS the stroke, x_max = Q_rated / ((γ/α) sqrt(ΔP_rated)).
struct ValveRating {
  double rated_flow_lpm = 38.0;   ///< flow at full stroke [L/min], > 0
  double rated_drop_bar = 70.0;   ///< the drop it is rated at [bar], > 0 (70 bar: the catalogue convention)
};

/// The default valve, chosen by the sizing rule of docs/model.md ("Valve
/// size"): the catalogue size that passes the 99th percentile of the passive
/// suspension speed on ISO 8608 class C at 72 km/h at the maximum-power load
/// pressure 2/3 P_s.
inline constexpr ValveRating kDefaultValve{38.0, 70.0};
/// The 1 mm-stroke valve of earlier versions (5.4 L/min at 70 bar): kept as
/// the `small_valve` variant of every results table.
inline constexpr double kSmallValveStrokeM = 1.0e-3;

/// Table 1's α and γ, the defaults of ActuatorParams.
inline constexpr double kTable1AlphaNpm5 = 4.51e13;
inline constexpr double kTable1Gamma = 1.54e9;

/// The full stroke [m] of a valve of rating `r` for the orifice coefficient γ/α of eq. (4).
double valve_stroke_for_rating_m(const ValveRating& r, double gamma, double alpha_npm5);

/// Servo valve and double-acting hydraulic actuator (eq. 3-4, Table 1), each
/// parameter with the sane range validate() enforces.
struct ActuatorParams {
  double beta_per_s = 1.0;          ///< leakage term β = α C_tp [1/s], [0, 1e4]
  double A_p_m2 = 3.3e-4;           ///< piston area [m²], [1e-8, 1]
  double tau_s = 1.0 / 30.0;        ///< servo-valve time constant [s], [1e-6, 10] (Table 1 prints 1.30: see docs/model.md)
  double alpha_npm5 = kTable1AlphaNpm5;  ///< α = 4 β_e / V_t [N/m⁵], (0, 1e16]
  double P_s_pa = 10342500.0;       ///< supply pressure [Pa], (0, 1e9]
  double gamma = kTable1Gamma;      ///< γ = α C_d w sqrt(1/ρ) [N/(m^(5/2) kg^(1/2))], (0, 1e12]
  /// |x_sp| limit (end stops) [m], (0, 0.1]: with γ, the valve's size. Default: the
  /// stroke of kDefaultValve (38 L/min at 70 bar ⇒ 7.01 mm with Table 1's γ/α).
  double spool_stroke_m = valve_stroke_for_rating_m(kDefaultValve, kTable1Gamma, kTable1AlphaNpm5);
  bool backlash_enabled = true;     ///< the play element B_kl of eq. (4), Fig. 3
  double backlash_half_width_m = 1.0e-5;  ///< half-width of the play band [m], >= 0, < stroke

  /// Largest force the supply pressure can hold, P_s A_p [N] (≈ 3413 N).
  double force_limit_n() const { return P_s_pa * A_p_m2; }
  /// Eq. (4)'s orifice coefficient γ/α = C_d w/√ρ: flow per metre of opening
  /// per √Pa of drop [m³/s / (m √Pa)].
  double orifice_coefficient() const { return gamma / alpha_npm5; }
  /// Flow at full stroke for a valve drop of `drop_pa` [m³/s].
  double full_stroke_flow_m3ps(double drop_pa) const;
  /// The datasheet rating at `drop_bar` (70 bar by convention) [L/min].
  double rated_flow_lpm(double drop_bar = 70.0) const;
  /// Piston speed the fully open valve passes with no load (drop P_s) [m/s]:
  /// faster suspension motion makes the oil column a rigid link.
  double no_load_piston_speed_mps() const;
  /// The play's half-width as the models use it: 0 with the play switched off
  /// (B is then the identity: clamp(x_v, x_sp − 0, x_sp + 0) = x_sp).
  double play_half_width_m() const { return backlash_enabled ? backlash_half_width_m : 0.0; }

  Problems validate(const std::string& prefix = "actuator") const;
};

/// The over-speed bypass and the blow-off (docs/model.md, "Bypass"): two
/// elements across the piston, from the loaded chamber to the other, that the
/// paper's actuator (eq. 4) does not have. Each takes flow out of the oil
/// column, ḟ_a −= α A_p Q, with the load pressure P_L = f_a / A_p:
///
///   bypass (commanded opening o ∈ [0, 1], first-order lag time_constant_s):
///     Q_b = K_b o P_L / sqrt(max(|P_L|, P_tr))
///         = K_b o sgn(P_L) sqrt(|P_L|)   above the transition pressure P_tr
///           (the turbulent orifice law), linear (laminar) below it;
///     K_b = rated flow / sqrt(rated drop), fully open.
///   blow-off (passive relief, cracks at crack_ratio · P_s):
///     Q_r = K_r sgn(P_L) max(0, |P_L| − P_c),  K_r = Q_v(P_s) / (P_s − P_c)
///     so it passes the valve's full no-load flow Q_v(P_s) at P_L = P_s.
///
/// A fully open bypass makes the actuator a Maxwell element (oil column in
/// series with a damper of A_p² sqrt(P_tr) / K_b ≈ 24 N·s/m), within a few
/// percent of passive (tested). The price is a fast mode of rate
/// α K_b o / sqrt(P_tr) (2e5 1/s fully open): while the bypass is open the
/// plant takes RK4 sub-steps short enough for it.
struct BypassParams {
  bool enabled = true;            ///< false: neither element exists (eq. 4 as printed)
  double rated_flow_lpm = 60.0;   ///< fully open bypass: flow at rated_drop_bar [L/min], > 0
  double rated_drop_bar = 5.0;    ///< [bar], > 0
  double transition_bar = 1.0;    ///< laminar below this load pressure [bar], > 0
  double time_constant_s = 0.01;  ///< opening lag [s], > 0
  /// Below this opening a closing bypass is seated (exactly 0): a poppet
  /// closes on its seat; it also ends the bypass's short sub-steps. [0, 0.1]
  double seat_opening = 1.0e-3;
  bool blow_off = true;           ///< the passive relief exists
  double crack_ratio = 0.8;       ///< P_c / P_s, (0, 1)

  /// K_b = rated flow / sqrt(rated drop) [m³/s / √Pa].
  double flow_coefficient() const;
  Problems validate(const std::string& prefix = "actuator.bypass") const;
};

/// Bypass flow [m³/s] at opening o and load pressure P_L (the law above).
double bypass_flow_m3ps(const BypassParams& b, double opening, double load_pressure_pa);
/// Blow-off flow [m³/s] at load pressure P_L for the valve of `a`.
double blow_off_flow_m3ps(const BypassParams& b, const ActuatorParams& a, double load_pressure_pa);

/// Tyre-enveloping / shaker-bandwidth filter on the road input (off by default:
/// off reproduces the printed roads exactly). Critically damped second order:
/// z̈_rf = ω²(z_r − z_rf) − 2ω ż_rf, ω = 2π cutoff.
struct RoadFilterParams {
  bool enabled = false;
  double cutoff_hz = 10.0;  ///< > 0; ~ speed / (2π · contact-patch length) for a tyre

  Problems validate(const std::string& prefix = "road.filter") const;
};

/// Numerical integration of the plant.
struct IntegratorParams {
  /// Largest RK4 sub-step [s]. The closed valve makes the oil column a stiff
  /// spring (α A_p² ≈ 4.9e6 N/m, ≈ 52 Hz on the wheel mass): explicit RK4 is
  /// accurate and stable well below 1e-4 s. Range [1e-7, 1e-2] s and at
  /// most the control period (Scenario::validate): below 1e-7 s a run is
  /// millions of sub-steps per second of road, a typo rather than a choice.
  static constexpr double kMinStepS = 1e-7;
  double max_step_s = 1.0e-4;

  Problems validate(const std::string& prefix = "sim") const;
};

struct PlantParams {
  VehicleParams vehicle;
  ActuatorParams actuator;
  BypassParams bypass;
  RoadFilterParams road_filter;
  IntegratorParams integrator;
  /// false: passive suspension, f_a ≡ 0 (the paper: "if f_a = 0 the suspension
  /// is inactive"). A closed valve is NOT passive: it locks the suspension.
  bool actuator_active = true;
  /// Blocked-mechanics bench test: body and wheel held still, only valve and
  /// actuator integrate (checks the actuator model on its own).
  bool hold_mechanics = false;

  Problems validate() const;
};

}  // namespace hil::model
