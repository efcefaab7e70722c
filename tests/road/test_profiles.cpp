// Analytic roads against independent expectations: eq. (38) values and jump
// sizes, derivatives against central finite differences, bump area by quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "alloc_counter.h"
#include "hil/road/profiles.h"

namespace hil::road {
namespace {

constexpr double kEps = 1e-9;  // "just before" a jump [s]

/// Central difference of z_r, step h [s].
double central_dz(const Road& r, double t, double h = 1e-6) {
  return (r.sample(t + h).z_r_m - r.sample(t - h).z_r_m) / (2.0 * h);
}

bool near_any(double t, const std::vector<double>& points, double margin) {
  for (double p : points) {
    if (std::abs(t - p) < margin) return true;
  }
  return false;
}

/// Composite Simpson over [a, b] with n (even) intervals.
template <typename F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 == 1 ? 4.0 : 2.0);
  return s * h / 3.0;
}

TEST(Paper1Road, ValuesOfEq38) {
  const Paper1Road r;
  // Hand-computed: -0.05 sin(1) and 0.05 sin(5.5).
  EXPECT_NEAR(r.sample(1.0).z_r_m, -0.042073549240395, 1e-12);
  EXPECT_NEAR(r.sample(5.5).z_r_m, -0.035277016278520, 1e-12);
  EXPECT_NEAR(r.sample(1.0).dz_r_mps, -0.05 * std::cos(1.0), 1e-15);
  EXPECT_NEAR(r.sample(5.5).dz_r_mps, 0.05 * std::cos(5.5), 1e-15);
  for (double t : {-1.0, 0.0, 0.29, 1.81, 3.0, 4.79, 6.31, 7.0, 100.0}) {
    EXPECT_EQ(r.sample(t).z_r_m, 0.0) << "t = " << t;
    EXPECT_EQ(r.sample(t).dz_r_mps, 0.0) << "t = " << t;
  }
  // Closed ends: the piece's value at its end points.
  EXPECT_NEAR(r.sample(0.3).z_r_m, -0.014776010333067, 1e-12);
  EXPECT_NEAR(r.sample(1.8).z_r_m, -0.048692381543910, 1e-12);
  EXPECT_NEAR(r.sample(4.8).z_r_m, -0.049808230441792, 1e-12);
  EXPECT_NEAR(r.sample(6.3).z_r_m, 0.000840695024217, 1e-12);
}

TEST(Paper1Road, JumpSizesMatchTheNotes) {
  const Paper1Road r;
  const double j03 = r.sample(0.3).z_r_m - r.sample(0.3 - kEps).z_r_m;
  const double j18 = r.sample(1.8 + kEps).z_r_m - r.sample(1.8).z_r_m;
  const double j48 = r.sample(4.8).z_r_m - r.sample(4.8 - kEps).z_r_m;
  // To 0.1 mm: 14.8, 48.7, 49.8 mm ...
  EXPECT_NEAR(std::abs(j03), 0.0148, 0.5e-4);
  EXPECT_NEAR(std::abs(j18), 0.0487, 0.5e-4);
  EXPECT_NEAR(std::abs(j48), 0.0498, 0.5e-4);
  // ... which the notes round to 1.5, 4.9 and 5.0 cm.
  EXPECT_NEAR(std::abs(j03), 0.015, 0.5e-3);
  EXPECT_NEAR(std::abs(j18), 0.049, 0.5e-3);
  EXPECT_NEAR(std::abs(j48), 0.050, 0.5e-3);
  // Directions: down at 0.3 and 4.8, up at 1.8.
  EXPECT_LT(j03, 0.0);
  EXPECT_GT(j18, 0.0);
  EXPECT_LT(j48, 0.0);
}

TEST(Paper1Road, DerivativeMatchesFiniteDifferencesAwayFromJumps) {
  const Paper1Road r;
  const std::vector<double> jumps = {0.3, 1.8, 4.8, 6.3};
  int checked = 0;
  for (double t = 0.0; t <= 7.0; t += 0.01) {
    if (near_any(t, jumps, 1e-3)) continue;
    EXPECT_NEAR(r.sample(t).dz_r_mps, central_dz(r, t), 1e-8) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 690);
}

