// RideMetrics against closed-form expectations: RMS of sines, Wk-weighted RMS,
// peaks, tyre load ratio, time at the force limit, the chattering index.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "alloc_counter.h"
#include "hil/metrics/ride_metrics.h"

namespace hil::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

/// Feed `seconds` of samples built by `make(t)` at fs.
RideSummary run(const MetricsParams& p, double seconds,
                const std::function<RideSample(double)>& make) {
  RideMetrics m(p);
  const auto n = static_cast<std::size_t>(std::llround(seconds * p.sample_rate_hz));
  for (std::size_t k = 0; k < n; ++k) m.add(make(static_cast<double>(k) / p.sample_rate_hz));
  return m.summary();
}

/// Chattering index of a command signal i(t) over `seconds`.
double chatter(const std::function<double(double)>& cmd, double seconds = 10.0,
               double fs = 1000.0) {
  MetricsParams p;
  p.sample_rate_hz = fs;
  return run(p, seconds, [&](double t) {
           RideSample s;
           s.t_s = t;
           s.i_sv_m = cmd(t);
           return s;
         }).chattering_index;
}

double sign(double v) { return v >= 0.0 ? 1.0 : -1.0; }

TEST(RideMetrics, RmsAndPeakOfAPureSine) {
  MetricsParams p;  // 1 kHz
  const double amp = 2.0;
  const auto r = run(p, 10.0, [&](double t) {
    RideSample s;
    s.t_s = t;
    s.body_accel_mps2 = amp * std::sin(2.0 * kPi * 2.5 * t);  // 400 samples per period
    s.z_s_m = 0.03 * std::cos(2.0 * kPi * 0.5 * t);
    return s;
  });
  EXPECT_EQ(r.samples, 10000u);
  EXPECT_DOUBLE_EQ(r.duration_s, 10.0);
  EXPECT_DOUBLE_EQ(r.t_first_s, 0.0);
  EXPECT_DOUBLE_EQ(r.t_last_s, 9.999);
  EXPECT_NEAR(r.rms_body_accel_mps2, amp / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.peak_body_accel_mps2, amp, 1e-9);
  EXPECT_NEAR(r.rms_z_s_m, 0.03 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.peak_z_s_m, 0.03, 1e-12);
}

TEST(RideMetrics, WkRmsOfASteady4HzSine) {
  MetricsParams p;
  const double amp = 1.0;
  const auto r = run(p, 120.0, [&](double t) {
    RideSample s;
    s.t_s = t;
    s.body_accel_mps2 = amp * std::sin(2.0 * kPi * 4.0 * t);
    return s;
  });
  const double expected = wk_magnitude(4.0) * amp / std::sqrt(2.0);
  std::printf("[ metrics ] Wk-RMS of 4 Hz sine over 120 s: %.5f vs |Wk(4)| A/sqrt2 = %.5f\n",
              r.rms_wk_body_accel_mps2, expected);
  // The filter starts at rest; its settling transient is included (< 0.1 % over 120 s).
  EXPECT_NEAR(r.rms_wk_body_accel_mps2 / expected, 1.0, 0.005);
  EXPECT_NEAR(r.rms_body_accel_mps2, amp / std::sqrt(2.0), 1e-9);
  // At 1 Hz the weighting halves the RMS (table: 0.482).
  const auto r1 = run(p, 120.0, [&](double t) {
    RideSample s;
    s.body_accel_mps2 = std::sin(2.0 * kPi * 1.0 * t);
    return s;
  });
  EXPECT_NEAR(r1.rms_wk_body_accel_mps2 / (0.482 / std::sqrt(2.0)), 1.0, 0.01);
}

TEST(RideMetrics, TravelTyreLoadAndForcePeaks) {
  MetricsParams p;
  p.force_limit_n = 5000.0;
  p.force_limit_fraction = 0.99;
  const auto r = run(p, 10.0, [&](double t) {
    RideSample s;
    s.t_s = t;
    s.z_s_m = 0.02 * std::sin(2.0 * kPi * t);
    s.z_u_m = 0.0;
    s.susp_travel_m = -0.07 * std::sin(2.0 * kPi * 2.0 * t);  // negative side larger by sign
    s.tyre_force_dyn_n = -3000.0 * std::sin(2.0 * kPi * 2.0 * t);
    s.tyre_load_static_n = 4000.0;
    s.f_a_n = 5000.0 * std::sin(2.0 * kPi * 1.0 * t);
    return s;
  });
  EXPECT_NEAR(r.max_susp_travel_m, 0.07, 1e-9);
  EXPECT_NEAR(r.peak_tyre_load_ratio, 0.75, 1e-9);
  EXPECT_NEAR(r.peak_f_a_n, 5000.0, 1e-6);
  ASSERT_TRUE(r.time_at_force_limit_s.has_value());
  // |sin| >= 0.99 for the fraction 1 - (2/π) asin(0.99) = 0.0901 of the time.
  const double expected = 10.0 * (1.0 - 2.0 / kPi * std::asin(0.99));
  EXPECT_NEAR(*r.time_at_force_limit_s, expected, 0.005);
}

