#include "hil/control/valve_loop.h"

#include <algorithm>
#include <cmath>

#include "hil/control/controller_model.h"
#include "hil/control/gains.h"
#include "hil/model/play_operator.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace hil::control {
namespace {

bool finite_inputs(const PlantState& s, const ForceDemand& d) {
  return std::isfinite(s.dz_s_mps) && std::isfinite(s.ddz_s_mps2) && std::isfinite(s.dz_u_mps) &&
         std::isfinite(s.ddz_u_mps2) && std::isfinite(s.z_s_m) && std::isfinite(s.z_u_m) &&
         std::isfinite(s.f_a_n) && std::isfinite(s.x_sp_m) && std::isfinite(d.f_d_n) && std::isfinite(d.df_d_nps) &&
         std::isfinite(d.ddf_d_nps2);
}

/// z̈_u as the valve loop sees it.
double wheel_accel(const ValveLoopParams& p, const PlantState& s) {
  return p.wheel_accel_source == WheelAccelSource::measured
             ? s.ddz_u_mps2
             : wheel_accel_model(p.vehicle, s.z_s_m, s.dz_s_mps, s.z_u_m, s.dz_u_mps, s.f_a_n);
}

ValveCommand held(ValveCommand last, const PlantState& state) {
  last.stamp = state.stamp;
  return last;
}

}  // namespace

// ---------------------------------------------------------------------------
// Dynamic SMC (eq. 26-34)

ValveLoop::ValveLoop(const ValveLoopParams& params)
    : params_(params),
      blend_((throw_if_any(params.validate(), "valve loop parameters"), params.blend), params.actuator,
             params.period_s),
      blend_on_(params.blend.enabled && params.bypass.enabled) {
  g_floor_ = params_.g_floor();
  const double T = params_.period_s;
  // c = 1 − e^{−T/τ}: spool travel per period = c (i_sv − x_sp). expm1 keeps it
  // accurate for T ≪ τ.
  spool_step_nominal_ = -std::expm1(-T / params_.actuator.tau_s);
  spool_forget_ = params_.spool_adaptation_memory_s > 0.0 ? std::exp(-T / params_.spool_adaptation_memory_s) : 0.0;
  build_prediction();
  reset();
}

void ValveLoop::build_prediction() {
  // State X = [z_s, ż_s, z_u, ż_u, f_a, Φ, d_s, d_u], input w = Φ̇, over one period:
  //   m_s z̈_s = −b_s(ż_s−ż_u) − k_s(z_s−z_u) + f_a + m_s d_s            (1)
  //   m_u z̈_u =  b_s(ż_s−ż_u) + k_s(z_s−z_u) − f_a − b_t ż_u − k_t z_u + m_u d_u   (2)
  // i.e. the road (m_u d_u = b_t ż_r + k_t z_r with the measured z̈_u) is held at its
  // present height over the period; its rate is left to the disturbance estimate.
  //   ḟ_a     = −α A_p² (ż_s − ż_u) − β f_a + γ A_p Φ                     (4), Φ = x_v g
  //   Φ̇ = w,  ḋ_s = ḋ_u = 0 (road and model error held over the period)
  // predict_mechanics = false: z̈_s = d_s, z̈_u = d_u (accelerations frozen).
  const model::VehicleParams& v = params_.vehicle;
  const model::ActuatorParams& a = params_.actuator;
  const double aA2 = a.alpha_npm5 * a.A_p_m2 * a.A_p_m2;
  Eigen::Matrix<double, 9, 9> M = Eigen::Matrix<double, 9, 9>::Zero();
  M(0, 1) = 1.0;
  M(2, 3) = 1.0;
  M(1, 6) = 1.0;
  M(3, 7) = 1.0;
  if (params_.predict_mechanics) {
    M(1, 0) = -v.k_s_npm / v.m_s_kg;
    M(1, 1) = -v.b_s_nspm / v.m_s_kg;
    M(1, 2) = v.k_s_npm / v.m_s_kg;
    M(1, 3) = v.b_s_nspm / v.m_s_kg;
    M(1, 4) = 1.0 / v.m_s_kg;
    M(3, 0) = v.k_s_npm / v.m_u_kg;
    M(3, 1) = v.b_s_nspm / v.m_u_kg;
    M(3, 2) = -(v.k_s_npm + v.k_t_npm) / v.m_u_kg;
    M(3, 3) = -(v.b_s_nspm + v.b_t_nspm) / v.m_u_kg;
    M(3, 4) = -1.0 / v.m_u_kg;
  }
  M(4, 1) = -aA2;
  M(4, 3) = aA2;
  M(4, 4) = -a.beta_per_s;
  M(4, 5) = a.gamma * a.A_p_m2;
  M(5, 8) = 1.0;  // the input, as an augmented constant state
  const Eigen::Matrix<double, 9, 9> E = (M * params_.period_s).exp();
  PredictionVector h_df = PredictionVector::Zero();  // ḟ_a as a function of X
  h_df[1] = -aA2;
  h_df[3] = aA2;
  h_df[4] = -a.beta_per_s;
  h_df[5] = a.gamma * a.A_p_m2;
  const Eigen::Matrix<double, 8, 8> Ad = E.topLeftCorner<8, 8>();
  const PredictionVector Bd = E.block<8, 1>(0, 8);
  r_df_ = Ad.transpose() * h_df;
  b_df_ = h_df.dot(Bd);
  r_f_ = Ad.row(4).transpose();
  b_f_ = Bd[4];
}

