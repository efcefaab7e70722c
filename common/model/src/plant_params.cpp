#include "hil/model/plant_params.h"

#include <algorithm>
#include <cmath>

namespace hil::model {
namespace {
bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
bool in_open_lo(double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; }
}  // namespace

double valve_stroke_for_rating_m(const ValveRating& r, double gamma, double alpha_npm5) {
  const double flow_m3ps = r.rated_flow_lpm / 60000.0;
  return flow_m3ps / ((gamma / alpha_npm5) * std::sqrt(r.rated_drop_bar * 1e5));
}

double ActuatorParams::full_stroke_flow_m3ps(double drop_pa) const {
  return orifice_coefficient() * spool_stroke_m * std::sqrt(std::max(0.0, drop_pa));
}

double ActuatorParams::rated_flow_lpm(double drop_bar) const { return full_stroke_flow_m3ps(drop_bar * 1e5) * 60000.0; }

double ActuatorParams::no_load_piston_speed_mps() const { return full_stroke_flow_m3ps(P_s_pa) / A_p_m2; }

Problems VehicleParams::validate(const std::string& prefix) const {
  // Sane physical ranges (a passenger car is well inside; a bench rig too):
  // far outside them a value is a typo, and the plant would diverge or
  // overflow instead of saying which key is wrong.
  Problems p;
  require(p, in(m_s_kg, kMinMassKg, kMaxMassKg), prefix + ".m_s", m_s_kg, "sprung mass must be in [1e-3, 1e5] kg");
  require(p, in(b_s_nspm, 0.0, kMaxDampingNspm), prefix + ".b_s", b_s_nspm, "damping must be in [0, 1e7] N·s/m");
  require(p, in_open_lo(k_s_npm, 0.0, kMaxSuspensionStiffnessNpm), prefix + ".k_s", k_s_npm,
          "stiffness must be in (0, 1e8] N/m");
  require(p, in(m_u_kg, kMinMassKg, kMaxMassKg), prefix + ".m_u", m_u_kg, "unsprung mass must be in [1e-3, 1e5] kg");
  require(p, in(b_t_nspm, 0.0, kMaxDampingNspm), prefix + ".b_t", b_t_nspm,
          "tyre damping must be in [0, 1e7] N·s/m");
  require(p, in_open_lo(k_t_npm, 0.0, kMaxTyreStiffnessNpm), prefix + ".k_t", k_t_npm,
          "tyre stiffness must be in (0, 1e9] N/m");
  require(p, in_open_lo(g_mps2, 0.0, 100.0), prefix + ".g", g_mps2, "gravity must be in (0, 100] m/s²");
  return p;
}

Problems ActuatorParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, in(beta_per_s, 0.0, 1e4), prefix + ".beta", beta_per_s, "must be in [0, 1e4] 1/s");
  require(p, in(A_p_m2, 1e-8, 1.0), prefix + ".A_p", A_p_m2, "piston area must be in [1e-8, 1] m²");
  require(p, in(tau_s, 1e-6, 10.0), prefix + ".tau", tau_s, "valve time constant must be in [1e-6, 10] s");
  require(p, in_open_lo(alpha_npm5, 0.0, 1e16), prefix + ".alpha", alpha_npm5, "must be in (0, 1e16] N/m⁵");
  require(p, in_open_lo(P_s_pa, 0.0, 1e9), prefix + ".P_s", P_s_pa, "supply pressure must be in (0, 1e9] Pa");
  require(p, in_open_lo(gamma, 0.0, 1e12), prefix + ".gamma", gamma, "must be in (0, 1e12]");
  require(p, in_open_lo(spool_stroke_m, 0.0, 0.1), prefix + ".spool_stroke", spool_stroke_m,
          "spool stroke must be in (0, 0.1] m");
  require(p, finite_nonnegative(backlash_half_width_m), prefix + ".backlash_half_width", backlash_half_width_m,
          "play half-width must be finite and >= 0 m");
  require(p, !(backlash_half_width_m >= spool_stroke_m), prefix + ".backlash_half_width", backlash_half_width_m,
          "play half-width must be smaller than the spool stroke, or the valve never opens");
  return p;
}

double BypassParams::flow_coefficient() const { return rated_flow_lpm / 60000.0 / std::sqrt(rated_drop_bar * 1e5); }

double bypass_flow_m3ps(const BypassParams& b, double opening, double load_pressure_pa) {
  if (!b.enabled) return 0.0;
  const double p_tr = b.transition_bar * 1e5;
  return b.flow_coefficient() * opening * load_pressure_pa / std::sqrt(std::max(std::abs(load_pressure_pa), p_tr));
}

double blow_off_flow_m3ps(const BypassParams& b, const ActuatorParams& a, double load_pressure_pa) {
  if (!b.enabled || !b.blow_off) return 0.0;
  const double p_c = b.crack_ratio * a.P_s_pa;
  const double k_r = a.full_stroke_flow_m3ps(a.P_s_pa) / (a.P_s_pa - p_c);
  return std::copysign(k_r * std::max(0.0, std::abs(load_pressure_pa) - p_c), load_pressure_pa);
}

Problems BypassParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, finite_positive(rated_flow_lpm) && rated_flow_lpm <= 10000.0, prefix + ".rated_flow_lpm", rated_flow_lpm,
          "must be in (0, 10000] L/min");
  require(p, finite_positive(rated_drop_bar) && rated_drop_bar <= 1000.0, prefix + ".rated_drop_bar", rated_drop_bar,
          "must be in (0, 1000] bar");
  require(p, finite_positive(transition_bar) && transition_bar <= 100.0, prefix + ".transition_bar", transition_bar,
          "must be in (0, 100] bar");
  require(p, finite_positive(time_constant_s) && time_constant_s >= 1e-4 && time_constant_s <= 10.0,
          prefix + ".time_constant_s", time_constant_s, "must be in [1e-4, 10] s");
  require(p, finite_nonnegative(seat_opening) && seat_opening <= 0.1, prefix + ".seat_opening", seat_opening,
          "must be in [0, 0.1]");
  require(p, std::isfinite(crack_ratio) && crack_ratio > 0.0 && crack_ratio < 1.0, prefix + ".crack_ratio",
          crack_ratio, "crack pressure must be a fraction of P_s in (0, 1)");
  return p;
}

Problems RoadFilterParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, finite_positive(cutoff_hz), prefix + ".cutoff_hz", cutoff_hz, "must be finite and > 0 Hz");
  return p;
}

Problems IntegratorParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, std::isfinite(max_step_s) && max_step_s >= kMinStepS && max_step_s <= 1e-2, prefix + ".plant_step",
          max_step_s, "plant step must be in [1e-7, 0.01] s");
  return p;
}

Problems PlantParams::validate() const {
  Problems p = vehicle.validate();
  for (auto& q : actuator.validate()) p.push_back(std::move(q));
  for (auto& q : bypass.validate()) p.push_back(std::move(q));
  for (auto& q : road_filter.validate()) p.push_back(std::move(q));
  for (auto& q : integrator.validate()) p.push_back(std::move(q));
  return p;
}

}  // namespace hil::model
