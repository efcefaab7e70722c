// ISO 8608 random road: sinusoid superposition, tabulated by inverse FFT,
// sampled by cubic Hermite interpolation (see iso8608.h).
#include "hil/road/iso8608.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace hil::road {

namespace {

using Complex = std::complex<double>;

/// In-place radix-2 DFT with a positive exponent and no scaling:
/// x_j <- Σ_k x_k exp(+2πi k j / M), M a power of two.
void inverse_fft(std::vector<Complex>& a) {
  const std::size_t m = a.size();
  // Bit-reversal permutation.
  for (std::size_t i = 1, j = 0; i < m; ++i) {
    std::size_t bit = m >> 1;
    for (; (j & bit) != 0; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  // Twiddles exp(2πi j / M), j < M/2, each computed directly (no accumulated rounding).
  std::vector<Complex> w(m / 2);
  for (std::size_t j = 0; j < m / 2; ++j) {
    const double ph = 2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(m);
    w[j] = Complex(std::cos(ph), std::sin(ph));
  }
  for (std::size_t len = 2; len <= m; len <<= 1) {
    const std::size_t half = len >> 1;
    const std::size_t stride = m / len;
    for (std::size_t i = 0; i < m; i += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const Complex t = w[k * stride] * a[i + k + half];
        a[i + k + half] = a[i + k] - t;
        a[i + k] += t;
      }
    }
  }
}

/// Uniform [0, 1) from the top 53 bits: identical on every standard library.
double unit_uniform(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

}  // namespace

double iso8608_gd_n0(char iso_class) {
  if (iso_class < 'A' || iso_class > 'H') {
    throw std::invalid_argument(std::string("road.iso_class: '") + iso_class +
                                "' is not an ISO 8608 class A..H");
  }
  // A = 16e-6 m^3, each class 4x the previous (geometric means).
  return 16e-6 * std::pow(4.0, static_cast<double>(iso_class - 'A'));
}

double iso8608_gd(double n_cpm, double gd_n0_m3) {
  const double r = n_cpm / kIsoN0Cpm;
  return gd_n0_m3 / (r * r);
}

double iso8608_band_variance(double gd_n0_m3, double n_lo_cpm, double n_hi_cpm) {
  // ∫ Gd0 n0² n^-2 dn = Gd0 n0² (1/n_lo - 1/n_hi)
  return gd_n0_m3 * kIsoN0Cpm * kIsoN0Cpm * (1.0 / n_lo_cpm - 1.0 / n_hi_cpm);
}

double iso8608_filtered_noise_sigma(double gd_n0_m3) {
  return std::sqrt(std::numbers::pi * kIsoN0Cpm * kIsoN0Cpm * gd_n0_m3 / (2.0 * kIsoBandLowCpm));
}

Iso8608Road::Iso8608Road(const Iso8608Params& params) : p_(params) {
  throw_if_problems(p_.validate(), "invalid iso8608 road");
  gd_n0_m3_ = iso8608_gd_n0(p_.iso_class);
  period_m_ = std::max(p_.speed_mps * p_.duration_s, kIsoMinPeriodM);

  std::size_t m = 1;
  while (static_cast<double>(m) * kIsoMaxGridStepM < period_m_) m <<= 1;
  h_m_ = period_m_ / static_cast<double>(m);
  inv_h_ = 1.0 / h_m_;
  mask_ = m - 1;

  // Bands k Δn, Δn = 1/L, whose interval [(k-½)Δn, (k+½)Δn] meets [n1, n2].
  const double dn = 1.0 / period_m_;
  const auto k_lo = static_cast<std::size_t>(std::floor(kIsoBandLowCpm * period_m_ - 0.5)) + 1;
  const auto k_hi = static_cast<std::size_t>(std::ceil(kIsoBandHighCpm * period_m_ + 0.5)) - 1;
  std::mt19937_64 gen(p_.seed);
  std::vector<Complex> spec_z(m, Complex(0.0, 0.0));
  std::vector<Complex> spec_s(m, Complex(0.0, 0.0));
  bands_.reserve(k_hi - k_lo + 1);
  variance_m2_ = 0.0;
  for (std::size_t k = k_lo; k <= k_hi; ++k) {
    const double kd = static_cast<double>(k);
    const double lo = std::max(kIsoBandLowCpm, (kd - 0.5) * dn);
    const double hi = std::min(kIsoBandHighCpm, (kd + 0.5) * dn);
    if (!(hi > lo)) continue;
    const double power = iso8608_band_variance(gd_n0_m3_, lo, hi);
    const double a = std::sqrt(2.0 * power);
    const double phase = 2.0 * std::numbers::pi * unit_uniform(gen);
    const double n = kd * dn;
    bands_.push_back({n, a, phase});
    variance_m2_ += 0.5 * a * a;
    const Complex c = std::polar(a, phase);
    spec_z[k] = c;
    // d/dx of Re(c e^{2πi n x}) is Re(c · i 2π n e^{...}); times h for the grid tangent.
    spec_s[k] = c * Complex(0.0, 2.0 * std::numbers::pi * n * h_m_);
  }
  inverse_fft(spec_z);
  inverse_fft(spec_s);
  nodes_.resize(m);
  for (std::size_t j = 0; j < m; ++j) nodes_[j] = {spec_z[j].real(), spec_s[j].real()};
}

RoadPoint Iso8608Road::sample_distance(double x_m) const {
  const double size = static_cast<double>(nodes_.size());
  double u = x_m * inv_h_;
  u -= std::floor(u / size) * size;  // wrap into [0, M)
  if (!(u >= 0.0)) u = 0.0;          // also catches NaN
  if (u >= size) u -= size;
  const auto j = static_cast<std::size_t>(u);
  const double s = u - static_cast<double>(j);
  const Node& a = nodes_[j & mask_];
  const Node& b = nodes_[(j + 1) & mask_];
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double z = (2.0 * s3 - 3.0 * s2 + 1.0) * a.z_m + (s3 - 2.0 * s2 + s) * a.slope_m +
                   (-2.0 * s3 + 3.0 * s2) * b.z_m + (s3 - s2) * b.slope_m;
  const double dz_du = (6.0 * s2 - 6.0 * s) * (a.z_m - b.z_m) +
                       (3.0 * s2 - 4.0 * s + 1.0) * a.slope_m + (3.0 * s2 - 2.0 * s) * b.slope_m;
  return {z, dz_du * inv_h_};
}

RoadPoint Iso8608Road::sample(double t_s) const {
  const double tf = p_.fade_in_s;
  if (tf > 0.0 && !(t_s > 0.0)) return {0.0, 0.0};
  const RoadPoint q = sample_distance(p_.speed_mps * t_s);
  const double dz_dt = q.dz_r_mps * p_.speed_mps;
  if (tf > 0.0 && t_s < tf) {
    const double ph = std::numbers::pi * t_s / tf;
    const double w = 0.5 * (1.0 - std::cos(ph));
    const double dw = 0.5 * std::numbers::pi / tf * std::sin(ph);
    return {w * q.z_r_m, w * dz_dt + dw * q.z_r_m};
  }
  return {q.z_r_m, dz_dt};
}

std::string Iso8608Road::describe() const {
  return "iso8608 class " + std::string(1, p_.iso_class) + " (Gd(n0) = " +
         format_value(gd_n0_m3_ * 1e6) + "e-6 m^3), v = " + format_value(p_.speed_mps) +
         " m/s, seed " + std::to_string(p_.seed) + ", " + std::to_string(bands_.size()) +
         " bands 0.011-2.83 cycles/m, period " + format_value(period_m_) + " m, sigma " +
         format_value(std::round(std::sqrt(variance_m2_) * 1e5) / 100.0) + " mm, fade-in " +
         format_value(p_.fade_in_s) + " s";
}

}  // namespace hil::road
