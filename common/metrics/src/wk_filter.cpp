// ISO 2631-1 Wk weighting: analytic response and magnitude-matched biquads.
#include "hil/metrics/wk_filter.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hil::metrics {

namespace {

using Complex = std::complex<double>;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// H(s) = (b[0] s² + b[1] s + b[2]) / (a[0] s² + a[1] s + a[2]).
struct AnalogSection {
  std::array<double, 3> b;
  std::array<double, 3> a;
  double fc_hz;  ///< characteristic frequency, the middle match point
};

std::array<AnalogSection, 4> wk_sections() {
  const double w1 = kTwoPi * kWkF1Hz;
  const double w2 = kTwoPi * kWkF2Hz;
  const double w3 = kTwoPi * kWkF3Hz;
  const double w4 = kTwoPi * kWkF4Hz;
  const double w5 = kTwoPi * kWkF5Hz;
  const double w6 = kTwoPi * kWkF6Hz;
  return {{
      {{1.0, 0.0, 0.0}, {1.0, w1 / kWkQ1, w1 * w1}, kWkF1Hz},
      {{0.0, 0.0, w2 * w2}, {1.0, w2 / kWkQ1, w2 * w2}, kWkF2Hz},
      {{0.0, 1.0 / w3, 1.0}, {1.0 / (w4 * w4), 1.0 / (kWkQ4 * w4), 1.0}, kWkF4Hz},
      {{1.0, w5 / kWkQ5, w5 * w5}, {1.0, w6 / kWkQ6, w6 * w6}, std::sqrt(kWkF5Hz * kWkF6Hz)},
  }};
}

Complex eval_analog(const AnalogSection& sec, double f_hz) {
  const Complex s(0.0, kTwoPi * f_hz);
  return (sec.b[0] * s * s + sec.b[1] * s + sec.b[2]) / (sec.a[0] * s * s + sec.a[1] * s + sec.a[2]);
}

/// |c0 + c1 z^-1 + c2 z^-2|² at z = e^{jω}.
double poly_mag2(double c0, double c1, double c2, double omega) {
  const Complex zi = std::polar(1.0, -omega);
  return std::norm(c0 + c1 * zi + c2 * zi * zi);
}

Biquad bilinear(const AnalogSection& sec, double fs_hz, double fp_hz) {
  const double wp = kTwoPi * fp_hz;
  const double k = wp / std::tan(wp / (2.0 * fs_hz));
  auto map = [k](const std::array<double, 3>& c) {
    return std::array<double, 3>{c[0] * k * k + c[1] * k + c[2], 2.0 * (c[2] - c[0] * k * k),
                                 c[0] * k * k - c[1] * k + c[2]};
  };
  const auto bn = map(sec.b);
  const auto an = map(sec.a);
  return {bn[0] / an[0], bn[1] / an[0], bn[2] / an[0], an[1] / an[0], an[2] / an[0]};
}

Biquad matched(const AnalogSection& sec, double fs_hz) {
  const double t = 1.0 / fs_hz;
  // Poles: roots of a0 s² + a1 s + a2, mapped by z = exp(s T).
  const Complex disc = std::sqrt(Complex(sec.a[1] * sec.a[1] - 4.0 * sec.a[0] * sec.a[2], 0.0));
  const Complex r1 = (-sec.a[1] + disc) / (2.0 * sec.a[0]);
  const Complex r2 = (-sec.a[1] - disc) / (2.0 * sec.a[0]);
  const Complex p1 = std::exp(r1 * t);
  const Complex p2 = std::exp(r2 * t);
  const double a1 = -(p1 + p2).real();
  const double a2 = (p1 * p2).real();

  const double fm = std::min(sec.fc_hz, fs_hz / 4.0);
  const double wm = kTwoPi * fm / fs_hz;
  const double am2 = poly_mag2(1.0, a1, a2, wm);
  const double hm2 = std::norm(eval_analog(sec, fm));

  if (sec.b[1] == 0.0 && sec.b[2] == 0.0) {
    // Double zero at s = 0: keep it at z = 1, b = g (1, -2, 1), match at fm.
    const double g = std::sqrt(hm2 * am2 / poly_mag2(1.0, -2.0, 1.0, wm));
    return {g, -2.0 * g, g, a1, a2};
  }

  // |B|² = B0 φ0 + B1 φ1 + B2 φ2, φ1 = sin²(ω/2), φ0 = 1 - φ1, φ2 = 4 φ0 φ1.
  const double a_dc = 1.0 + a1 + a2;
  const double a_ny = 1.0 - a1 + a2;
  const double h0 = std::abs(eval_analog(sec, 0.0));
  const double hn = std::abs(eval_analog(sec, fs_hz / 2.0));
  const double sb0 = h0 * std::abs(a_dc);  // sqrt(B0) = |b0 + b1 + b2|
  const double sb1 = hn * std::abs(a_ny);  // sqrt(B1) = |b0 - b1 + b2|
  const double phi1 = std::sin(wm / 2.0) * std::sin(wm / 2.0);
  const double phi0 = 1.0 - phi1;
  const double phi2 = 4.0 * phi0 * phi1;
  const double b2c = (hm2 * am2 - sb0 * sb0 * phi0 - sb1 * sb1 * phi1) / phi2;
  const double w = 0.5 * (sb0 + sb1);
  double d = w * w + b2c;
  if (d < 0.0) {
    if (d < -1e-9 * w * w) return bilinear(sec, fs_hz, fm);  // no real numerator
    d = 0.0;
  }
  const double b0 = 0.5 * (w + std::sqrt(d));
  const double b1 = 0.5 * (sb0 - sb1);
  const double b2 = -b2c / (4.0 * b0);
  return {b0, b1, b2, a1, a2};
}

std::string fmt(double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

}  // namespace

std::complex<double> wk_response(double f_hz) {
  Complex h(1.0, 0.0);
  for (const auto& sec : wk_sections()) h *= eval_analog(sec, f_hz);
  return h;
}

double wk_magnitude(double f_hz) { return std::abs(wk_response(f_hz)); }

double Biquad::magnitude(double f_hz, double sample_rate_hz) const {
  const double w = kTwoPi * f_hz / sample_rate_hz;
  return std::sqrt(poly_mag2(b0, b1, b2, w) / poly_mag2(1.0, a1, a2, w));
}

Biquad butterworth_highpass(double fc_hz, double sample_rate_hz) {
  const double wc = kTwoPi * fc_hz;
  const AnalogSection hp{{1.0, 0.0, 0.0}, {1.0, wc * std::numbers::sqrt2, wc * wc}, fc_hz};
  return bilinear(hp, sample_rate_hz, fc_hz);
}

WkFilter::WkFilter(double sample_rate_hz) : fs_hz_(sample_rate_hz) {
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz < kWkMinSampleRateHz ||
      sample_rate_hz > kWkMaxSampleRateHz) {
    throw std::invalid_argument("metrics.sample_rate_hz = " + fmt(sample_rate_hz) +
                                ": must be within [100, 100000] Hz for the Wk filter");
  }
  const auto analog = wk_sections();
  for (std::size_t i = 0; i < analog.size(); ++i) sec_[i] = matched(analog[i], fs_hz_);
}

double WkFilter::step(double accel_mps2) noexcept {
  double x = accel_mps2;
  for (std::size_t i = 0; i < sec_.size(); ++i) {
    const Biquad& q = sec_[i];
    auto& s = state_[i];
    const double y = q.b0 * x + s[0];
    s[0] = q.b1 * x - q.a1 * y + s[1];
    s[1] = q.b2 * x - q.a2 * y;
    x = y;
  }
  return x;
}

void WkFilter::reset() noexcept { state_ = {}; }

double WkFilter::magnitude(double f_hz) const {
  double m = 1.0;
  for (const auto& q : sec_) m *= q.magnitude(f_hz, fs_hz_);
  return m;
}

}  // namespace hil::metrics
