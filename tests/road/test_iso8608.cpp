// ISO 8608 road: spectrum of the generated profile against Gd(n) (full-period
// DFT and Welch, both implemented here), variance against the analytic
// integral and the quoted σ figures, table against the direct sum,
// determinism, thread safety and the measured cost of a sample.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "alloc_counter.h"
#include "hil/road/iso8608.h"

namespace hil::road {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

/// Forward DFT X_k = Σ x_j exp(-2πi jk/N), recursive radix 2 (N a power of two).
void fft(std::vector<Complex>& a) {
  const std::size_t n = a.size();
  if (n == 1) return;
  std::vector<Complex> even(n / 2);
  std::vector<Complex> odd(n / 2);
  for (std::size_t i = 0; i < n / 2; ++i) {
    even[i] = a[2 * i];
    odd[i] = a[2 * i + 1];
  }
  fft(even);
  fft(odd);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const Complex t = std::polar(1.0, -2.0 * kPi * static_cast<double>(k) / static_cast<double>(n)) * odd[k];
    a[k] = even[k] + t;
    a[k + n / 2] = even[k] - t;
  }
}

Iso8608Params params(char cls, double speed, double duration, std::uint64_t seed, double fade) {
  Iso8608Params p;
  p.iso_class = cls;
  p.speed_mps = speed;
  p.duration_s = duration;
  p.seed = seed;
  p.fade_in_s = fade;
  return p;
}

/// z at distance x via the public time API.
double z_at(const Iso8608Road& r, double x) { return r.sample(x / r.params().speed_mps).z_r_m; }

/// ∫ Gd over [lo, hi] ∩ [n1, n2].
double gd_integral(double gd0, double lo, double hi) {
  lo = std::max(lo, kIsoBandLowCpm);
  hi = std::min(hi, kIsoBandHighCpm);
  return hi > lo ? iso8608_band_variance(gd0, lo, hi) : 0.0;
}

const std::vector<double> kOctaveEdges = {0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.28, 2.56};

TEST(Iso8608, ClassValues) {
  const double expected[] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(iso8608_gd_n0(static_cast<char>('A' + i)), expected[i] * 1e-6);
  }
  EXPECT_THROW((void)iso8608_gd_n0('I'), std::invalid_argument);
  EXPECT_DOUBLE_EQ(iso8608_gd(0.1, 256e-6), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608_gd(0.2, 256e-6), 64e-6);  // w = 2: a quarter per octave
}

TEST(Iso8608, BandLayout) {
  const Iso8608Road r(params('C', 20.0, 10.0, 1, 0.0));  // 200 m -> the 1000 m minimum
  EXPECT_DOUBLE_EQ(r.period_m(), 1000.0);
  ASSERT_EQ(r.bands().size(), 2820u);
  EXPECT_NEAR(r.bands().front().n_cpm, 0.011, 1e-12);
  EXPECT_NEAR(r.bands().back().n_cpm, 2.83, 1e-12);
  EXPECT_NEAR(r.bands()[1].n_cpm - r.bands()[0].n_cpm, 0.001, 1e-12);
  EXPECT_LE(r.grid_step_m(), kIsoMaxGridStepM);

  const Iso8608Road d{Iso8608Params{}};  // defaults: 20 m/s x 60 s
  EXPECT_DOUBLE_EQ(d.period_m(), 1200.0);
  EXPECT_EQ(d.bands().size(), 3384u);
  std::printf("[ iso8608 ] default: %zu bands, period %.0f m, grid %zu nodes of %.4f m\n",
              d.bands().size(), d.period_m(), d.grid_size(), d.grid_step_m());
}

TEST(Iso8608, PeriodicInDistance) {
  const Iso8608Road r(params('C', 20.0, 10.0, 3, 0.0));
  for (double x = 0.0; x < 50.0; x += 0.731) {
    EXPECT_NEAR(r.sample_distance(x).z_r_m, r.sample_distance(x + r.period_m()).z_r_m, 1e-12);
  }
}