void ValveLoop::reset(double x_sp_m) noexcept {
  x_v_m_ = std::isfinite(x_sp_m) ? x_sp_m : 0.0;
  df_a_nps_ = 0.0;
  have_prediction_ = false;
  disturbance_ = 0.0;
  spool_step_ = spool_step_nominal_;
  have_spool_sample_ = false;
  spool_num_ = 0.0;
  spool_den_ = 0.0;
  blend_.reset();
  last_ = ValveCommand{};
  last_.i_sv_m = std::clamp(x_v_m_, -params_.i_sv_limit_m, params_.i_sv_limit_m);
}

ValveCommand ValveLoop::update(const PlantState& state, const ForceDemand& demand, const Gains& gains) noexcept {
  if (!state.valid || !finite_inputs(state, demand) || !check_gains(gains).ok()) {
    ++holds_;
    have_prediction_ = false;
    have_spool_sample_ = false;
    return held(last_, state);
  }
  const model::ActuatorParams& a = params_.actuator;
  const double h = a.play_half_width_m();
  const double l4 = gains.lambda4, l5 = gains.lambda5;
  const double eta2 = gains.eps_valve, phi2 = gains.phi_valve;

  // Play replica, driven by the measured spool.
  const double x_sp = state.x_sp_m;
  const double x_v = model::play_output(x_v_m_, x_sp, h);

  // The valve's step factor c = 1 − e^{−T/τ}, measured from the spool's answer
  // to the last commands (the spool LVDT sits before the play): least squares
  // with forgetting, Δx_sp ≈ c (i_sv − x_sp), plus a prior of weight w0 on the
  // model's c so that small or missing excitation leaves the model's τ.
  if (spool_forget_ > 0.0 && have_spool_sample_) {
    const double asked = spool_cmd_prev_ - spool_prev_;
    if (std::abs(x_sp) < 0.99 * a.spool_stroke_m && std::abs(spool_prev_) < 0.99 * a.spool_stroke_m) {
      spool_num_ = spool_forget_ * spool_num_ + (x_sp - spool_prev_) * asked;
      spool_den_ = spool_forget_ * spool_den_ + asked * asked;
      const double w0 = params_.spool_adaptation_min_step_m * params_.spool_adaptation_min_step_m;
      const double c = (spool_num_ + w0 * spool_step_nominal_) / (spool_den_ + w0);
      spool_step_ = std::clamp(c, spool_step_nominal_ / 3.0, std::min(1.0, 3.0 * spool_step_nominal_));
    }
  }

  const double f_a = state.f_a_n;
  const double susp_vel = state.dz_s_mps - state.dz_u_mps;
  const double df_a = actuator_force_rate(a, f_a, x_v, susp_vel);  // eq. (4) on the model

  const double e = f_a - demand.f_d_n;
  const double de = df_a - demand.df_d_nps;
  const double s_f = l4 * de + l5 * e;  // (26)

  const double sigma_now = sgn(x_v);
  // Sampled law (see header): predict the quarter car + actuator over the
  // period with the flow term ramping, Φ(t) = Φ[k] + t w, and choose w so that
  //   s_f(t_k + T) = s_f[k] − T η2 sat(s_f[k]/φ2),
  // the demand continued by its Taylor polynomial. The prediction is linear:
  //   ḟ_a(T) = r_df·X + b_df w,  f_a(T) = r_f·X + b_f w.
  const double T = params_.period_s;
  const double g_raw_now = std::sqrt(valve_pressure_drop_pa(a, sigma_now, f_a));
  const double Phi0 = x_v * g_raw_now;
  const model::VehicleParams& v = params_.vehicle;
  const double F_s = v.b_s_nspm * susp_vel + v.k_s_npm * (state.z_s_m - state.z_u_m);
  const double a_u = wheel_accel(params_, state);
  PredictionVector X;
  X << state.z_s_m, state.dz_s_mps, state.z_u_m, state.dz_u_mps, f_a, Phi0, 0.0, 0.0;
  if (params_.predict_mechanics) {
    // Accelerations the model does not explain (road, model error), held over the period.
    X[6] = state.ddz_s_mps2 - (-F_s + f_a) / v.m_s_kg;
    X[7] = params_.wheel_accel_source == WheelAccelSource::measured
               ? a_u - (F_s - f_a - v.b_t_nspm * state.dz_u_mps - v.k_t_npm * state.z_u_m) / v.m_u_kg
               : 0.0;  // eq. (7): f_dis unknown
  } else {
    X[6] = state.ddz_s_mps2;  // frozen accelerations
    X[7] = a_u;
  }
  // Disturbance estimate: what the last period did to s_f beyond the prediction,
  // given the flow change that really happened (so lost authority — play, stroke
  // limit — is not mistaken for a disturbance). Assumed to repeat this period.
  const bool at_relief = std::abs(f_a) >= 0.999 * a.force_limit_n();
  if (have_prediction_ && !at_relief) {
    const double residual = s_f - (pred_free_ + pred_gain_ * (Phi0 - pred_Phi_) / T);
    disturbance_ += params_.disturbance_gain * (residual - disturbance_);
  } else {
    disturbance_ = 0.0;
  }
  // Reaching gain η2 = ε_valve + k |s_f| (the form of eq. 33's η2 = |k18 f_dis| + ε
  // with a state-dependent bound): the proportional part lets a large s_f (road
  // jumps) decay at rate k instead of crawling back at ε per second.
  const double eta2_eff = eta2 + params_.reaching_rate_per_s * std::abs(s_f);
  const double target = s_f - T * eta2_eff * sat(s_f / phi2);
  const double f_d_T = demand.f_d_n + T * demand.df_d_nps + 0.5 * T * T * demand.ddf_d_nps2;
  const double df_d_T = demand.df_d_nps + T * demand.ddf_d_nps2;
  const double free_df = r_df_.dot(X), free_f = r_f_.dot(X);
  const double s_free = l4 * (free_df - df_d_T) + l5 * (free_f - f_d_T);
  const double gain_w = l4 * b_df_ + l5 * b_f_;
  const double w = (target - disturbance_ - s_free) / gain_w;

  // Opening wanted at the end of the period: Φ(T) = x_v(T) g(x_v(T), f_a(T)),
  // inverted on the side of 0 it lands on, with f_a(T) from the prediction (this
  // carries the ġ of eq. 29 and the g switch where x_v crosses 0).
  const double Phi_T = Phi0 + T * w;
  const double f_a_T = std::clamp(free_f + b_f_ * w, -a.force_limit_n(), a.force_limit_n());
  const double x_v_target = Phi_T / std::max(g_floor_, std::sqrt(valve_pressure_drop_pa(a, sgn(Phi_T), f_a_T)));
  const double dx_v_wanted = (x_v_target - x_v) / T;

  // Spool travel wanted this period: the opening's, plus the dead-band crossing.
  double travel = x_v_target - x_v;
  if (h > 0.0) {
    const double edge = x_v + h * sat(dx_v_wanted / params_.deadband_rate_band_mps);
    travel += (T / params_.deadband_crossing_time_s) * (edge - x_sp);
  }
  double i_sv = x_sp + travel / spool_step_;

  if (!std::isfinite(i_sv) || !std::isfinite(s_f)) {
    ++holds_;
    have_prediction_ = false;
    have_spool_sample_ = false;
    disturbance_ = 0.0;
    return held(last_, state);
  }
  const double lim = params_.i_sv_limit_m;
  const bool limited = i_sv > lim || i_sv < -lim;
  i_sv = std::clamp(i_sv, -lim, lim);

  // Saturation-aware blend (bypass_blend.h): with the bypass opening, the
  // spool is brought to the centre with it, and the prediction (which has no
  // bypass) neither learns a disturbance nor is trusted next period.
  const double bypass_cmd = blend_on_ ? blend_.update({susp_vel, f_a, x_sp, demand.f_d_n, demand.df_d_nps, demand.saturated}) : 0.0;
  if (bypass_cmd > 0.0) {
    i_sv *= 1.0 - bypass_cmd;
    disturbance_ = 0.0;
  }

  x_v_m_ = x_v;
  df_a_nps_ = df_a;
  spool_prev_ = x_sp;
  spool_cmd_prev_ = i_sv;
  have_spool_sample_ = true;
  have_prediction_ = std::isfinite(s_free) && std::isfinite(Phi0) && !at_relief && bypass_cmd == 0.0;
  pred_free_ = s_free;
  pred_gain_ = gain_w;
  pred_Phi_ = Phi0;
  last_.stamp = state.stamp;
  last_.i_sv_m = i_sv;
  last_.s_f_nps = s_f;
  last_.limited = limited;
  last_.bypass_cmd = bypass_cmd;
  return last_;
}