TEST(StepRoad, DefaultsAndShape) {
  const StepRoad r(StepParams{});
  EXPECT_EQ(r.sample(0.0).z_r_m, 0.0);
  EXPECT_EQ(r.sample(1.0 - kEps).z_r_m, 0.0);
  EXPECT_EQ(r.sample(1.0).z_r_m, 0.10);
  EXPECT_EQ(r.sample(7.0).z_r_m, 0.10);
  for (double t : {0.0, 0.999, 1.0, 1.5, 10.0}) EXPECT_EQ(r.sample(t).dz_r_mps, 0.0);
  const StepRoad r2(StepParams{-0.03, 2.5});
  EXPECT_EQ(r2.sample(2.4).z_r_m, 0.0);
  EXPECT_EQ(r2.sample(2.5).z_r_m, -0.03);
  EXPECT_NE(r2.describe().find("step"), std::string::npos);
}

TEST(BumpRoad, PeakAtMiddleAreaAndDerivative) {
  const BumpParams p{};  // 5 cm, 0.5 s, from 1 s
  const BumpRoad r(p);
  EXPECT_EQ(r.sample(0.99).z_r_m, 0.0);
  EXPECT_NEAR(r.sample(1.0).z_r_m, 0.0, 1e-15);
  EXPECT_NEAR(r.sample(1.25).z_r_m, 0.05, 1e-15);  // peak h at t0 + T/2
  EXPECT_NEAR(r.sample(1.5).z_r_m, 0.0, 1e-15);
  EXPECT_EQ(r.sample(1.51).z_r_m, 0.0);
  EXPECT_NEAR(r.sample(1.25).dz_r_mps, 0.0, 1e-12);
  // Maximum slope h π / T at the quarter points.
  EXPECT_NEAR(r.sample(1.125).dz_r_mps, 0.05 * std::numbers::pi / 0.5, 1e-12);
  // Area h T / 2 by Simpson quadrature (z is C¹, so Simpson is accurate).
  const double area = simpson([&](double t) { return r.sample(t).z_r_m; }, 0.9, 1.6, 7000);
  EXPECT_NEAR(area, 0.05 * 0.5 / 2.0, 1e-8);
  for (double t = 0.9; t <= 1.6; t += 0.003) {
    if (near_any(t, {1.0, 1.5}, 1e-4)) continue;
    EXPECT_NEAR(r.sample(t).dz_r_mps, central_dz(r, t), 1e-7) << "t = " << t;
  }
  // Other parameters: 2 cm over 0.2 s from 3 s.
  const BumpRoad r2(BumpParams{0.02, 0.2, 3.0});
  EXPECT_NEAR(r2.sample(3.1).z_r_m, 0.02, 1e-15);
  const double area2 = simpson([&](double t) { return r2.sample(t).z_r_m; }, 3.0, 3.2, 2000);
  EXPECT_NEAR(area2, 0.02 * 0.2 / 2.0, 1e-10);
}

TEST(SineRoad, ValuesStartAndDerivative) {
  const SineParams p{0.02, 2.0, 0.0, 0.5};
  const SineRoad r(p);
  EXPECT_EQ(r.sample(0.49).z_r_m, 0.0);
  EXPECT_EQ(r.sample(0.49).dz_r_mps, 0.0);
  EXPECT_NEAR(r.sample(0.5).z_r_m, 0.0, 1e-15);
  EXPECT_NEAR(r.sample(0.625).z_r_m, 0.02, 1e-15);  // quarter period of 2 Hz
  EXPECT_NEAR(r.sample(0.5).dz_r_mps, 0.02 * 2.0 * std::numbers::pi * 2.0, 1e-12);
  for (double t = 0.6; t < 3.0; t += 0.01) {
    EXPECT_NEAR(r.sample(t).dz_r_mps, central_dz(r, t), 1e-8) << "t = " << t;
  }
  // Phase π/2 starts at the crest.
  const SineRoad r2(SineParams{0.01, 1.0, std::numbers::pi / 2.0, 0.0});
  EXPECT_NEAR(r2.sample(0.0).z_r_m, 0.01, 1e-15);
  EXPECT_NEAR(r2.sample(0.5).z_r_m, -0.01, 1e-15);
}

TEST(AnalyticRoads, SampleDoesNotAllocate) {
  const Paper1Road a;
  const StepRoad b(StepParams{});
  const BumpRoad c(BumpParams{});
  const SineRoad d(SineParams{});
  const std::vector<const Road*> roads = {&a, &b, &c, &d};
  double sink = 0.0;
  const std::size_t before = test::allocation_count();
  for (const Road* r : roads) {
    for (double t = 0.0; t < 7.0; t += 0.001) sink += r->sample(t).z_r_m;
  }
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hil::road