TEST(Iso8608, VarianceAgainstAnalyticIntegralAndQuotedSigma) {
  for (char cls : {'A', 'C'}) {
    const Iso8608Road r(params(cls, 20.0, 10.0, 11, 0.0));
    const double gd0 = iso8608_gd_n0(cls);
    const double analytic = iso8608_band_variance(gd0, kIsoBandLowCpm, kIsoBandHighCpm);
    EXPECT_NEAR(analytic / gd0, 0.905557, 1e-6);  // 0.01 (1/0.011 - 1/2.83)
    // Σ a²/2 is the band integral exactly (by construction) ...
    EXPECT_NEAR(r.variance_m2() / analytic, 1.0, 1e-12);
    // ... while the literal ISO weights 2 Gd(n_k) Δn are the midpoint rule over
    // full bands: they integrate [n1 - Δn/2, n2 + Δn/2], 4.7 % more (the half
    // band below n1, where Gd is largest), and match that integral to 0.2 %.
    double literal = 0.0;
    for (const auto& b : r.bands()) literal += iso8608_gd(b.n_cpm, gd0) * 0.001;
    EXPECT_NEAR(literal / iso8608_band_variance(gd0, 0.0105, 2.8305), 1.0, 0.002);
    EXPECT_NEAR(literal / analytic, 1.047, 0.001);
    // The generated profile's variance over one period, sampled at 1.5 cm.
    const std::size_t n = 65536;
    double sum = 0.0;
    double sum2 = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double z = z_at(r, r.period_m() * static_cast<double>(j) / static_cast<double>(n));
      sum += z;
      sum2 += z * z;
    }
    const double mean = sum / static_cast<double>(n);
    const double var = sum2 / static_cast<double>(n) - mean * mean;
    EXPECT_NEAR(mean, 0.0, 1e-12);
    EXPECT_NEAR(var / analytic, 1.0, 1e-4);
    std::printf("[ iso8608 ] class %c: sigma %.3f mm (analytic %.3f mm), literal/integral %.5f,"
                " filtered-noise model %.2f mm\n",
                cls, 1e3 * std::sqrt(var), 1e3 * std::sqrt(analytic), literal / analytic,
                1e3 * iso8608_filtered_noise_sigma(gd0));
  }
  // Hand-computed σ of the band-limited power law.
  EXPECT_NEAR(std::sqrt(0.905557 * 16e-6), 3.8064e-3, 1e-7);
  EXPECT_NEAR(std::sqrt(Iso8608Road(params('A', 20, 10, 1, 0)).variance_m2()), 3.806e-3, 5e-6);
  EXPECT_NEAR(std::sqrt(Iso8608Road(params('C', 20, 10, 1, 0)).variance_m2()), 15.226e-3, 5e-6);
  // The quoted 4.78 mm (A) and 19.1 mm (C) are the filtered-white-noise model's ...
  EXPECT_NEAR(iso8608_filtered_noise_sigma(16e-6), 4.78e-3, 0.005e-3);
  EXPECT_NEAR(iso8608_filtered_noise_sigma(256e-6), 19.1e-3, 0.05e-3);
  // ... whose variance over 0 < n < ∞ is (π/2)(n0²/n00) Gd0 = 1.428 Gd0: the
  // superposition over [n1, n2] carries 63.4 % of it, σ ratio 0.796 for every class.
  for (char cls : {'A', 'C', 'H'}) {
    const Iso8608Road r(params(cls, 20.0, 10.0, 1, 0.0));
    const double ratio = std::sqrt(r.variance_m2()) / iso8608_filtered_noise_sigma(iso8608_gd_n0(cls));
    EXPECT_NEAR(ratio, 0.7963, 0.001) << cls;
  }
}

