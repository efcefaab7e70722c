#include "hil/control/bypass_blend.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hil::control {

Problems BypassBlendParams::validate(const std::string& prefix, double period_s) const {
  Problems p;
  require(p, std::isfinite(close_below) && close_below > 0.0, prefix + ".close_below", close_below,
          "must be finite and > 0");
  require(p, std::isfinite(open_above) && open_above > close_below && open_above <= 100.0, prefix + ".open_above",
          open_above, "must be in (close_below, 100]: the hysteresis needs open_above > close_below");
  require(p, open_after_periods >= 1 && open_after_periods <= 100, prefix + ".open_after_periods",
          open_after_periods, "must be in [1, 100]");
  require(p, std::isfinite(min_open_s) && min_open_s >= 0.0 && min_open_s <= 60.0, prefix + ".min_open_s", min_open_s,
          "must be in [0, 60] s");
  require(p, std::isfinite(open_time_s) && !(open_time_s < period_s) && open_time_s <= 10.0, prefix + ".open_time_s",
          open_time_s, "ramp time must be in [controller period, 10] s");
  require(p, std::isfinite(close_time_s) && !(close_time_s < period_s) && close_time_s <= 10.0,
          prefix + ".close_time_s", close_time_s, "ramp time must be in [controller period, 10] s");
  require(p, std::isfinite(horizon_s) && !(horizon_s < period_s) && horizon_s <= 1.0, prefix + ".horizon_s",
          horizon_s, "must be in [controller period, 1] s");
  require(p, std::isfinite(relief_ratio) && relief_ratio > 0.0 && relief_ratio <= 1.0, prefix + ".relief_ratio",
          relief_ratio, "must be in (0, 1]");
  require(p, std::isfinite(error_open_n) && error_open_n > 0.0 && error_open_n <= 1e5, prefix + ".error_open_n",
          error_open_n, "must be in (0, 1e5] N");
  require(p, std::isfinite(force_tolerance_n) && force_tolerance_n >= 0.0 && force_tolerance_n <= 1e5,
          prefix + ".force_tolerance_n", force_tolerance_n, "must be in [0, 1e5] N");
  return p;
}

double valve_utilisation(const model::ActuatorParams& a, double horizon_s, double force_tolerance_n,
                         const BlendInput& in) {
  const double alpha_A_p = a.alpha_npm5 * a.A_p_m2;
  const double q_req = a.A_p_m2 * in.susp_vel_mps + (in.df_d_nps + a.beta_per_s * in.f_a_n) / alpha_A_p;
  const double sigma = q_req >= 0.0 ? 1.0 : -1.0;
  const double H = horizon_s;
  const double opening_integral =
      in.x_sp_m * H + (sigma * a.spool_stroke_m - in.x_sp_m) * (H + a.tau_s * std::expm1(-H / a.tau_s));
  const double drop_pa = std::max(0.0, a.P_s_pa - sigma * in.f_a_n / a.A_p_m2);
  const double v_valve = a.orifice_coefficient() * sigma * opening_integral * std::sqrt(drop_pa);
  const double v_capacity = v_valve + force_tolerance_n / alpha_A_p;
  const double v_required = std::abs(q_req) * H;
  if (!(v_capacity > 0.0)) return v_required > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  return v_required / v_capacity;
}

BypassBlend::BypassBlend(const BypassBlendParams& params, const model::ActuatorParams& valve, double period_s)
    : params_(params), valve_(valve), period_s_(period_s) {}

void BypassBlend::reset() noexcept {
  phase_ = Phase::closed;
  above_ = 0;
  open_for_s_ = 0.0;
  command_ = 0.0;
  last_u_ = 0.0;
}

double BypassBlend::update(const BlendInput& in) noexcept {
  if (!params_.enabled) return command_ = 0.0;
  const double u_flow = valve_utilisation(valve_, params_.horizon_s, params_.force_tolerance_n, in);
  const double u_relief = std::abs(in.f_a_n) / (params_.relief_ratio * valve_.force_limit_n());
  const double u_error = std::abs(in.f_a_n - in.f_d_n) / params_.error_open_n;
  const double u = in.force_saturated ? std::numeric_limits<double>::infinity()
                                      : std::max({u_flow, u_relief, u_error});
  // NaN input (a broken measurement) counts as saturated: the open bypass is the safe side.
  last_u_ = std::isnan(u) ? std::numeric_limits<double>::infinity() : u;
  above_ = last_u_ > params_.open_above ? above_ + 1 : 0;

  switch (phase_) {
    case Phase::closed:
    case Phase::closing:
      if (above_ >= params_.open_after_periods) {
        phase_ = Phase::opening;
        open_for_s_ = 0.0;
        ++openings_;
      }
      break;
    case Phase::opening:
      open_for_s_ += period_s_;
      if (last_u_ < params_.close_below && open_for_s_ >= params_.min_open_s) phase_ = Phase::closing;
      break;
  }
  if (phase_ == Phase::opening) {
    command_ = std::min(1.0, command_ + period_s_ / params_.open_time_s);
  } else if (phase_ == Phase::closing) {
    command_ = std::max(0.0, command_ - period_s_ / params_.close_time_s);
    if (command_ == 0.0) phase_ = Phase::closed;
  }
  return command_;
}

}  // namespace hil::control
