#pragma once
/// @file play_operator.h
/// The backlash (play) element B_kl of eq. (4) / Fig. 3: the spool position
/// that reaches the orifice, x_v = B(x_sp).
///
/// Play operator with half-width h: the output stays put while the input moves
/// inside the band [x_v − h, x_v + h], and is dragged along (slope 1) once the
/// input reaches the band's edge, so dx_v/dx_sp ∈ {0, 1} as the paper states.
///   x_v(t) = clamp(x_v(t⁻), x_sp(t) − h, x_sp(t) + h)
/// h = 0 is the identity.

#include <algorithm>

namespace hil::model {

/// Output of the play operator for input `x_in` given the previous output.
/// Pure; valid for any h >= 0.
constexpr double play_output(double previous_output, double x_in, double half_width) {
  return std::clamp(previous_output, x_in - half_width, x_in + half_width);
}

/// Slope dx_v/dx_sp of the play operator when the input moves with sign of
/// `input_rate`: 1 while the input pushes the band's edge, else 0.
constexpr double play_slope(double previous_output, double x_in, double half_width, double input_rate) {
  if (input_rate > 0.0 && x_in - half_width >= previous_output) return 1.0;
  if (input_rate < 0.0 && x_in + half_width <= previous_output) return 1.0;
  return 0.0;
}

}  // namespace hil::model
