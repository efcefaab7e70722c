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

/// Servo valve and double-acting hydraulic actuator (eq. 3-4, Table 1), each
/// parameter with the sane range validate() enforces.
struct ActuatorParams {
  double beta_per_s = 1.0;          ///< leakage term β = α C_tp [1/s], [0, 1e4]
  double A_p_m2 = 3.3e-4;           ///< piston area [m²], [1e-8, 1]
  double tau_s = 1.0 / 30.0;        ///< servo-valve time constant [s], [1e-6, 10] (Table 1 prints 1.30: see docs/model.md)
  double alpha_npm5 = 4.51e13;      ///< α = 4 β_e / V_t [N/m⁵], (0, 1e16]
  double P_s_pa = 10342500.0;       ///< supply pressure [Pa], (0, 1e9]
  double gamma = 1.54e9;            ///< γ = α C_d w sqrt(1/ρ) [N/(m^(5/2) kg^(1/2))], (0, 1e12]
  double spool_stroke_m = 1.0e-3;   ///< |x_sp| limit (end stops) [m], (0, 0.1]
  bool backlash_enabled = true;     ///< the play element B_kl of eq. (4), Fig. 3
  double backlash_half_width_m = 1.0e-5;  ///< half-width of the play band [m], >= 0, < stroke

  /// Largest force the supply pressure can hold, P_s A_p [N] (≈ 3413 N).
  double force_limit_n() const { return P_s_pa * A_p_m2; }
  /// The play's half-width as the models use it: 0 with the play switched off
  /// (B is then the identity: clamp(x_v, x_sp − 0, x_sp + 0) = x_sp).
  double play_half_width_m() const { return backlash_enabled ? backlash_half_width_m : 0.0; }

  Problems validate(const std::string& prefix = "actuator") const;
};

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
