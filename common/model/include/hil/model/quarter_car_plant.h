#pragma once
/// @file quarter_car_plant.h
/// The simulated plant: quarter car (eq. 1-2), servo valve (eq. 3), play
/// element and hydraulic actuator (eq. 4), optional road filter.
///
/// State x (metres, m/s, newtons from static equilibrium):
///   [z_s, ż_s, z_u, ż_u, f_a, x_sp, z_rf, ż_rf]
///
///   m_s z̈_s = −b_s(ż_s − ż_u) − k_s(z_s − z_u) + f_a                        (1)
///   m_u z̈_u =  b_s(ż_s − ż_u) + k_s(z_s − z_u) − f_a
///              + b_t(ż_r − ż_u) + k_t(z_r − z_u)                              (2)
///   ẋ_sp    = (i_sv − x_sp)/τ                                                 (3)
///   ḟ_a     = −α A_p²(ż_s − ż_u) − β f_a + γ A_p x_v sqrt(P_s − sgn(x_v) f_a/A_p)   (4)
///   x_v     = B(x_sp), the play operator (Fig. 3)
///
/// Limits handled explicitly so no NaN can come out:
///  - the square-root argument is clamped at 0 (no flow against a pressure
///    the supply cannot overcome);
///  - |f_a| ≤ P_s A_p (pressure relief): at the limit ḟ_a may only point
///    inwards, and f_a is clamped after every sub-step;
///  - |x_sp| ≤ spool stroke (end stops), likewise; i_sv is clipped to the stroke.
///
/// Input: i_sv held constant (zero-order hold) over advance(dt); dt is split
/// into the fewest equal RK4 sub-steps no longer than integrator.max_step_s.
/// The play operator's memory is updated after each sub-step; within a
/// sub-step it is frozen (x_v = clamp(anchor, x_sp ± h) stays continuous).

#include <Eigen/Core>

#include "hil/core/signals.h"
#include "hil/model/plant_params.h"
#include "hil/road/road.h"

namespace hil::model {

using PlantVector = Eigen::Matrix<double, 8, 1>;

/// Indices into PlantVector.
enum PlantIndex : Eigen::Index {
  kZs = 0, kDzs, kZu, kDzu, kFa, kXsp, kZrf, kDzrf,
};

/// Road input the mechanics see after the optional filter.
struct EffectiveRoad {
  double z_r_m;
  double dz_r_mps;
};

/// The plant's parameters folded into the products and inverses the ODE
/// uses, computed once (the right-hand side runs ~280 000 times per simulated
/// 7 s, and divisions dominate it otherwise).
struct PlantCoefficients {
  explicit PlantCoefficients(const PlantParams& params);
  PlantParams params;
  double inv_m_s, inv_m_u, inv_tau, inv_A_p;
  double alpha_A_p2;   ///< α A_p², the oil column's stiffness [N/m]
  double gamma_A_p;    ///< γ A_p
  double force_limit;  ///< P_s A_p
  double filter_w, filter_w2;
};

/// Right-hand side of the plant ODE. Pure: no state besides its arguments.
PlantVector plant_derivative(const PlantCoefficients& c, const PlantVector& x, double i_sv_m,
                             const road::RoadPoint& road_raw, double x_v_anchor);

/// Same, from the parameters (builds the coefficients: for tests and tools).
/// @param x_v_anchor  play operator output at the start of the sub-step
PlantVector plant_derivative(const PlantParams& params, const PlantVector& x, double i_sv_m,
                             const road::RoadPoint& road_raw, double x_v_anchor);

/// Road under the tyre as the mechanics see it (filtered state or raw road).
EffectiveRoad effective_road(const PlantParams& params, const PlantVector& x,
                             const road::RoadPoint& road_raw);

/// Spool position at the orifice for spool position x_sp.
double valve_opening_m(const ActuatorParams& actuator, double x_v_anchor, double x_sp_m);

class QuarterCarPlant {
 public:
  /// @throws ConfigError listing every invalid parameter.
  QuarterCarPlant(const PlantParams& params, const road::Road& road);

  /// At rest at static equilibrium (all states 0) at time t0_s.
  void reset(double t0_s = 0.0);

  /// Sets the state directly (tests, restarts from a recorded state).
  /// The play memory is set to the opening consistent with x_sp.
  void set_state(const PlantVector& x, double t_s);

  /// Integrates over dt_s with i_sv held. Real-time safe: no allocation.
  void advance(double i_sv_m, double dt_s);

  /// Integrates up to the absolute time t_end_s with i_sv held. Callers that
  /// step on a fixed grid pass t_end = (k+1)·dt computed from the step index,
  /// so time is never accumulated and every process agrees on it bit for bit.
  void advance_to(double i_sv_m, double t_end_s);

  /// Ground truth at the current time (accelerations from the ODE right-hand side).
  PlantTruth truth() const;

  double t_s() const { return t_s_; }
  const PlantVector& state() const { return x_; }
  double x_v_m() const { return x_v_; }
  const PlantParams& params() const { return params_; }
  /// Number of RK4 sub-steps advance(dt_s) takes.
  int substeps_for(double dt_s) const;

 private:
  void project_onto_limits();

  PlantParams params_;
  PlantCoefficients coeff_;
  const road::Road* road_;
  PlantVector x_ = PlantVector::Zero();
  double x_v_ = 0.0;          ///< play operator memory (output at the last sub-step boundary)
  double t_s_ = 0.0;
  double i_sv_applied_m_ = 0.0;
};

}  // namespace hil::model