TEST(RideMetrics, NoLimitNoTimeAtLimitAndStaticLoadGuard) {
  MetricsParams p;
  const auto r = run(p, 1.0, [&](double t) {
    RideSample s;
    s.t_s = t;
    s.tyre_force_dyn_n = 1000.0;
    s.tyre_load_static_n = t < 0.5 ? 0.0 : 2000.0;  // first half: no static load given
    return s;
  });
  EXPECT_FALSE(r.time_at_force_limit_s.has_value());
  EXPECT_DOUBLE_EQ(r.peak_tyre_load_ratio, 0.5);
  for (const auto& e : metric_entries(r)) EXPECT_NE(e.name, "time_at_force_limit_s");
}

TEST(RideMetrics, ChatteringIndexSmoothVersusSwitching) {
  const double smooth1 = chatter([](double t) { return 0.001 * std::sin(2.0 * kPi * 1.0 * t); });
  const double smooth5 = chatter([](double t) { return 0.001 * std::sin(2.0 * kPi * 5.0 * t); });
  const double alternating = chatter([](double t) {
    return (std::llround(t * 1000.0) % 2 == 0) ? 1e-3 : -1e-3;
  });
  const double square50 = chatter([](double t) { return 1e-3 * sign(std::sin(2.0 * kPi * 50.0 * t + 0.1)); });
  std::mt19937_64 g(1);
  std::vector<double> rnd(10000);
  for (auto& v : rnd) v = (g() & 1u) != 0 ? 1e-3 : -1e-3;
  const double random_sign = chatter([&](double t) {
    return rnd[static_cast<std::size_t>(std::llround(t * 1000.0)) % rnd.size()];
  });
  // A sliding-mode-like command: slow sine plus sign(s) switching of 10 % amplitude.
  const double smc = chatter([&](double t) {
    return 1e-3 * std::sin(2.0 * kPi * t) +
           rnd[static_cast<std::size_t>(std::llround(t * 1000.0)) % rnd.size()] * 0.1;
  });
  const double square1 = chatter([](double t) { return 1e-3 * sign(std::sin(2.0 * kPi * 1.0 * t + 0.1)); });
  std::printf("[ metrics ] chattering index: sine 1 Hz %.2e, sine 5 Hz %.2e, alternating %.3f, "
              "square 50 Hz %.3f, random sign %.3f, sine + 10 %% sign noise %.3f, square 1 Hz %.3f\n",
              smooth1, smooth5, alternating, square50, random_sign, smc, square1);
  EXPECT_LT(smooth1, 1e-4);
  EXPECT_LT(smooth5, 0.005);
  EXPECT_GT(alternating, 0.95);
  EXPECT_GT(square50, 0.9);
  EXPECT_GT(random_sign, 0.9);
  EXPECT_GT(smc, 0.005);  // the switching part carries ~1 % of the power, almost all above fc
  EXPECT_LT(square1, 0.1);  // a slow relay is not chattering
  EXPECT_EQ(chatter([](double) { return 0.002; }), 0.0);  // constant command
}

TEST(RideMetrics, ChatteringIndexIsScaleAndOffsetInvariant) {
  auto cmd = [](double t) {
    return std::sin(2.0 * kPi * 3.0 * t) + 0.2 * sign(std::sin(2.0 * kPi * 40.0 * t + 0.3));
  };
  const double base = chatter(cmd);
  const double scaled = chatter([&](double t) { return 1e-4 * cmd(t) + 0.0037; });
  const double scaled2 = chatter([&](double t) { return -250.0 * cmd(t) - 3.0; });
  EXPECT_GT(base, 0.01);
  EXPECT_NEAR(scaled / base, 1.0, 1e-6);
  EXPECT_NEAR(scaled2 / base, 1.0, 1e-6);
}

