#include "hil/model/plant_params.h"

#include <cmath>

namespace hil::model {
namespace {
bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

Problems VehicleParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, finite_positive(m_s_kg), prefix + ".m_s", m_s_kg, "sprung mass must be finite and > 0 kg");
  require(p, finite_nonnegative(b_s_nspm), prefix + ".b_s", b_s_nspm, "damping must be finite and >= 0 N·s/m");
  require(p, finite_positive(k_s_npm), prefix + ".k_s", k_s_npm, "stiffness must be finite and > 0 N/m");
  require(p, finite_positive(m_u_kg), prefix + ".m_u", m_u_kg, "unsprung mass must be finite and > 0 kg");
  require(p, finite_nonnegative(b_t_nspm), prefix + ".b_t", b_t_nspm, "tyre damping must be finite and >= 0 N·s/m");
  require(p, finite_positive(k_t_npm), prefix + ".k_t", k_t_npm, "tyre stiffness must be finite and > 0 N/m");
  require(p, finite_positive(g_mps2), prefix + ".g", g_mps2, "gravity must be finite and > 0 m/s²");
  return p;
}

Problems ActuatorParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, finite_nonnegative(beta_per_s), prefix + ".beta", beta_per_s, "must be finite and >= 0 1/s");
  require(p, finite_positive(A_p_m2), prefix + ".A_p", A_p_m2, "piston area must be finite and > 0 m²");
  require(p, finite_positive(tau_s), prefix + ".tau", tau_s, "valve time constant must be finite and > 0 s");
  require(p, finite_positive(alpha_npm5), prefix + ".alpha", alpha_npm5, "must be finite and > 0 N/m⁵");
  require(p, finite_positive(P_s_pa), prefix + ".P_s", P_s_pa, "supply pressure must be finite and > 0 Pa");
  require(p, finite_positive(gamma), prefix + ".gamma", gamma, "must be finite and > 0");
  require(p, finite_positive(spool_stroke_m), prefix + ".spool_stroke", spool_stroke_m,
          "spool stroke must be finite and > 0 m");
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
  require(p, finite_positive(max_step_s) && max_step_s <= 1e-2, prefix + ".plant_step", max_step_s,
          "plant step must be in (0, 0.01] s");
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
