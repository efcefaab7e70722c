#pragma once
/// @file wk_filter.h
/// ISO 2631-1 frequency weighting Wk (vertical whole-body vibration, seated),
/// analytic and as a discrete-time filter.
///
/// Continuous weighting (ISO 2631-1:1997 Annex A, parameters as ISO 8041 Table 3.1,
/// gain K = 1), s = j 2π f, ω_i = 2π f_i:
///
///   band-limiting high-pass  H_h = s² / (s² + ω1 s / Q1 + ω1²)           f1 = 0.4 Hz,  Q1 = 1/√2
///   band-limiting low-pass   H_l = ω2² / (s² + ω2 s / Q2 + ω2²)          f2 = 100 Hz,  Q2 = 1/√2
///   a-v transition           H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²) f3 = f4 = 12.5 Hz, Q4 = 0.63
///   upward step              H_s = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)
///                                                        f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91
///   Wk = H_h · H_l · H_t · H_s
///
/// The upward step rises from (f5/f6)² ≈ 0.50 at low frequency to 1: it is this
/// factor that gives the tabulated Wk = 0.482 at 1 Hz, 1.039 at 5 Hz, 0.636 at
/// 20 Hz (ISO 2631-1 Table 3). The analytic function reproduces the table's
/// 0.5-80 Hz one-third-octave values within 0.3 % (tests/metrics).
///
/// Discretisation (one biquad per factor, direct form II transposed). The
/// bilinear transform, even pre-warped per section, is 1.4 % off at 80 Hz for
/// fs = 1 kHz (the a-v transition's 1/f slope is compressed by the frequency
/// warping), so the sections are designed by magnitude matching instead
/// (M. Vicanek, "Matched second order digital filters", 2016):
/// - poles: exact pole mapping z = exp(s_p T) of the analog poles (stable for any fs);
/// - numerator: the unique minimum-phase b0, b1, b2 whose |B/A|² equals the
///   analog |H|² at 0 Hz, at the section's characteristic frequency
///   f_c (capped at fs/4: f1, f2, f4 and sqrt(f5 f6) resp.) and at fs/2;
///   a numerator with a double zero at s = 0 (the high-pass) keeps it at z = 1
///   and is matched at f_c only;
/// - if no real numerator exists (never for Wk at 100 Hz..100 kHz) the section
///   falls back to the bilinear transform pre-warped at f_c.
/// Measured: |H_d| within 0.8 % of |Wk| at every one-third-octave frequency
/// 0.5-80 Hz below fs/10 for fs = 1 kHz, 0.2 % at 2 kHz, < 0.01 % at 10 kHz.
/// Phase is not matched (irrelevant to the weighted RMS).
///
/// Lifecycle: construct (designs, may throw) → step() once per sample
/// (real-time safe: no allocation, no throw) → reset() to start again at rest.

#include <array>
#include <complex>

namespace hil::metrics {

inline constexpr double kWkF1Hz = 0.4;
inline constexpr double kWkF2Hz = 100.0;
inline constexpr double kWkQ1 = 0.70710678118654752;  ///< = Q2 = 1/√2
inline constexpr double kWkF3Hz = 12.5;
inline constexpr double kWkF4Hz = 12.5;
inline constexpr double kWkQ4 = 0.63;
inline constexpr double kWkF5Hz = 2.37;
inline constexpr double kWkQ5 = 0.91;
inline constexpr double kWkF6Hz = 3.35;
inline constexpr double kWkQ6 = 0.91;

inline constexpr double kWkMinSampleRateHz = 100.0;
inline constexpr double kWkMaxSampleRateHz = 100000.0;

/// Analytic Wk(j 2π f) (complex), f >= 0 [Hz].
std::complex<double> wk_response(double f_hz);
/// |Wk(j 2π f)|.
double wk_magnitude(double f_hz);

/// y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2].
struct Biquad {
  double b0 = 1.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
  /// |H(e^{jω})| at ω = 2π f / fs.
  double magnitude(double f_hz, double sample_rate_hz) const;
};

/// Second-order Butterworth high-pass at fc by the bilinear transform
/// pre-warped at fc (used by RideMetrics for the chattering index).
/// Requires 0 < fc < fs/2.
Biquad butterworth_highpass(double fc_hz, double sample_rate_hz);

/// Stateful discrete Wk filter at a fixed sample rate.
class WkFilter {
 public:
  /// @throws std::invalid_argument ("metrics.sample_rate_hz = ...: why") unless
  ///         100 Hz <= sample_rate_hz <= 100 kHz.
  explicit WkFilter(double sample_rate_hz);

  /// Filter one sample of vertical acceleration [m/s²]; returns the weighted
  /// acceleration [m/s²]. Real-time safe.
  double step(double accel_mps2) noexcept;
  /// Back to rest (all states 0).
  void reset() noexcept;

  /// Discrete magnitude |H_d(e^{j 2π f / fs})| of the designed cascade.
  double magnitude(double f_hz) const;
  double sample_rate_hz() const { return fs_hz_; }
  /// The four sections in order h, l, t, s.
  const std::array<Biquad, 4>& sections() const { return sec_; }

 private:
  double fs_hz_;
  std::array<Biquad, 4> sec_{};
  std::array<std::array<double, 2>, 4> state_{};
};

}  // namespace hil::metrics
