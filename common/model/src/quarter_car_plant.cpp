#include "hil/model/quarter_car_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hil/model/play_operator.h"

namespace hil::model {

double valve_opening_m(const ActuatorParams& actuator, double x_v_anchor, double x_sp_m) {
  return play_output(x_v_anchor, x_sp_m, actuator.play_half_width_m());
}

EffectiveRoad effective_road(const PlantParams& params, const PlantVector& x, const road::RoadPoint& road_raw) {
  if (params.road_filter.enabled) return {x[kZrf], x[kDzrf]};
  return {road_raw.z_r_m, road_raw.dz_r_mps};
}

PlantCoefficients::PlantCoefficients(const PlantParams& p)
    : params(p),
      actuator_active(p.actuator_active),
      hold_mechanics(p.hold_mechanics),
      filter_enabled(p.road_filter.enabled),
      b_s(p.vehicle.b_s_nspm),
      k_s(p.vehicle.k_s_npm),
      b_t(p.vehicle.b_t_nspm),
      k_t(p.vehicle.k_t_npm),
      inv_m_s(1.0 / p.vehicle.m_s_kg),
      inv_m_u(1.0 / p.vehicle.m_u_kg),
      inv_tau(1.0 / p.actuator.tau_s),
      beta(p.actuator.beta_per_s),
      alpha_A_p2(p.actuator.alpha_npm5 * p.actuator.A_p_m2 * p.actuator.A_p_m2),
      gamma_sqrt_A_p(p.actuator.gamma * std::sqrt(p.actuator.A_p_m2)),
      force_limit(p.actuator.force_limit_n()),
      stroke(p.actuator.spool_stroke_m),
      play_half_width(p.actuator.play_half_width_m()),
      filter_w(2.0 * std::numbers::pi * p.road_filter.cutoff_hz),
      filter_w2(filter_w * filter_w),
      two_filter_w(2.0 * filter_w) {}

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
  road_now_ = road_->sample(t0_s);
  if (params_.road_filter.enabled) {
    // Start the filter on the road, at rest, so a road that starts away from 0 has no transient.
    x_[kZrf] = road_now_.z_r_m;
  }
}

void QuarterCarPlant::set_state(const PlantVector& x, double t_s) {
  x_ = x;
  t_s_ = t_s;
  road_now_ = road_->sample(t_s);
  x_v_ = x_[kXsp];
  project_onto_limits();
}

int QuarterCarPlant::substeps_for(double dt_s) const {
  return std::max(1, static_cast<int>(std::ceil(dt_s / params_.integrator.max_step_s - 1e-9)));
}

void QuarterCarPlant::project_onto_limits() {
  detail::PlantScalars x = detail::PlantScalars::from(x_);
  detail::with_layout(coeff_, [&](auto layout) { detail::project_onto_limits<decltype(layout)>(coeff_, x, x_v_); });
  x_ = x.to_vector();
}

void QuarterCarPlant::advance(double i_sv_m, double dt_s) { advance_to(i_sv_m, t_s_ + dt_s); }

void QuarterCarPlant::advance_to(double i_sv_m, double t_end_s) {
  i_sv_applied_m_ = i_sv_m;
  // Eq. (3)'s command clipped to the stroke once: it is held over the whole advance.
  const double i_sv = std::clamp(i_sv_m, -coeff_.stroke, coeff_.stroke);
  const int n = substeps_for(t_end_s - t_s_);
  detail::with_layout(coeff_, [&](auto layout) { integrate<decltype(layout)>(i_sv, t_end_s, n); });
}

template <class Layout>
void QuarterCarPlant::integrate(double i_sv, double t_end_s, int n) {
  const road::SubstepGrid grid{t_s_, t_end_s, n};
  const detail::SubstepLength len(grid.h_s);
  // Locals, so the compiler need not assume the state's stores alias the coefficients.
  const PlantCoefficients& c = coeff_;
  detail::PlantScalars x = detail::PlantScalars::from(x_);
  double x_v = x_v_;
  road::RoadPoint r0 = road_now_;
  // The road for a chunk of sub-steps in one call (times from the grid, never
  // accumulated, so lockstep and sim agree bit for bit).
  road::RoadPoint* const mid = road_mid_.data();
  road::RoadPoint* const end = road_end_.data();
  for (int k = 0; k < n; ++k) {
    const int j = k % kRoadChunk;
    if (j == 0) road_->sample_substeps(grid, k, std::min(kRoadChunk, n - k), mid, end);
    detail::rk4_substep<Layout>(c, x, x_v, i_sv, r0, mid[j], end[j], len);
    detail::project_onto_limits<Layout>(c, x, x_v);
    r0 = end[j];
  }
  x_ = x.to_vector();
  x_v_ = x_v;
  t_s_ = t_end_s;
  road_now_ = r0;
}

PlantTruth QuarterCarPlant::truth() const {
  const road::RoadPoint& raw = road_now_;
  // The accelerations: eq. (1)-(2)'s rates, without eq. (4)'s root (ḟ_a is not reported).
  const double i_sv_clipped_m = std::clamp(i_sv_applied_m_, -coeff_.stroke, coeff_.stroke);
  const detail::PlantScalars dx = detail::with_layout(coeff_, [&](auto layout) {
    return detail::rates_but_actuator<decltype(layout)>(coeff_, detail::PlantScalars::from(x_), i_sv_clipped_m, raw);
  });
  const EffectiveRoad road = effective_road(params_, x_, raw);
  const VehicleParams& v = params_.vehicle;
  PlantTruth out;
  out.t_s = t_s_;
  out.z_r_m = road.z_r_m;
  out.dz_r_mps = road.dz_r_mps;
  out.z_s_m = x_[kZs];
  out.dz_s_mps = x_[kDzs];
  out.ddz_s_mps2 = dx.dz_s;
  out.z_u_m = x_[kZu];
  out.dz_u_mps = x_[kDzu];
  out.ddz_u_mps2 = dx.dz_u;
  out.f_a_n = params_.actuator_active ? x_[kFa] : 0.0;
  out.x_sp_m = x_[kXsp];
  out.x_v_m = x_v_;
  out.i_sv_applied_m = i_sv_applied_m_;
  out.tyre_load_n = v.b_t_nspm * (road.dz_r_mps - x_[kDzu]) + v.k_t_npm * (road.z_r_m - x_[kZu]);
  return out;
}

}  // namespace hil::model