TEST(Iso8608, FullPeriodSpectrumMatchesGdInOctaveBands) {
  // One period sampled at 6.1 cm (Nyquist 8.2 cycles/m > n2): the DFT bins are
  // exactly the bands, so the periodogram reproduces the band powers.
  const Iso8608Road r(params('C', 20.0, 10.0, 7, 0.0));
  const double gd0 = r.gd_n0_m3();
  const std::size_t n = 16384;
  const double dn = 1.0 / r.period_m();
  std::vector<Complex> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    x[j] = z_at(r, r.period_m() * static_cast<double>(j) / static_cast<double>(n));
  }
  fft(x);
  const double nn = static_cast<double>(n);
  for (std::size_t b = 0; b + 1 < kOctaveEdges.size(); ++b) {
    const double lo = kOctaveEdges[b];
    const double hi = kOctaveEdges[b + 1];
    double power = 0.0;
    std::size_t k_min = n;
    std::size_t k_max = 0;
    std::size_t bins = 0;
    for (std::size_t k = 1; k < n / 2; ++k) {
      const double nk = static_cast<double>(k) * dn;
      if (nk < lo || nk >= hi) continue;
      const double psd = 2.0 * std::norm(x[k]) / (nn * nn) / dn;  // one-sided [m³]
      power += psd * dn;
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
      ++bins;
    }
    const double expected = gd_integral(gd0, (static_cast<double>(k_min) - 0.5) * dn,
                                        (static_cast<double>(k_max) + 0.5) * dn);
    EXPECT_NEAR(power / expected, 1.0, 0.01) << "octave " << lo << "-" << hi;
    // Band-mean PSD against Gd at the octave's geometric centre (equal for w = 2).
    const double mean_psd = power / (static_cast<double>(bins) * dn);
    const double gd_centre = iso8608_gd(std::sqrt(lo * hi), gd0);
    EXPECT_NEAR(mean_psd / gd_centre, 1.0, 0.05) << "octave " << lo << "-" << hi;
  }
}

TEST(Iso8608, WelchSpectrumMatchesGdInOctaveBands) {
  // Hann-windowed Welch over 10 km at 10 cm, segments of 409.6 m (not aligned
  // with the bands), 50 % overlap, 47 segments.
  const Iso8608Road r(params('D', 20.0, 500.0, 2024, 0.0));
  const double gd0 = r.gd_n0_m3();
  const double dx = 0.1;
  const std::size_t total = 100000;
  const std::size_t seg = 4096;
  const std::size_t hop = seg / 2;
  std::vector<double> z(total);
  for (std::size_t j = 0; j < total; ++j) z[j] = z_at(r, dx * static_cast<double>(j));
  std::vector<double> w(seg);
  double u = 0.0;
  for (std::size_t j = 0; j < seg; ++j) {
    w[j] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(j) / static_cast<double>(seg)));
    u += w[j] * w[j];
  }
  std::vector<double> psd(seg / 2, 0.0);
  std::size_t segments = 0;
  for (std::size_t start = 0; start + seg <= total; start += hop) {
    std::vector<Complex> x(seg);
    double mean = 0.0;
    for (std::size_t j = 0; j < seg; ++j) mean += z[start + j];
    mean /= static_cast<double>(seg);
    for (std::size_t j = 0; j < seg; ++j) x[j] = w[j] * (z[start + j] - mean);
    fft(x);
    for (std::size_t k = 1; k < seg / 2; ++k) psd[k] += 2.0 * std::norm(x[k]) * dx / u;
    ++segments;
  }
  EXPECT_EQ(segments, 47u);
  const double dn = 1.0 / (static_cast<double>(seg) * dx);
  for (std::size_t b = 1; b + 1 < kOctaveEdges.size(); ++b) {  // from 0.04 cycles/m
    const double lo = kOctaveEdges[b];
    const double hi = kOctaveEdges[b + 1];
    double power = 0.0;
    std::size_t k_min = seg;
    std::size_t k_max = 0;
    for (std::size_t k = 1; k < seg / 2; ++k) {
      const double nk = static_cast<double>(k) * dn;
      if (nk < lo || nk >= hi) continue;
      power += psd[k] / static_cast<double>(segments) * dn;
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
    }
    const double expected = gd_integral(gd0, (static_cast<double>(k_min) - 0.5) * dn,
                                        (static_cast<double>(k_max) + 0.5) * dn);
    std::printf("[ iso8608 ] Welch octave %.2f-%.2f cycles/m: measured/Gd %.4f\n", lo, hi,
                power / expected);
    EXPECT_NEAR(power / expected, 1.0, 0.05) << "octave " << lo << "-" << hi;
  }
}

