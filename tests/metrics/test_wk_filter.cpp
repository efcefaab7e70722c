// Wk weighting: the analytic function against the ISO 2631-1 table, the
// discrete filter against the analytic magnitude, steady-state sine response.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "alloc_counter.h"
#include "hil/metrics/wk_filter.h"

namespace hil::metrics {
namespace {

/// ISO 2631-1:1997 Table 3, weighting Wk (factor, not ×1000), one-third octaves.
const std::vector<std::pair<double, double>> kIsoWkTable = {
    {0.1, 0.0312}, {0.125, 0.0486}, {0.16, 0.0790}, {0.2, 0.121},   {0.25, 0.182},
    {0.315, 0.263}, {0.4, 0.352},   {0.5, 0.418},   {0.63, 0.459},  {0.8, 0.477},
    {1.0, 0.482},   {1.25, 0.484},  {1.6, 0.494},   {2.0, 0.531},   {2.5, 0.631},
    {3.15, 0.804},  {4.0, 0.967},   {5.0, 1.039},   {6.3, 1.054},   {8.0, 1.036},
    {10.0, 0.988},  {12.5, 0.902},  {16.0, 0.768},  {20.0, 0.636},  {25.0, 0.513},
    {31.5, 0.405},  {40.0, 0.314},  {50.0, 0.246},  {63.0, 0.186},  {80.0, 0.132},
    {100.0, 0.0887}, {125.0, 0.0540}, {160.0, 0.0285}, {200.0, 0.0152}, {250.0, 0.0079},
    {315.0, 0.00398}, {400.0, 0.00195},
};

/// One-third-octave centre frequencies 0.5-80 Hz.
const std::vector<double> kThirds = {0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3,
                                     8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0};

TEST(WkAnalytic, ReproducesTheIsoTable) {
  // Tolerance 0.5 %: the table is printed to 3 significant figures (±0.4 % at 0.132).
  double worst = 0.0;
  for (const auto& [f, w] : kIsoWkTable) {
    const double rel = wk_magnitude(f) / w - 1.0;
    worst = std::max(worst, std::abs(rel));
    EXPECT_NEAR(rel, 0.0, 0.005) << f << " Hz: " << wk_magnitude(f) << " vs " << w;
  }
  std::printf("[ wk ] analytic vs ISO 2631-1 table, 0.1-400 Hz: worst %.3f %%\n", 100.0 * worst);
  // The landmarks: ~0.482 at 1 Hz, ~1.04-1.05 at 5-6.3 Hz, 0.636 at 20 Hz.
  EXPECT_NEAR(wk_magnitude(1.0), 0.482, 0.002);
  EXPECT_NEAR(wk_magnitude(5.0), 1.039, 0.004);
  EXPECT_NEAR(wk_magnitude(6.3), 1.054, 0.004);
  EXPECT_NEAR(wk_magnitude(20.0), 0.636, 0.003);
  // Asymptotes: high-pass at 0 Hz, the upward step's (f5/f6)² plateau in 0.8-1.6 Hz.
  EXPECT_NEAR(wk_magnitude(0.0), 0.0, 1e-15);
  EXPECT_NEAR(wk_magnitude(1.0) / (kWkF5Hz * kWkF5Hz / (kWkF6Hz * kWkF6Hz)), 0.964, 0.01);
}

TEST(WkFilter, DiscreteMagnitudeWithinOnePercentBelowTenthOfSampleRate) {
  for (double fs : {200.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0, 40000.0}) {
    const WkFilter wk(fs);
    double worst = 0.0;
    double worst_f = 0.0;
    for (double f : kThirds) {
      if (f >= fs / 10.0) continue;
      const double rel = wk.magnitude(f) / wk_magnitude(f) - 1.0;
      if (std::abs(rel) > worst) {
        worst = std::abs(rel);
        worst_f = f;
      }
      EXPECT_NEAR(rel, 0.0, 0.01) << "fs " << fs << " Hz, f " << f << " Hz";
    }
    std::printf("[ wk ] fs %6.0f Hz: worst |H_d|/|Wk| - 1 below fs/10 = %.3f %% at %.2f Hz\n", fs,
                100.0 * worst, worst_f);
  }
}

TEST(WkFilter, SteadySineResponse) {
  const double fs = 1000.0;
  const double amp = 1.5;
  const double f = 4.0;
  WkFilter wk(fs);
  const auto settle = static_cast<std::size_t>(20.0 * fs);
  const auto measure = static_cast<std::size_t>(20.0 * fs);  // 80 whole periods
  double sum2 = 0.0;
  for (std::size_t k = 0; k < settle + measure; ++k) {
    const double t = static_cast<double>(k) / fs;
    const double y = wk.step(amp * std::sin(2.0 * std::numbers::pi * f * t));
    if (k >= settle) sum2 += y * y;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(measure));
  EXPECT_NEAR(rms / (wk.magnitude(f) * amp / std::sqrt(2.0)), 1.0, 1e-3);
  EXPECT_NEAR(rms / (wk_magnitude(f) * amp / std::sqrt(2.0)), 1.0, 0.005);
  EXPECT_NEAR(rms, 0.967 * amp / std::sqrt(2.0), 0.01);  // table value at 4 Hz
}

TEST(WkFilter, RejectsDcAndResets) {
  WkFilter wk(1000.0);
  double y = 0.0;
  for (int k = 0; k < 60000; ++k) y = wk.step(9.81);  // gravity offset is weighted out
  EXPECT_NEAR(y, 0.0, 1e-6);
  wk.reset();
  EXPECT_EQ(wk.step(0.0), 0.0);
}

TEST(WkFilter, RejectsBadSampleRates) {
  for (double fs : {0.0, 50.0, -1000.0, 1e6, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      const WkFilter wk(fs);
      ADD_FAILURE() << "no throw for " << fs;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("metrics.sample_rate_hz"), std::string::npos);
    }
  }
}

TEST(WkFilter, StepDoesNotAllocate) {
  WkFilter wk(1000.0);
  double sink = 0.0;
  const std::size_t before = test::allocation_count();
  for (int k = 0; k < 10000; ++k) sink += wk.step(std::sin(0.01 * k));
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(ButterworthHighpass, CornerAndAsymptotes) {
  const double fs = 1000.0;
  const Biquad hp = butterworth_highpass(25.0, fs);
  EXPECT_NEAR(hp.magnitude(25.0, fs), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(hp.magnitude(fs / 2.0, fs), 1.0, 1e-12);
  EXPECT_NEAR(hp.magnitude(0.0, fs), 0.0, 1e-12);
  EXPECT_NEAR(hp.magnitude(2.5, fs), 0.01, 0.0005);  // -40 dB/decade
}

}  // namespace
}  // namespace hil::metrics
