#pragma once
/// @file membership.h
/// Uncertain-mean Gaussian membership functions of the IT2 network, eq. (11)-(12).
///
/// Eq. (11) as corrected in docs/model.md (§5; the reading of the paper's notes) (the printed "1" inside the exponent
/// reads as a zero distance). For input u, centres c1 <= c2 and width sigma > 0:
///
///   distance_upper(u) = (u - c1)^2  if u < c1
///                       0           if c1 <= u <= c2
///                       (u - c2)^2  if u > c2
///   distance_lower(u) = (u - c2)^2  if u <= (c1 + c2)/2
///                       (u - c1)^2  otherwise
///
///   upper MF = exp(-distance_upper / sigma^2),  lower MF = exp(-distance_lower / sigma^2)
///
/// Eq. (12): a rule's firing interval is the product over its inputs of these
/// memberships, i.e. the exponents add. The network (network.h) works with the
/// summed exponents directly, which is why the distances are exposed here.
///
/// Units: u, c1, c2 and sigma are in normalised input units (the network
/// divides each raw input by its configured scale first). Valid range:
/// c1 <= c2, sigma > 0. Memberships are in (0, 1] (they underflow to 0 only
/// for distances beyond about 27 sigma), and upper >= lower always, because
/// distance_upper <= distance_lower.
///
/// With c1 == c2 both functions are the same ordinary Gaussian: this is how the
/// type-1 twin degenerates through the same code.

#include <cmath>

namespace hil::fuzzy {

/// Squared distance of u to the flat top [c1, c2] (zero inside): upper MF exponent, eq. (11).
[[nodiscard]] constexpr double distance_upper(double u, double c1, double c2) noexcept {
  if (u < c1) return (u - c1) * (u - c1);
  if (u > c2) return (u - c2) * (u - c2);
  return 0.0;
}

/// Squared distance of u to the farther centre: lower MF exponent, eq. (11).
[[nodiscard]] constexpr double distance_lower(double u, double c1, double c2) noexcept {
  return (u <= 0.5 * (c1 + c2)) ? (u - c2) * (u - c2) : (u - c1) * (u - c1);
}

/// Upper membership grade in (0, 1], eq. (11)-(12) for one input.
[[nodiscard]] inline double upper_membership(double u, double c1, double c2, double sigma) noexcept {
  return std::exp(-distance_upper(u, c1, c2) / (sigma * sigma));
}

/// Lower membership grade in (0, 1], <= upper_membership, eq. (11)-(12) for one input.
[[nodiscard]] inline double lower_membership(double u, double c1, double c2, double sigma) noexcept {
  return std::exp(-distance_lower(u, c1, c2) / (sigma * sigma));
}

}  // namespace hil::fuzzy
