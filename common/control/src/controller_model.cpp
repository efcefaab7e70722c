#include "hil/control/controller_model.h"

#include <cmath>

namespace hil::control {

double wheel_accel_model(const model::VehicleParams& v, double z_s_m, double dz_s_mps, double z_u_m,
                         double dz_u_mps, double f_a_n) {
  return (v.b_s_nspm * dz_s_mps + v.k_s_npm * z_s_m - (v.b_s_nspm + v.b_t_nspm) * dz_u_mps -
          (v.k_s_npm + v.k_t_npm) * z_u_m - f_a_n) /
         v.m_u_kg;
}

double valve_pressure_drop_pa(const model::ActuatorParams& a, double sigma, double f_a_n) {
  // (P_s A_p − σ f_a)/A_p, as the plant forms it: near the relief limit the
  // difference of two forces is exact, where P_s − σ f_a/A_p would cancel.
  return std::max(0.0, (a.force_limit_n() - sigma * f_a_n) / a.A_p_m2);
}

double actuator_force_rate(const model::ActuatorParams& a, double f_a_n, double x_v_m, double susp_vel_mps) {
  const double g = std::sqrt(valve_pressure_drop_pa(a, sgn(x_v_m), f_a_n));
  const double rate = -a.alpha_npm5 * a.A_p_m2 * a.A_p_m2 * susp_vel_mps - a.beta_per_s * f_a_n +
                      a.gamma * a.A_p_m2 * x_v_m * g;
  // Relief: the force cannot be pushed beyond P_s A_p (the plant does the same).
  const double limit = a.force_limit_n();
  if (f_a_n >= limit && rate > 0.0) return 0.0;
  if (f_a_n <= -limit && rate < 0.0) return 0.0;
  return rate;
}

}  // namespace hil::control
