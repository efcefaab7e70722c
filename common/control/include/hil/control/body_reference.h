#pragma once
/// @file body_reference.h
/// The body height the force loop's surface (eq. 15) regulates to, r(t):
///   s = λ1 (z_s − r) + λ2 (ż_s − ṙ) + λ3 (z̈_s − r̈)
/// so that s → 0 makes the error e = z_s − r obey λ3 ë + λ2 ė + λ1 e = 0
/// (Hurwitz for λ1..λ3 > 0, eq. 16, whatever r is).
///
///  - paper: r ≡ 0, the surface as printed: the body is held at its absolute
///    static height, and the suspension travel must absorb all of the road,
///    slow undulation included (flow the valve has to pass, travel it has to have).
///  - road_following: r is the measured wheel position through a critically
///    damped second-order low-pass of corner f_c,
///        r̈ = ω² (z_u − r) − 2ω ṙ,   ω = 2π f_c,
///    so the body follows road content slower than f_c (hills, ISO 8608's long
///    wavelengths) and is isolated from faster content. The filter is stable for
///    any f_c > 0 (double pole at −ω); ṙ, r̈ are its states' outputs, and the
///    derivatives the sliding law needs follow from the same equation:
///        r⃛ = ω² (ż_u − ṙ) − 2ω r̈,   r⁗ = ω² (z̈_u − r̈) − 2ω r⃛,   r⁽⁵⁾ = ω² (z⃛_u − r⃛) − 2ω r⁗.
///
/// Discretisation: the filter advances once per controller period with z_u
/// held (zero-order hold), by its exact transition matrix
///   Φ(T) = e^{−ωT} [[1 + ωT, T], [−ω²T, 1 − ωT]],  Γ(T) = (I − Φ(T)) [1, 0]ᵀ.
/// It starts at rest on the first wheel position it sees (no start transient).
///
/// Pure value type: no allocation, no I/O.

#include <cstdint>
#include <string>
#include <string_view>

#include "hil/core/problems.h"

namespace hil::control {

enum class ReferenceMode : std::uint8_t {
  paper,           ///< r ≡ 0 (eq. 15 as printed)
  road_following,  ///< r = low-pass of the measured wheel position
};

std::string_view to_string(ReferenceMode mode);
/// Inverse of to_string. @throws ConfigError naming `key`.
ReferenceMode parse_reference_mode(std::string_view text, const std::string& key = "reference.mode");

struct ReferenceParams {
  ReferenceMode mode = ReferenceMode::paper;
  /// Corner f_c of the road-following low-pass [Hz], (0, 10] and at most
  /// 1/(20 T): below the body mode (1.17 Hz) the body rides the road's slow
  /// content and is isolated above it.
  double corner_hz = 0.5;

  Problems validate(const std::string& prefix, double period_s) const;
};

/// r and its derivatives at one sample [m, m/s, m/s², m/s³, m/s⁴].
struct ReferenceSample {
  double r = 0.0, dr = 0.0, ddr = 0.0, d3r = 0.0, d4r = 0.0;
};

class BodyReference {
 public:
  BodyReference(const ReferenceParams& params, double period_s);

  /// Forgets the filter state: the next sample starts it on the wheel.
  void reset() noexcept { started_ = false; }

  /// r..r⁗ at this sample for the measured wheel position, velocity and
  /// acceleration (all 0 in paper mode).
  ReferenceSample sample(double z_u_m, double dz_u_mps, double ddz_u_mps2) noexcept;
  /// r⁽⁵⁾ for the wheel jerk z⃛_u, from the last sample.
  double fifth_derivative(const ReferenceSample& r, double dddz_u_mps3) const noexcept;
  /// Advances the filter over one period with z_u held.
  void advance(double z_u_m) noexcept;

  bool active() const noexcept { return params_.mode != ReferenceMode::paper; }
  const ReferenceParams& params() const noexcept { return params_; }

 private:
  ReferenceParams params_;
  double w_ = 0.0, w2_ = 0.0;
  double phi11_ = 1.0, phi12_ = 0.0, phi21_ = 0.0, phi22_ = 1.0, gamma1_ = 0.0, gamma2_ = 0.0;
  double r_ = 0.0, dr_ = 0.0;
  bool started_ = false;
};

}  // namespace hil::control
