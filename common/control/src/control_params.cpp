#include "hil/control/control_params.h"

#include <cmath>
#include <string>

namespace hil::control {
namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }

void append(Problems& out, Problems more) {
  for (auto& p : more) out.push_back(std::move(p));
}

void check_period(Problems& p, const std::string& prefix, double period_s) {
  require(p, finite_positive(period_s) && period_s <= 0.1, prefix + ".period_s", period_s,
          "controller period must be in (0, 0.1] s");
}

}  // namespace

std::string_view to_string(WheelAccelSource source) {
  switch (source) {
    case WheelAccelSource::measured: return "measured";
    case WheelAccelSource::model: return "model";
  }
  return "?";
}

std::string_view to_string(ValveLawKind law) {
  switch (law) {
    case ValveLawKind::dynamic: return "dynamic";
    case ValveLawKind::ordinary: return "ordinary";
  }
  return "?";
}

WheelAccelSource parse_wheel_accel_source(std::string_view text, const std::string& key) {
  if (text == "measured") return WheelAccelSource::measured;
  if (text == "model") return WheelAccelSource::model;
  throw ConfigError(Problems{{key, std::string(text), "must be 'measured' or 'model'"}}, "control parameters");
}

ValveLawKind parse_valve_law(std::string_view text, const std::string& key) {
  if (text == "dynamic") return ValveLawKind::dynamic;
  if (text == "ordinary") return ValveLawKind::ordinary;
  throw ConfigError(Problems{{key, std::string(text), "must be 'dynamic' or 'ordinary'"}}, "control parameters");
}

Problems AntiWindupParams::validate(const std::string& prefix, double period_s) const {
  Problems p;
  require(p, finite_positive(force_limit_margin) && force_limit_margin <= 1.0, prefix + ".force_limit_margin",
          force_limit_margin, "must be in (0, 1]: the fraction of P_s A_p the demand may reach");
  require(p, finite_nonnegative(back_calc_threshold_n), prefix + ".back_calc_threshold_n", back_calc_threshold_n,
          "dead zone of the back-calculation must be finite and >= 0 N");
  // A bleed faster than one period would overshoot in forward Euler.
  require(p, std::isfinite(back_calc_time_s) && back_calc_time_s > 0.0 && !(back_calc_time_s < period_s),
          prefix + ".back_calc_time_s", back_calc_time_s,
          "back-calculation time constant must be finite and >= the controller period");
  return p;
}

Problems ForceLoopParams::validate(const std::string& prefix) const {
  Problems p = vehicle.validate(prefix + ".vehicle");
  append(p, actuator.validate(prefix + ".actuator"));
  check_period(p, prefix, period_s);
  require(p, finite_nonnegative(f_dis_bound_mps2), prefix + ".f_dis_bound_mps2", f_dis_bound_mps2,
          "bound on the road term |f_dis| must be finite and >= 0 m/s²");
  require(p, wheel_accel_source == WheelAccelSource::measured || wheel_accel_source == WheelAccelSource::model,
          prefix + ".wheel_accel_source", static_cast<double>(wheel_accel_source), "unknown source");
  append(p, anti_windup.validate(prefix + ".anti_windup", period_s));
  if (reference.mode != ReferenceMode::paper) append(p, reference.validate(prefix + ".reference", period_s));
  return p;
}

double ValveLoopParams::g_floor() const { return std::sqrt(min_pressure_drop_pa); }

double ValveLoopParams::oil_column_omega() const {
  if (!predict_mechanics) return 0.0;
  return std::sqrt(actuator.alpha_npm5 * actuator.A_p_m2 * actuator.A_p_m2 *
                   (1.0 / vehicle.m_s_kg + 1.0 / vehicle.m_u_kg));
}

Problems ValveLoopParams::validate(const std::string& prefix) const {
  Problems p = vehicle.validate(prefix + ".vehicle");
  append(p, actuator.validate(prefix + ".actuator"));
  check_period(p, prefix, period_s);
  require(p, law == ValveLawKind::dynamic || law == ValveLawKind::ordinary, prefix + ".law",
          static_cast<double>(law), "unknown valve law");
  require(p, wheel_accel_source == WheelAccelSource::measured || wheel_accel_source == WheelAccelSource::model,
          prefix + ".wheel_accel_source", static_cast<double>(wheel_accel_source), "unknown source");
  require(p, finite_positive(min_pressure_drop_pa) && min_pressure_drop_pa < actuator.P_s_pa,
          prefix + ".min_pressure_drop_pa", min_pressure_drop_pa,
          "floor of the valve's pressure drop must be in (0, P_s) Pa");
  require(p, finite_positive(i_sv_limit_m) && !(i_sv_limit_m > actuator.spool_stroke_m), prefix + ".i_sv_limit_m",
          i_sv_limit_m, "valve command limit must be in (0, spool stroke] m");
  require(p, std::isfinite(deadband_crossing_time_s) && deadband_crossing_time_s > 0.0 &&
                 !(deadband_crossing_time_s < period_s),
          prefix + ".deadband_crossing_time_s", deadband_crossing_time_s,
          "must be finite and >= the controller period (shorter overshoots the band)");
  require(p, finite_positive(deadband_rate_band_mps), prefix + ".deadband_rate_band_mps", deadband_rate_band_mps,
          "must be finite and > 0 m/s");
  if (p.empty()) {
    // A sampled valve loop cannot hold an oscillation it sees at more than a
    // quarter turn per period (sin(ωT)/ω, the control gain, falls off and vanishes at ωT = π).
    const double wT = oil_column_omega() * period_s;
    require(p, wT <= 1.5, prefix + ".period_s", period_s,
            "the oil column turns by ω·T = " + std::to_string(wT) + " rad per period (> 1.5): shorten the period");
  }
  require(p, std::isfinite(reaching_rate_per_s) && reaching_rate_per_s >= 0.0 && reaching_rate_per_s * period_s <= 0.5,
          prefix + ".reaching_rate_per_s", reaching_rate_per_s,
          "proportional reaching rate must be >= 0 1/s and at most 0.5/period (no overshoot per period)");
  require(p, std::isfinite(disturbance_gain) && disturbance_gain >= 0.0 && disturbance_gain <= 1.0,
          prefix + ".disturbance_gain", disturbance_gain, "must be in [0, 1] (0 = no disturbance estimate)");
  require(p, std::isfinite(spool_adaptation_memory_s) &&
                 (spool_adaptation_memory_s == 0.0 || !(spool_adaptation_memory_s < period_s)),
          prefix + ".spool_adaptation_memory_s", spool_adaptation_memory_s,
          "must be 0 (model τ) or finite and >= the controller period");
  require(p, finite_positive(spool_adaptation_min_step_m), prefix + ".spool_adaptation_min_step_m",
          spool_adaptation_min_step_m, "must be finite and > 0 m");
  require(p, finite_nonnegative(ordinary_phi_nps), prefix + ".ordinary_phi_nps", ordinary_phi_nps,
          "boundary layer of the ordinary law must be finite and >= 0 N/s (0 = sign)");
  if (blend.enabled && bypass.enabled) append(p, blend.validate(prefix + ".blend", period_s));
  return p;
}

Problems ControlParams::validate() const {
  Problems p = force.validate("force_loop");
  append(p, valve.validate("valve_loop"));
  return p;
}

}  // namespace hil::control