TEST(Iso8608, TableMatchesTheDirectSum) {
  const Iso8608Road r(params('C', 20.0, 10.0, 5, 0.0));
  std::mt19937_64 g(99);
  std::uniform_real_distribution<double> ux(0.0, 2.0 * r.period_m());
  double dz_rms2 = 0.0;
  for (const auto& b : r.bands()) {
    const double k = 2.0 * kPi * b.n_cpm;
    dz_rms2 += 0.5 * b.amplitude_m * b.amplitude_m * k * k;
  }
  double max_err_z = 0.0;
  double max_err_dz = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double x = ux(g);
    double z = 0.0;
    double dz = 0.0;
    for (const auto& b : r.bands()) {
      const double ph = 2.0 * kPi * b.n_cpm * x + b.phase_rad;
      z += b.amplitude_m * std::cos(ph);
      dz -= b.amplitude_m * 2.0 * kPi * b.n_cpm * std::sin(ph);
    }
    const RoadPoint q = r.sample_distance(x);
    max_err_z = std::max(max_err_z, std::abs(q.z_r_m - z));
    max_err_dz = std::max(max_err_dz, std::abs(q.dz_r_mps - dz));
  }
  const double sigma = std::sqrt(r.variance_m2());
  std::printf("[ iso8608 ] table vs direct sum: max |z| error %.2e m (sigma %.2e m), "
              "max |dz/dx| error %.2e (rms %.2e)\n",
              max_err_z, sigma, max_err_dz, std::sqrt(dz_rms2));
  EXPECT_LT(max_err_z, 1e-5 * sigma);
  EXPECT_LT(max_err_dz, 1e-3 * std::sqrt(dz_rms2));
}

TEST(Iso8608, DerivativeIsTheDerivativeOfTheSample) {
  for (double fade : {0.0, 0.5}) {
    const Iso8608Road r(params('C', 25.0, 60.0, 8, fade));
    const double h = 1e-6;
    for (double t = 0.001; t < 3.0; t += 0.00731) {
      const double fd = (r.sample(t + h).z_r_m - r.sample(t - h).z_r_m) / (2.0 * h);
      EXPECT_NEAR(r.sample(t).dz_r_mps, fd, 2e-6) << "t = " << t << " fade " << fade;
    }
  }
}

TEST(Iso8608, FadeInStartsAtRest) {
  const Iso8608Road faded(params('E', 20.0, 60.0, 4, 0.5));
  const Iso8608Road raw(params('E', 20.0, 60.0, 4, 0.0));
  EXPECT_EQ(faded.sample(0.0).z_r_m, 0.0);
  EXPECT_EQ(faded.sample(0.0).dz_r_mps, 0.0);
  EXPECT_EQ(faded.sample(-3.0).z_r_m, 0.0);
  EXPECT_NEAR(faded.sample(1e-4).z_r_m, 0.0, 1e-9);
  EXPECT_NEAR(faded.sample(0.25).z_r_m, 0.5 * raw.sample(0.25).z_r_m, 1e-15);
  for (double t : {0.5, 0.7, 3.0}) {
    EXPECT_EQ(faded.sample(t).z_r_m, raw.sample(t).z_r_m);
    EXPECT_EQ(faded.sample(t).dz_r_mps, raw.sample(t).dz_r_mps);
  }
  // C¹ at the end of the fade.
  EXPECT_NEAR(faded.sample(0.5 - 1e-9).dz_r_mps, raw.sample(0.5).dz_r_mps, 1e-6);
  // Without fade-in the profile is defined for negative times as well (periodic).
  EXPECT_NE(raw.sample(-3.0).z_r_m, 0.0);
}

