#pragma once
/// @file controller_model.h
/// The pieces of the plant model the controllers evaluate on their own copy of
/// the parameters (never the plant's): the wheel acceleration of eq. (7)
/// corrected, the actuator force rate of eq. (4)/(9) and the valve factor g of
/// eq. (10). Pure functions: no state, no allocation, no throw; NaN-free for
/// any finite input.

#include <algorithm>

#include "hil/model/plant_params.h"

namespace hil::control {

/// sgn(v) ∈ {−1, 0, 1}.
constexpr double sgn(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

/// sat(v) = clamp(v, −1, 1), the boundary-layer replacement of sign().
constexpr double sat(double v) { return std::clamp(v, -1.0, 1.0); }

/// Dead zone: v − width·sgn(v) for |v| > width, else 0. width >= 0.
constexpr double dead_zone(double v, double width) {
  if (v > width) return v - width;
  if (v < -width) return v + width;
  return 0.0;
}

/// Modelled wheel acceleration, eq. (7) with its sign slips corrected and the
/// unknown road term f_dis taken as 0 [m/s²]:
///   z̈_u ≈ (b_s ż_s + k_s z_s − (b_s+b_t) ż_u − (k_s+k_t) z_u − f_a)/m_u
double wheel_accel_model(const model::VehicleParams& v, double z_s_m, double dz_s_mps, double z_u_m,
                         double dz_u_mps, double f_a_n);

/// Pressure drop across the metering edge that x_v opens, P_s − σ f_a/A_p
/// [Pa], clamped at 0 (no flow against a pressure the supply cannot overcome).
/// σ = sgn(x_v) ∈ {−1, 0, 1}.
double valve_pressure_drop_pa(const model::ActuatorParams& a, double sigma, double f_a_n);

/// Actuator force rate, eq. (4) with x_v = B(x_sp) (docs/model.md §1) [N/s]:
///   ḟ_a = −α A_p² (ż_s − ż_u) − β f_a + γ A_p x_v sqrt(max(0, P_s − sgn(x_v) f_a/A_p))
/// and, as in the plant, a rate that would push |f_a| beyond P_s A_p (relief)
/// is cut to 0. `susp_vel_mps` = ż_s − ż_u. Equals the plant's
/// plant_derivative()[kFa] for the same parameters (tested).
double actuator_force_rate(const model::ActuatorParams& a, double f_a_n, double x_v_m, double susp_vel_mps);

}  // namespace hil::control
