#pragma once
/// @file iso8608.h
/// ISO 8608 random road by sinusoid superposition, tabulated at construction
/// and interpolated with a cubic Hermite, so sampling costs O(1).
///
/// Spectrum (displacement PSD over spatial frequency n [cycles/m], one-sided):
///
///   Gd(n) = Gd(n0) (n / n0)^-w,   n0 = 0.1 cycles/m, w = 2,
///
/// Gd(n0) [1e-6 m³] per class, geometric means: A 16, B 64, C 256, D 1024,
/// E 4096, F 16384, G 65536, H 262144.
///
/// Profile over distance x [m] (x = v t):
///
///   z(x) = Σ_k a_k cos(2π n_k x + φ_k),   n_k = k Δn,  Δn = 1 / L,
///   a_k = sqrt(2 ∫_{band k ∩ [n1, n2]} Gd(n) dn),    n1 = 0.011, n2 = 2.83 cycles/m,
///
/// band k = [(k - ½)Δn, (k + ½)Δn]. The band integral is the ISO formula
/// sqrt(2 Gd(n_k) Δn) with Gd(n_k)Δn evaluated exactly over the band: for an
/// interior band it equals Gd(n_k)Δn / (1 - (Δn / 2n_k)²), the same to 0.2 % at
/// the lowest band of the 1000 m minimum period; the two edge bands are cut at
/// n1 and n2. The profile's variance is then exactly
/// Gd(n0) n0² (1/n1 - 1/n2) = 0.9055 Gd(n0). (The literal weights with full-width
/// edge bands would integrate [n1 - Δn/2, n2 + Δn/2] and give 4.7 % more
/// variance for L = 1000 m, nearly all from the half band below n1.) Every band
/// k with its interval overlapping [n1, n2] is used, in increasing k.
///
/// Period and number of bands: L = max(v · duration_s, 1000 m). The profile is
/// exactly periodic in x with period L (in t with period L / v) and never
/// repeats within duration_s. Number of bands N = round(n2 L) - round(n1 L) + 1,
/// about 2.82 per metre of L: 2820 for the 1000 m minimum, 3384 for the default
/// 20 m/s × 60 s.
///
/// Phases: φ_k = 2π u_k, u_k = (g() >> 11) · 2⁻⁵³ with g = std::mt19937_64(seed),
/// one draw per band in increasing k (the bit recipe avoids
/// std::uniform_real_distribution, whose output differs between standard
/// libraries), so a seed gives the same road on every platform.
///
/// Evaluation: at construction z(x) and dz/dx are computed exactly on a grid of
/// M = 2^p ≥ L / 0.02 m nodes (h ≤ 2 cm, ≥ 17 nodes per shortest wavelength
/// 0.35 m) by two inverse FFTs (radix 2, O(M log M): ~5 ms for the default);
/// `sample` wraps x into [0, L) and interpolates with a cubic Hermite on
/// (z, dz/dx) at the two neighbouring nodes, so ż_r = v dz/dx is the exact
/// derivative of the returned z_r and both are C¹ in t. Interpolation error
/// relative to the direct sum: ≤ (2π n2 h)⁴/384 ≈ 4e-5 of the top band's
/// amplitude (tests compare against the direct sum). Memory 16 bytes × M
/// (1 MiB for the default). Measured: 13-14 ns per sample, 0.6 ms per simulated
/// second at 40 000 samples/s; the direct sum costs 64 µs per sample (tests/road).
///
/// Fade-in (fade_in_s = T_f > 0): the profile is multiplied by
/// w(t) = (1 - cos(π t / T_f)) / 2 on [0, T_f), 1 after, 0 for t < 0, so the run
/// starts at rest with z_r = ż_r = 0 and C¹ (ż_r includes w'(t) z). With
/// T_f = 0 the periodic profile is returned for every t, negative included.
///
/// Variance: σ² = 0.9055 Gd(n0): σ = 3.81 mm for class A, 15.2 mm for class C.
/// The figures 4.78 mm / 19.1 mm quoted for ISO 8608 belong to the filtered
/// white noise model ż_r = -2π n00 v z_r + 2π n0 sqrt(Gd(n0) v) w(t), whose PSD
/// Gd(n0) n0² / (n² + n00²) integrates over 0 < n < ∞ to (π/2) n0²/n00 Gd(n0) =
/// 1.428 Gd(n0); the band-limited power law carries 63.4 % of that variance
/// (σ ratio 0.796): most of the difference is the white-noise model's plateau
/// below n00 and its tail above n2. Both are exposed below for tests and reports.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/road/road.h"