// ---------------------------------------------------------------------------
// Ordinary SMC comparator (eq. 36)

OrdinarySmcValve::OrdinarySmcValve(const ValveLoopParams& params) : params_(params), g_floor_(0.0) {
  throw_if_any(params_.validate(), "valve loop parameters");
  g_floor_ = params_.g_floor();
  reset();
}

void OrdinarySmcValve::reset(double x_sp_m) noexcept {
  x_v_m_ = std::isfinite(x_sp_m) ? x_sp_m : 0.0;
  last_ = ValveCommand{};
  last_.i_sv_m = std::clamp(x_v_m_, -params_.i_sv_limit_m, params_.i_sv_limit_m);
}

ValveCommand OrdinarySmcValve::update(const PlantState& state, const ForceDemand& demand,
                                      const Gains& gains) noexcept {
  if (!state.valid || !finite_inputs(state, demand) || !check_gains(gains).ok()) {
    ++holds_;
    return held(last_, state);
  }
  const model::ActuatorParams& a = params_.actuator;
  const double h = a.play_half_width_m();
  const double l5 = gains.lambda5, eta = gains.eps_valve;

  const double x_v = model::play_output(x_v_m_, state.x_sp_m, h);
  const double f_a = state.f_a_n;
  const double s_f = l5 * (f_a - demand.f_d_n);  // (36)
  const double phi = params_.ordinary_phi_nps;
  const double switching = phi > 0.0 ? sat(s_f / phi) : sgn(s_f);

  // ṡ_f = λ5(ḟ_a − ḟ_d) = −η sgn(s_f), ḟ_a from (4): solve for x_v g(x_v).
  const double susp_vel = state.dz_s_mps - state.dz_u_mps;
  const double Q = (demand.df_d_nps - eta * switching / l5 + a.alpha_npm5 * a.A_p_m2 * a.A_p_m2 * susp_vel +
                    a.beta_per_s * f_a) /
                   (a.gamma * a.A_p_m2);
  const double g = std::max(g_floor_, std::sqrt(valve_pressure_drop_pa(a, sgn(Q), f_a)));
  const double x_v_wanted = Q / g;
  // Simplest play inverse: the spool goes to the edge that drags x_v to x_v*.
  const double x_sp_wanted = x_v_wanted + h * sgn(x_v_wanted - x_v);
  double i_sv = x_sp_wanted;

  if (!std::isfinite(i_sv) || !std::isfinite(s_f)) {
    ++holds_;
    return held(last_, state);
  }
  const double lim = params_.i_sv_limit_m;
  const bool limited = i_sv > lim || i_sv < -lim;
  i_sv = std::clamp(i_sv, -lim, lim);

  x_v_m_ = x_v;
  last_.stamp = state.stamp;
  last_.i_sv_m = i_sv;
  last_.s_f_nps = s_f;
  last_.limited = limited;
  return last_;
}

std::unique_ptr<ValveLaw> make_valve_law(const ValveLoopParams& params) {
  if (params.law == ValveLawKind::ordinary) return std::make_unique<OrdinarySmcValve>(params);
  return std::make_unique<ValveLoop>(params);
}

}  // namespace hil::control