TEST(Iso8608, DeterministicBySeed) {
  const Iso8608Road a(params('C', 20.0, 60.0, 42, 0.5));
  const Iso8608Road b(params('C', 20.0, 60.0, 42, 0.5));
  const Iso8608Road c(params('C', 20.0, 60.0, 43, 0.5));
  int differ = 0;
  for (double t = 0.0; t < 60.0; t += 0.0123) {
    EXPECT_EQ(a.sample(t).z_r_m, b.sample(t).z_r_m);
    EXPECT_EQ(a.sample(t).dz_r_mps, b.sample(t).dz_r_mps);
    if (a.sample(t).z_r_m != c.sample(t).z_r_m) ++differ;
  }
  EXPECT_GT(differ, 4800);
  // The phase recipe: φ_k = 2π (g() >> 11) 2^-53 with g = std::mt19937_64(seed), in band order.
  std::mt19937_64 g(42);
  for (const auto& band : a.bands()) {
    EXPECT_EQ(band.phase_rad, 2.0 * kPi * (static_cast<double>(g() >> 11) * 0x1.0p-53));
  }
  // std::mt19937_64's first output for the default seed 5489 is fixed by the standard's
  // engine definition: the first phase of seed 5489 is therefore known in advance.
  const Iso8608Road d(params('C', 20.0, 10.0, 5489, 0.0));
  EXPECT_EQ(d.bands()[0].phase_rad,
            2.0 * kPi * (static_cast<double>(14514284786278117030ull >> 11) * 0x1.0p-53));
}

TEST(Iso8608, ThreadSafeSampling) {
  const Iso8608Road r(params('C', 20.0, 60.0, 9, 0.5));
  const std::size_t n = 100000;
  std::vector<double> ref(n);
  for (std::size_t i = 0; i < n; ++i) ref[i] = r.sample(1e-4 * static_cast<double>(i)).z_r_m;
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i * 7 + static_cast<std::size_t>(k) * 1000) % n;
        if (r.sample(1e-4 * static_cast<double>(j)).z_r_m != ref[j]) ++mismatches[static_cast<std::size_t>(k)];
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(Iso8608, SampleIsFastAndDoesNotAllocate) {
  using Clock = std::chrono::steady_clock;
  const auto c0 = Clock::now();
  const Iso8608Road r{Iso8608Params{}};
  const auto c1 = Clock::now();
  const std::size_t n = 4000000;  // 100 simulated seconds at 40 000 samples/s
  double sink = 0.0;
  const std::size_t allocs = test::allocation_count();
  const auto s0 = Clock::now();
  for (std::size_t i = 0; i < n; ++i) sink += r.sample(2.5e-5 * static_cast<double>(i)).dz_r_mps;
  const auto s1 = Clock::now();
  EXPECT_EQ(test::allocation_count(), allocs);
  // For comparison: the direct sum over all bands at one point.
  const std::size_t nd = 200;
  const auto d0 = Clock::now();
  for (std::size_t i = 0; i < nd; ++i) {
    const double x = 0.37 * static_cast<double>(i);
    for (const auto& b : r.bands()) sink += b.amplitude_m * std::cos(2.0 * kPi * b.n_cpm * x + b.phase_rad);
  }
  const auto d1 = Clock::now();
  const double build_ms = std::chrono::duration<double, std::milli>(c1 - c0).count();
  const double sample_ns = std::chrono::duration<double, std::nano>(s1 - s0).count() / static_cast<double>(n);
  const double direct_ns = std::chrono::duration<double, std::nano>(d1 - d0).count() / static_cast<double>(nd);
  std::printf("[ iso8608 ] construction %.1f ms; sample %.1f ns (%.1f ms per simulated second at "
              "40 kHz); direct sum %.0f ns per point (sink %g)\n",
              build_ms, sample_ns, sample_ns * 40000.0 * 1e-6, direct_ns, sink);
  EXPECT_LT(sample_ns, 1000.0);  // generous: a shared CI core; measured ~10-30 ns
}

}  // namespace
}  // namespace hil::road
