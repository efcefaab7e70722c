#include "hil/model/plant_params.h"

#include <cmath>

namespace hil::model {
namespace {
bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
bool in_open_lo(double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; }
}  // namespace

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
  for (auto& q : road_filter.validate()) p.push_back(std::move(q));
  for (auto& q : integrator.validate()) p.push_back(std::move(q));
  return p;
}

}  // namespace hil::model
