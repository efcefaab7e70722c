// Analytic roads against independent expectations: eq. (38) values and jump
// sizes, derivatives against central finite differences, bump area by quadrature.
#include <gtest/gtest.h>

#include <algorithm>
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

/// Every instant of `grid`, sampled by the plant's chunked call and one by one.
struct GridSamples {
  std::vector<RoadPoint> chunked, direct;
  std::vector<double> t_s;
};

GridSamples sample_grid(const Road& road, const SubstepGrid& grid, int chunk) {
  GridSamples g;
  std::vector<RoadPoint> mid(static_cast<std::size_t>(chunk)), end(static_cast<std::size_t>(chunk));
  for (int k0 = 0; k0 < grid.n; k0 += chunk) {
    const int count = std::min(chunk, grid.n - k0);
    road.sample_substeps(grid, k0, count, mid.data(), end.data());
    for (int j = 0; j < count; ++j) {
      const int k = k0 + j;
      g.chunked.push_back(mid[static_cast<std::size_t>(j)]);
      g.chunked.push_back(end[static_cast<std::size_t>(j)]);
      g.direct.push_back(road.sample(grid.mid_s(k)));
      g.direct.push_back(road.sample(grid.end_s(k)));
      g.t_s.push_back(grid.mid_s(k));
      g.t_s.push_back(grid.end_s(k));
    }
  }
  return g;
}

TEST(SubstepGrid, TimesComeFromTheIndexAndTheLastIsTheEnd) {
  const SubstepGrid grid{0.3, 0.301, 10};
  EXPECT_NEAR(grid.h_s, 1e-4, 1e-18);
  EXPECT_EQ(grid.start_s(0), 0.3);
  EXPECT_EQ(grid.end_s(9), 0.301);  // exactly, not 0.3 + 10 h
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(grid.start_s(k), 0.3 + grid.h_s * k);
    EXPECT_EQ(grid.mid_s(k), grid.start_s(k) + 0.5 * grid.h_s);
    EXPECT_LT(grid.start_s(k), grid.mid_s(k));
    EXPECT_LT(grid.mid_s(k), grid.end_s(k));
  }
}

TEST(AnalyticRoads, SubstepSamplesAreTheSamplesAtTheGridInstants) {
  // The default implementation calls sample() at the same doubles: equal bit for bit.
  const StepRoad step(StepParams{});
  const BumpRoad bump(BumpParams{});
  const SineRoad sine(SineParams{});
  for (const Road* road : std::vector<const Road*>{&step, &bump, &sine}) {
    for (int k = 0; k < 2000; ++k) {
      const SubstepGrid grid{k * 1e-3, (k + 1) * 1e-3, 10};
      const GridSamples g = sample_grid(*road, grid, 16);
      for (std::size_t i = 0; i < g.direct.size(); ++i) {
        ASSERT_EQ(g.chunked[i].z_r_m, g.direct[i].z_r_m) << road->describe() << " t " << g.t_s[i];
        ASSERT_EQ(g.chunked[i].dz_r_mps, g.direct[i].dz_r_mps) << road->describe() << " t " << g.t_s[i];
      }
    }
  }
}

TEST(Paper1Road, SubstepSamplesAgreeWithSampleToRoundingAndExactlyAtEachEnd) {
  // Paper1Road rotates sin/cos from instant to instant instead of a sincos
  // each: within a few ulp of the 5 cm amplitude (1e-16 m scale) at every
  // grid instant of the 7 s run, for the rig's 10 sub-steps per 1 ms and for
  // an advance longer than a chunk (40 sub-steps in chunks of 16), and for
  // half-steps beyond the small-angle series (0.1 s in 2: the library's sin
  // and cos of h/2); the jumps
  // fall on the same instants (zero where sample() is zero), and the last
  // instant of every advance is sample() itself.
  const Paper1Road road;
  double worst_m = 0.0;
  for (const auto& [dt_s, n] : std::vector<std::pair<double, int>>{{1e-3, 10}, {4e-3, 40}, {1e-2, 7}, {0.1, 2}}) {
    const int advances = static_cast<int>(std::lround(7.0 / dt_s));
    for (int k = 0; k < advances; ++k) {
      const SubstepGrid grid{k * dt_s, (k + 1) * dt_s, n};
      const GridSamples g = sample_grid(road, grid, 16);
      for (std::size_t i = 0; i < g.direct.size(); ++i) {
        const RoadPoint& a = g.chunked[i];
        const RoadPoint& b = g.direct[i];
        ASSERT_EQ(a.z_r_m == 0.0, b.z_r_m == 0.0) << "t " << g.t_s[i];
        worst_m = std::max({worst_m, std::abs(a.z_r_m - b.z_r_m), std::abs(a.dz_r_mps - b.dz_r_mps)});
      }
      ASSERT_EQ(g.chunked.back().z_r_m, road.sample(grid.t_end_s).z_r_m);
      ASSERT_EQ(g.chunked.back().dz_r_mps, road.sample(grid.t_end_s).dz_r_mps);
    }
  }
  EXPECT_LE(worst_m, 2e-16);
  EXPECT_GT(worst_m, 0.0);  // it is the rotation, not sample() in disguise
}

TEST(AnalyticRoads, SubstepSamplingDoesNotAllocate) {
  const Paper1Road a;
  const SineRoad d(SineParams{});
  RoadPoint mid[16], end[16];
  const std::vector<const Road*> roads = {&a, &d};
  double sink = 0.0;
  const std::size_t before = test::allocation_count();
  for (const Road* r : roads) {
    for (int k = 0; k < 7000; ++k) {
      r->sample_substeps(SubstepGrid{k * 1e-3, (k + 1) * 1e-3, 10}, 0, 10, mid, end);
      sink += mid[3].z_r_m + end[9].dz_r_mps;
    }
  }
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hil::road
