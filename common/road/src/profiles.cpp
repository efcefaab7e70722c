// Analytic roads: eq. (38) road 1, step, cosine bump, switched-on sine.
#include "hil/road/profiles.h"

#include <cmath>
#include <numbers>

namespace hil::road {

RoadPoint Paper1Road::sample(double t_s) const {
  double amplitude_m = 0.0;
  if (t_s >= kPiece1StartS && t_s <= kPiece1EndS) {
    amplitude_m = -kAmplitudeM;
  } else if (t_s >= kPiece2StartS && t_s <= kPiece2EndS) {
    amplitude_m = kAmplitudeM;
  } else {
    return {0.0, 0.0};
  }
  // One call site, so sin and cos of the same t fold into one sincos (the
  // plant samples the road twice per RK4 sub-step; this is most of its cost).
  return {amplitude_m * std::sin(t_s), amplitude_m * std::cos(t_s)};
}

std::string Paper1Road::describe() const {
  return "paper1 (eq. 38): -0.05 sin t on [0.3, 1.8] s, 0.05 sin t on [4.8, 6.3] s, else 0";
}

StepRoad::StepRoad(const StepParams& params) : p_(params) {
  throw_if_problems(p_.validate(), "invalid step road");
}

RoadPoint StepRoad::sample(double t_s) const {
  return {t_s >= p_.start_s ? p_.height_m : 0.0, 0.0};
}

std::string StepRoad::describe() const {
  return "step " + format_value(p_.height_m) + " m at t = " + format_value(p_.start_s) + " s";
}

BumpRoad::BumpRoad(const BumpParams& params) : p_(params) {
  throw_if_problems(p_.validate(), "invalid bump road");
  omega_rps_ = 2.0 * std::numbers::pi / p_.length_s;
}

RoadPoint BumpRoad::sample(double t_s) const {
  const double tau = t_s - p_.start_s;
  if (tau < 0.0 || tau > p_.length_s) return {0.0, 0.0};
  const double ph = omega_rps_ * tau;
  return {0.5 * p_.height_m * (1.0 - std::cos(ph)), 0.5 * p_.height_m * omega_rps_ * std::sin(ph)};
}

std::string BumpRoad::describe() const {
  return "cosine bump " + format_value(p_.height_m) + " m over " + format_value(p_.length_s) +
         " s from t = " + format_value(p_.start_s) + " s";
}

SineRoad::SineRoad(const SineParams& params) : p_(params) {
  throw_if_problems(p_.validate(), "invalid sine road");
  omega_rps_ = 2.0 * std::numbers::pi * p_.frequency_hz;
}

RoadPoint SineRoad::sample(double t_s) const {
  if (t_s < p_.start_s) return {0.0, 0.0};
  const double ph = omega_rps_ * (t_s - p_.start_s) + p_.phase_rad;
  return {p_.amplitude_m * std::sin(ph), p_.amplitude_m * omega_rps_ * std::cos(ph)};
}

std::string SineRoad::describe() const {
  return "sine " + format_value(p_.amplitude_m) + " m at " + format_value(p_.frequency_hz) +
         " Hz, phase " + format_value(p_.phase_rad) + " rad, from t = " +
         format_value(p_.start_s) + " s";
}

}  // namespace hil::road