namespace hil::road {

inline constexpr double kIsoN0Cpm = 0.1;            ///< reference spatial frequency n0 [cycles/m]
inline constexpr double kIsoWaviness = 2.0;         ///< w
inline constexpr double kIsoBandLowCpm = 0.011;     ///< n1, also n00 of the filtered-noise model
inline constexpr double kIsoBandHighCpm = 2.83;     ///< n2
inline constexpr double kIsoMinPeriodM = 1000.0;    ///< minimum profile period L [m]
inline constexpr double kIsoMaxPeriodM = 100000.0;  ///< maximum v · duration [m]
inline constexpr double kIsoMaxGridStepM = 0.02;    ///< table spacing h upper bound [m]

/// Gd(n0) [m³] of class 'A'..'H' (geometric mean). @throws std::invalid_argument otherwise.
double iso8608_gd_n0(char iso_class);
/// Gd(n) = gd_n0 (n / n0)^-2 [m³] for n > 0 [cycles/m].
double iso8608_gd(double n_cpm, double gd_n0_m3);
/// ∫_{n_lo}^{n_hi} Gd(n) dn [m²] (analytic), 0 < n_lo <= n_hi.
double iso8608_band_variance(double gd_n0_m3, double n_lo_cpm, double n_hi_cpm);
/// σ of the filtered-white-noise model over 0 < n < ∞: sqrt(π n0² gd_n0 / (2 n00)) [m].
double iso8608_filtered_noise_sigma(double gd_n0_m3);

/// One sinusoid of the superposition.
struct Iso8608Band {
  double n_cpm = 0.0;        ///< n_k [cycles/m]
  double amplitude_m = 0.0;  ///< a_k [m]
  double phase_rad = 0.0;    ///< φ_k [rad]
};

class Iso8608Road final : public Road {
 public:
  explicit Iso8608Road(const Iso8608Params& params);  ///< @throws std::invalid_argument
  RoadPoint sample(double t_s) const override;
  std::string describe() const override;

  /// z and dz/dx of the profile at distance x [m] (no fade-in), from the table.
  RoadPoint sample_distance(double x_m) const;

  const Iso8608Params& params() const { return p_; }
  double gd_n0_m3() const { return gd_n0_m3_; }
  double period_m() const { return period_m_; }            ///< L
  double grid_step_m() const { return h_m_; }              ///< h
  std::size_t grid_size() const { return nodes_.size(); }  ///< M
  /// The sinusoids (for tests and reports: the direct sum reproduces the table).
  const std::vector<Iso8608Band>& bands() const { return bands_; }
  /// Σ a_k² / 2: the profile's variance over one period [m²].
  double variance_m2() const { return variance_m2_; }

 private:
  struct Node {
    double z_m;      ///< z at node j
    double slope_m;  ///< dz/dx · h at node j (Hermite tangent in grid units)
  };
  Iso8608Params p_;
  double gd_n0_m3_ = 0.0;
  double period_m_ = 0.0;
  double h_m_ = 0.0;
  double inv_h_ = 0.0;
  double variance_m2_ = 0.0;
  std::size_t mask_ = 0;  ///< M - 1
  std::vector<Iso8608Band> bands_;
  std::vector<Node> nodes_;
};

}  // namespace hil::road