TEST(RideMetrics, EntriesListEveryFigureOnceWithUnits) {
  MetricsParams p;
  p.force_limit_n = 1000.0;
  const auto r = run(p, 1.0, [](double t) {
    RideSample s;
    s.t_s = t;
    s.body_accel_mps2 = 1.0;
    return s;
  });
  const auto entries = metric_entries(r);
  std::set<std::string> names;
  for (const auto& e : entries) {
    EXPECT_TRUE(names.insert(e.name).second) << "duplicate " << e.name;
    EXPECT_FALSE(e.unit.empty()) << e.name;
  }
  for (const char* n : {"rms_body_accel_mps2", "peak_body_accel_mps2", "rms_wk_body_accel_mps2",
                        "rms_z_s_m", "peak_z_s_m", "max_susp_travel_m", "peak_tyre_load_ratio",
                        "peak_f_a_n", "chattering_index", "time_at_force_limit_s", "duration_s",
                        "samples"}) {
    EXPECT_EQ(names.count(n), 1u) << n;
  }
  EXPECT_EQ(entries.front().name, "rms_body_accel_mps2");
  EXPECT_EQ(entries.front().unit, "m/s^2");
  EXPECT_DOUBLE_EQ(entries.front().value, 1.0);
}

TEST(RideMetrics, EmptyAndReset) {
  RideMetrics m{MetricsParams{}};
  const auto e = m.summary();
  EXPECT_EQ(e.samples, 0u);
  EXPECT_EQ(e.rms_body_accel_mps2, 0.0);
  EXPECT_EQ(e.chattering_index, 0.0);
  RideSample s;
  s.body_accel_mps2 = 3.0;
  m.add(s);
  EXPECT_EQ(m.summary().peak_body_accel_mps2, 3.0);
  m.reset();
  EXPECT_EQ(m.summary().samples, 0u);
  EXPECT_EQ(m.summary().peak_body_accel_mps2, 0.0);
}

TEST(RideMetrics, NonFiniteInputIsNotHidden) {
  RideMetrics m{MetricsParams{}};
  RideSample s;
  s.body_accel_mps2 = 1.0;
  m.add(s);
  s.body_accel_mps2 = std::numeric_limits<double>::quiet_NaN();
  m.add(s);
  s.body_accel_mps2 = 5.0;
  m.add(s);
  EXPECT_TRUE(std::isnan(m.summary().peak_body_accel_mps2));
  EXPECT_TRUE(std::isnan(m.summary().rms_body_accel_mps2));
}

TEST(MetricsParams, ValidateReportsEveryProblem) {
  MetricsParams p;
  p.sample_rate_hz = 10.0;
  p.force_limit_n = -1.0;
  p.force_limit_fraction = 0.0;
  p.chatter_cutoff_hz = std::numeric_limits<double>::quiet_NaN();
  const auto ps = p.validate();
  ASSERT_EQ(ps.size(), 4u);
  EXPECT_EQ(ps[0].key, "metrics.sample_rate_hz");
  EXPECT_EQ(ps[1].key, "metrics.force_limit_n");
  EXPECT_EQ(ps[2].key, "metrics.force_limit_fraction");
  EXPECT_EQ(ps[3].key, "metrics.chatter_cutoff_hz");
  MetricsParams q;
  q.chatter_cutoff_hz = 400.0;  // >= 0.4 fs at 1 kHz
  ASSERT_EQ(q.validate().size(), 1u);
  try {
    const RideMetrics m(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("metrics.sample_rate_hz = 10"), std::string::npos) << msg;
    EXPECT_NE(msg.find("metrics.force_limit_n = -1"), std::string::npos) << msg;
  }
  EXPECT_TRUE(MetricsParams{}.validate().empty());
}

TEST(RideMetrics, AddDoesNotAllocate) {
  RideMetrics m{MetricsParams{}};
  RideSample s;
  const std::size_t before = test::allocation_count();
  for (int k = 0; k < 10000; ++k) {
    s.t_s = 1e-3 * k;
    s.body_accel_mps2 = std::sin(s.t_s);
    s.i_sv_m = std::cos(s.t_s);
    m.add(s);
  }
  EXPECT_EQ(test::allocation_count(), before);
}

}  // namespace
}  // namespace hil::metrics
