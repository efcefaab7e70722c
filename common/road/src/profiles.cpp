// Analytic roads: eq. (38) road 1, step, cosine bump, switched-on sine.
#include "hil/road/profiles.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hil::road {

namespace {

/// Eq. (38)'s factor at t: −A on the first piece, +A on the second, 0 off both
/// (both ends of each piece closed).
double paper1_amplitude_m(double t_s) {
  if (t_s >= Paper1Road::kPiece1StartS && t_s <= Paper1Road::kPiece1EndS) return -Paper1Road::kAmplitudeM;
  if (t_s >= Paper1Road::kPiece2StartS && t_s <= Paper1Road::kPiece2EndS) return Paper1Road::kAmplitudeM;
  return 0.0;
}

/// sin and cos of an angle.
struct SinCos {
  double sin, cos;
};

/// sin d and cos d for the rotation between grid instants. A sub-step's
/// half-angle is small (5e-5 rad for the rig's 1e-4 s): there the Taylor
/// series to d⁷ and d⁸ leave less than 1e-19 relative, below the double's
/// rounding, for a few multiplies instead of a sincos; larger angles take the library's.
SinCos small_angle_sin_cos(double d) {
  if (!(std::abs(d) <= 1.0 / 64.0)) return {std::sin(d), std::cos(d)};
  const double d2 = d * d;
  const double sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0)));
  const double cos_d = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0))));
  return {sin_d, cos_d};
}

}  // namespace

RoadPoint Paper1Road::sample(double t_s) const {
  const double amplitude_m = paper1_amplitude_m(t_s);
  if (amplitude_m == 0.0) return {0.0, 0.0};
  // One call site, so sin and cos of the same t fold into one sincos.
  return {amplitude_m * std::sin(t_s), amplitude_m * std::cos(t_s)};
}

void Paper1Road::sample_substeps(const SubstepGrid& grid, int k_first, int count, RoadPoint* mid,
                                 RoadPoint* end) const {
  const double t_first_s = grid.start_s(k_first);
  const double t_last_s = grid.end_s(k_first + count - 1);
  const bool off_pieces = t_last_s < kPiece1StartS || (t_first_s > kPiece1EndS && t_last_s < kPiece2StartS) ||
                          t_first_s > kPiece2EndS;
  if (off_pieces) {  // most of the run: zeros, as sample() gives them
    std::fill(mid, mid + count, RoadPoint{});
    std::fill(end, end + count, RoadPoint{});
    return;
  }
  // The plant samples the road twice per RK4 sub-step; a sincos each was a
  // third of the simulator's time. One sincos at the chunk's last instant
  // (sample()'s own: the advance's end is exact), then sin and cos rotated
  // back by h/2 from instant to instant, two multiplies and an add each.
  const SinCos half_step = small_angle_sin_cos(0.5 * grid.h_s);
  double sin_t = std::sin(t_last_s);
  double cos_t = std::cos(t_last_s);
  const auto back_half_step = [&] {
    const double s = sin_t * half_step.cos - cos_t * half_step.sin;
    cos_t = cos_t * half_step.cos + sin_t * half_step.sin;
    sin_t = s;
  };
  const auto at = [&](double amplitude_m) -> RoadPoint {
    if (amplitude_m == 0.0) return {0.0, 0.0};
    return {amplitude_m * sin_t, amplitude_m * cos_t};
  };
  // The amplitude once for a chunk inside one piece (all but the four chunks
  // that hold a jump), else at each instant.
  const double first_amplitude_m = paper1_amplitude_m(t_first_s);
  if (first_amplitude_m == paper1_amplitude_m(t_last_s) && first_amplitude_m != 0.0) {
    for (int j = count - 1; j >= 0; --j) {
      end[j] = at(first_amplitude_m);  // the last: amplitude·sin, amplitude·cos of t_end, as sample() forms them
      back_half_step();
      mid[j] = at(first_amplitude_m);
      back_half_step();
    }
    return;
  }
  for (int j = count - 1; j >= 0; --j) {
    const int k = k_first + j;
    end[j] = at(paper1_amplitude_m(grid.end_s(k)));
    back_half_step();
    mid[j] = at(paper1_amplitude_m(grid.mid_s(k)));
    back_half_step();
  }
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
