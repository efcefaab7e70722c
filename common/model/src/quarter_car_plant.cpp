#include "hil/model/quarter_car_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hil/model/play_operator.h"

namespace hil::model {
namespace {

constexpr double sgn(double v) { return (v > 0.0) - (v < 0.0); }

/// A rate that would push a state beyond a one-sided limit is cut to zero.
constexpr double stop_at_limits(double value, double rate, double limit) {
  if (value >= limit && rate > 0.0) return 0.0;
  if (value <= -limit && rate < 0.0) return 0.0;
  return rate;
}

}  // namespace

double valve_opening_m(const ActuatorParams& actuator, double x_v_anchor, double x_sp_m) {
  return actuator.backlash_enabled ? play_output(x_v_anchor, x_sp_m, actuator.backlash_half_width_m) : x_sp_m;
}

EffectiveRoad effective_road(const PlantParams& params, const PlantVector& x, const road::RoadPoint& road_raw) {
  if (params.road_filter.enabled) return {x[kZrf], x[kDzrf]};
  return {road_raw.z_r_m, road_raw.dz_r_mps};
}

PlantCoefficients::PlantCoefficients(const PlantParams& p)
    : params(p),
      inv_m_s(1.0 / p.vehicle.m_s_kg),
      inv_m_u(1.0 / p.vehicle.m_u_kg),
      inv_tau(1.0 / p.actuator.tau_s),
      inv_A_p(1.0 / p.actuator.A_p_m2),
      alpha_A_p2(p.actuator.alpha_npm5 * p.actuator.A_p_m2 * p.actuator.A_p_m2),
      gamma_A_p(p.actuator.gamma * p.actuator.A_p_m2),
      force_limit(p.actuator.force_limit_n()),
      filter_w(2.0 * std::numbers::pi * p.road_filter.cutoff_hz),
      filter_w2(filter_w * filter_w) {}

PlantVector plant_derivative(const PlantCoefficients& c, const PlantVector& x, double i_sv_m,
                             const road::RoadPoint& road_raw, double x_v_anchor) {
  const PlantParams& params = c.params;
  const VehicleParams& v = params.vehicle;
  const ActuatorParams& a = params.actuator;
  PlantVector dx = PlantVector::Zero();

  // Road filter (critically damped second order), driven by the raw road.
  if (params.road_filter.enabled) {
    dx[kZrf] = x[kDzrf];
    dx[kDzrf] = c.filter_w2 * (road_raw.z_r_m - x[kZrf]) - 2.0 * c.filter_w * x[kDzrf];
  }
  const EffectiveRoad road = effective_road(params, x, road_raw);

  const double f_a = params.actuator_active ? x[kFa] : 0.0;
  const double susp_vel = x[kDzs] - x[kDzu];

  if (!params.hold_mechanics) {
    const double f_susp = v.b_s_nspm * susp_vel + v.k_s_npm * (x[kZs] - x[kZu]);
    const double f_tyre = v.b_t_nspm * (road.dz_r_mps - x[kDzu]) + v.k_t_npm * (road.z_r_m - x[kZu]);
    dx[kZs] = x[kDzs];
    dx[kDzs] = (-f_susp + f_a) * c.inv_m_s;                 // (1)
    dx[kZu] = x[kDzu];
    dx[kDzu] = (f_susp - f_a + f_tyre) * c.inv_m_u;         // (2)
  }

  // Servo valve (3), with the command clipped to the stroke and end stops.
  const double i_sv = std::clamp(i_sv_m, -a.spool_stroke_m, a.spool_stroke_m);
  dx[kXsp] = stop_at_limits(x[kXsp], (i_sv - x[kXsp]) * c.inv_tau, a.spool_stroke_m);

  // Actuator (4): the opening past the play sets flow and its direction.
  if (params.actuator_active) {
    const double x_v = valve_opening_m(a, x_v_anchor, x[kXsp]);
    const double pressure_margin_pa = std::max(0.0, a.P_s_pa - sgn(x_v) * f_a * c.inv_A_p);
    const double df_a = -c.alpha_A_p2 * susp_vel - a.beta_per_s * f_a +
                        c.gamma_A_p * x_v * std::sqrt(pressure_margin_pa);
    dx[kFa] = stop_at_limits(f_a, df_a, c.force_limit);
  }
  return dx;
}

PlantVector plant_derivative(const PlantParams& params, const PlantVector& x, double i_sv_m,
                             const road::RoadPoint& road_raw, double x_v_anchor) {
  return plant_derivative(PlantCoefficients(params), x, i_sv_m, road_raw, x_v_anchor);
}

QuarterCarPlant::QuarterCarPlant(const PlantParams& params, const road::Road& road)
    : params_(params), coeff_((throw_if_any(params.validate(), "plant parameters"), params)), road_(&road) {
  reset();
}

void QuarterCarPlant::reset(double t0_s) {
  x_.setZero();
  x_v_ = 0.0;
  t_s_ = t0_s;
  i_sv_applied_m_ = 0.0;
  if (params_.road_filter.enabled) {
    // Start the filter on the road, at rest, so a road that starts away from 0 has no transient.
    x_[kZrf] = road_->sample(t0_s).z_r_m;
  }
}

void QuarterCarPlant::set_state(const PlantVector& x, double t_s) {
  x_ = x;
  t_s_ = t_s;
  x_v_ = x_[kXsp];
  project_onto_limits();
}

int QuarterCarPlant::substeps_for(double dt_s) const {
  return std::max(1, static_cast<int>(std::ceil(dt_s / params_.integrator.max_step_s - 1e-9)));
}

void QuarterCarPlant::project_onto_limits() {
  const ActuatorParams& a = params_.actuator;
  x_[kXsp] = std::clamp(x_[kXsp], -a.spool_stroke_m, a.spool_stroke_m);
  if (params_.actuator_active) {
    x_[kFa] = std::clamp(x_[kFa], -a.force_limit_n(), a.force_limit_n());
  } else {
    x_[kFa] = 0.0;
  }
  x_v_ = valve_opening_m(a, x_v_, x_[kXsp]);
}

void QuarterCarPlant::advance(double i_sv_m, double dt_s) { advance_to(i_sv_m, t_s_ + dt_s); }

void QuarterCarPlant::advance_to(double i_sv_m, double t_end_s) {
  const double dt_s = t_end_s - t_s_;
  i_sv_applied_m_ = i_sv_m;
  const int n = substeps_for(dt_s);
  const double h = dt_s / n;
  const double t_begin = t_s_;
  road::RoadPoint r0 = road_->sample(t_s_);
  for (int k = 0; k < n; ++k) {
    // Time from the step's start, not accumulated, so lockstep and sim agree bit for bit.
    const double t0 = t_begin + h * k;
    const double t1 = (k + 1 == n) ? t_end_s : t_begin + h * (k + 1);
    const road::RoadPoint rm = road_->sample(t0 + 0.5 * h);
    const road::RoadPoint r1 = road_->sample(t1);
    const PlantVector k1 = plant_derivative(coeff_, x_, i_sv_m, r0, x_v_);
    const PlantVector k2 = plant_derivative(coeff_, x_ + (0.5 * h) * k1, i_sv_m, rm, x_v_);
    const PlantVector k3 = plant_derivative(coeff_, x_ + (0.5 * h) * k2, i_sv_m, rm, x_v_);
    const PlantVector k4 = plant_derivative(coeff_, x_ + h * k3, i_sv_m, r1, x_v_);
    x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    project_onto_limits();
    r0 = r1;
  }
  t_s_ = t_end_s;
}

PlantTruth QuarterCarPlant::truth() const {
  const road::RoadPoint raw = road_->sample(t_s_);
  const PlantVector dx = plant_derivative(coeff_, x_, i_sv_applied_m_, raw, x_v_);
  const EffectiveRoad road = effective_road(params_, x_, raw);
  const VehicleParams& v = params_.vehicle;
  PlantTruth out;
  out.t_s = t_s_;
  out.z_r_m = road.z_r_m;
  out.dz_r_mps = road.dz_r_mps;
  out.z_s_m = x_[kZs];
  out.dz_s_mps = x_[kDzs];
  out.ddz_s_mps2 = dx[kDzs];
  out.z_u_m = x_[kZu];
  out.dz_u_mps = x_[kDzu];
  out.ddz_u_mps2 = dx[kDzu];
  out.f_a_n = params_.actuator_active ? x_[kFa] : 0.0;
  out.x_sp_m = x_[kXsp];
  out.x_v_m = x_v_;
  out.i_sv_applied_m = i_sv_applied_m_;
  out.tyre_load_n = v.b_t_nspm * (road.dz_r_mps - x_[kDzu]) + v.k_t_npm * (road.z_r_m - x_[kZu]);
  return out;
}

}  // namespace hil::model
