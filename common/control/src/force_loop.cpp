#include "hil/control/force_loop.h"

#include <algorithm>
#include <cmath>

#include "hil/control/controller_model.h"
#include "hil/control/gains.h"

namespace hil::control {
namespace {

bool finite_state(const PlantState& s) {
  return std::isfinite(s.z_s_m) && std::isfinite(s.dz_s_mps) && std::isfinite(s.ddz_s_mps2) &&
         std::isfinite(s.z_u_m) && std::isfinite(s.dz_u_mps) && std::isfinite(s.ddz_u_mps2) &&
         std::isfinite(s.f_a_n);
}

}  // namespace

ForceLoop::ForceLoop(const ForceLoopParams& params)
    : params_(params),
      force_limit_n_(params.anti_windup.force_limit_margin * params.actuator.force_limit_n()),
      reference_((throw_if_any(params.validate(), "force loop parameters"), params.reference), params.period_s) {}

void ForceLoop::reset(double f_d0_n) noexcept {
  f_d_n_ = std::isfinite(f_d0_n) ? std::clamp(f_d0_n, -force_limit_n_, force_limit_n_) : 0.0;
  last_s_ = 0.0;
  last_saturated_ = false;
  reference_.reset();
}

double ForceLoop::eta(const Gains& gains) const noexcept {
  double eta = gains.eps_force;
  if (params_.wheel_accel_source == WheelAccelSource::model) {
    // The unknown road term enters ṡ as (λ3 b_s/m_s) f_dis.
    eta += std::abs(gains.lambda3 * params_.vehicle.b_s_nspm / params_.vehicle.m_s_kg) * params_.f_dis_bound_mps2;
  }
  return eta;
}

ForceDemand ForceLoop::hold(const PlantState& state) noexcept {
  ++holds_;
  ForceDemand out;
  out.stamp = state.stamp;
  out.f_d_n = f_d_n_;
  out.df_d_nps = 0.0;
  out.ddf_d_nps2 = 0.0;
  out.s = last_s_;
  out.saturated = last_saturated_;
  return out;
}

ForceDemand ForceLoop::update(const PlantState& state, const Gains& gains) noexcept {
  if (!state.valid || !finite_state(state) || !check_gains(gains).ok()) return hold(state);

  const model::VehicleParams& v = params_.vehicle;
  const double m_s = v.m_s_kg, b_s = v.b_s_nspm, k_s = v.k_s_npm;
  const double m_u = v.m_u_kg, b_t = v.b_t_nspm, k_t = v.k_t_npm;
  const double l1 = gains.lambda1, l2 = gains.lambda2, l3 = gains.lambda3;
  const double phi = gains.phi_force;

  const double x1 = state.z_s_m, x2 = state.dz_s_mps, x3 = state.ddz_s_mps2;
  const double z_u = state.z_u_m, v_u = state.dz_u_mps;
  const double a_u = params_.wheel_accel_source == WheelAccelSource::measured
                         ? state.ddz_u_mps2
                         : wheel_accel_model(v, x1, x2, z_u, v_u, state.f_a_n);

  // The reference height and its derivatives (all 0 in paper mode).
  const ReferenceSample r = reference_.sample(z_u, v_u, a_u);

  // Surface (15) and the known part of its derivative: ṡ = K + c ḟ_d, c = λ3/m_s.
  const double s = l1 * (x1 - r.r) + l2 * (x2 - r.dr) + l3 * (x3 - r.ddr);
  const double c = l3 / m_s;
  const double K = l1 * x2 + l2 * x3 + c * (-b_s * x3 + b_s * a_u - k_s * x2 + k_s * v_u) -
                   (l1 * r.dr + l2 * r.ddr + l3 * r.d3r);
  const double eta_v = eta(gains);
  const double sat_s = sat(s / phi);

  // Pieces of K̇ = K̇0 + b ḟ_d along the model (18) and (2)' with ḟ_a = ḟ_d:
  //   ẋ3 = ẋ3_0 + ḟ_d/m_s,  z⃛_u = j_u0 − ḟ_d/m_u.
  const double dx3_0 = (-b_s * (x3 - a_u) - k_s * (x2 - v_u)) / m_s;
  const double j_u0 = (b_s * x3 + k_s * x2 - (b_s + b_t) * a_u - (k_s + k_t) * v_u) / m_u;
  const double dK0 = l1 * x3 + l2 * dx3_0 + c * (-b_s * dx3_0 + b_s * j_u0 - k_s * x3 + k_s * a_u) -
                     (l1 * r.ddr + l2 * r.d3r + l3 * r.d4r);
  const double b = (l2 - c * b_s) / m_s - c * b_s / m_u;

  // Law (24), sign restored: c ḟ_d = −(K + η sat(s/φ)) gives ṡ(t_k) = −η sat.
  // Midpoint correction: over the period the ramp f_d[k] + (t − t_k) ḟ_d moves
  // the state and K with it; asking K + (T/2) K̇ + c ḟ_d = −η sat makes the MEAN
  // slope of s over the period −η sat, to O(T²) instead of O(T).
  const double T = params_.period_s;
  double num = K + eta_v * sat_s;
  double den = c;
  if (params_.midpoint_correction) {
    num += 0.5 * T * dK0;
    // (T/2)|b| < c/2 for any valid vehicle and T <= 0.1 s unless b_s/m_s + b_s/m_u
    // exceeds 10 1/s; the floor keeps the law's sign in that case too.
    den = std::max(c + 0.5 * T * b, 0.5 * c);
  }
  const double df_law = -num / den;

  // Anti-windup 2: bleed toward the measured force when the actuator cannot follow.
  const AntiWindupParams& aw = params_.anti_windup;
  const double bleed =
      aw.back_calculation ? dead_zone(state.f_a_n - f_d_n_, aw.back_calc_threshold_n) / aw.back_calc_time_s : 0.0;
  double df = df_law + bleed;

  // Anti-windup 1: clamp, integration stopped in the saturating direction. The
  // published rate is the one f_d really moves with over this period.
  const double f_next = f_d_n_ + T * df;
  bool saturated = false;
  if (f_next > force_limit_n_) {
    df = (force_limit_n_ - f_d_n_) / T;
    saturated = true;
  } else if (f_next < -force_limit_n_) {
    df = (-force_limit_n_ - f_d_n_) / T;
    saturated = true;
  }

  // f̈_d: analytic derivative of the law along the closed-loop model (see header).
  double ddf = 0.0;
  if (!saturated) {
    const double dK = dK0 + b * df;
    const double ds = K + c * df;  // = −η sat(s/φ) when no bleed acts (−(T/2)K̇ with the correction)
    const double dsat = std::abs(s) < phi ? ds / phi : 0.0;
    double num_rate = dK + eta_v * dsat;
    if (params_.midpoint_correction) {
      // d/dt of the correction (T/2) K̇0, along the same model (no f̈_d in it).
      const double dx3 = dx3_0 + df / m_s;
      const double j_u = j_u0 - df / m_u;
      const double d_dx3_0 = (-b_s * (dx3 - j_u) - k_s * (x3 - a_u)) / m_s;
      const double d_j_u0 = (b_s * dx3 + k_s * x3 - (b_s + b_t) * j_u - (k_s + k_t) * a_u) / m_u;
      const double ddK0 = l1 * dx3 + l2 * d_dx3_0 + c * (-b_s * d_dx3_0 + b_s * d_j_u0 - k_s * dx3 + k_s * j_u) -
                          (l1 * r.d3r + l2 * r.d4r + l3 * reference_.fifth_derivative(r, j_u));
      num_rate += 0.5 * T * ddK0;
    }
    ddf = -num_rate / den;
  }

  if (!std::isfinite(df) || !std::isfinite(ddf) || !std::isfinite(s)) return hold(state);

  ForceDemand out;
  out.stamp = state.stamp;
  out.f_d_n = f_d_n_;
  out.df_d_nps = df;
  out.ddf_d_nps2 = ddf;
  out.s = s;
  out.saturated = saturated;

  f_d_n_ = std::clamp(f_d_n_ + T * df, -force_limit_n_, force_limit_n_);
  reference_.advance(z_u);
  last_s_ = s;
  last_saturated_ = saturated;
  return out;
}

}  // namespace hil::control
