// Gain mapping: Hurwitz by construction (eq. 16, 27).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <random>

#include "hil/fuzzy/gains.h"
#include "hil/fuzzy/network.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

// Independent Hurwitz check: roots of a2 p^2 + a1 p + a0 (and b1 p + b0) in the open left half plane.
bool quadratic_hurwitz(double a2, double a1, double a0) {
  const std::complex<double> disc = std::sqrt(std::complex<double>(a1 * a1 - 4.0 * a2 * a0, 0.0));
  const std::complex<double> r1 = (-a1 + disc) / (2.0 * a2);
  const std::complex<double> r2 = (-a1 - disc) / (2.0 * a2);
  return r1.real() < 0.0 && r2.real() < 0.0;
}

TEST(Gains, RandomWeightsAlwaysMapToHurwitzGains) {
  std::mt19937_64 rng(31);
  const GainRanges ranges;
  ASSERT_TRUE(ranges.validate().empty());
  int checked = 0;
  for (int net_i = 0; net_i < 40; ++net_i) {
    const std::size_t K = net_i % 2 ? 9 : 5;
    Network net = test::random_network(net_i % 3 ? FuzzyType::type2 : FuzzyType::type1, 3, 9, K,
                                       static_cast<std::uint64_t>(net_i), Reducer::eiasc, {0, 1});
    // Blow the consequents up: outputs far into both saturations.
    Eigen::VectorXd th = net.parameters();
    const double scale = std::pow(10.0, test::uni(rng, 0.0, 6.0));
    for (Eigen::Index q = 0; q < net.param_count(ParamKind::cw1); ++q) {
      th(net.param_offset(ParamKind::cw1) + q) *= scale;
      th(net.param_offset(ParamKind::cw2) + q) *= scale;
    }
    net.set_parameters(th);
    for (int t = 0; t < 100; ++t) {
      const Eigen::VectorXd y = net.evaluate(test::random_input(net.n_inputs(), rng, 5.0));
      const hil::Gains g = map_to_gains(ranges, y.data(), K, hil::Gains{});
      ASSERT_TRUE(gains_admissible(g));
      for (std::size_t k = 0; k < kGainCount; ++k) {
        const double v = gain_value(g, k);
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GT(v, 0.0);
        if (k < K) {
          ASSERT_GE(v, ranges.range[k].lo);
          ASSERT_LE(v, ranges.range[k].hi);
        }
      }
      ASSERT_TRUE(quadratic_hurwitz(g.lambda3, g.lambda2, g.lambda1));
      ASSERT_LT(-g.lambda5 / g.lambda4, 0.0);  // root of lambda4 p + lambda5
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4000);
}

TEST(Gains, ExtremeAndNonFiniteOutputsStayInRange) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (GainScale sc : {GainScale::linear, GainScale::log}) {
    const GainRange r{0.5, 40.0, sc};
    EXPECT_EQ(map_output(r, -inf), 0.5);
    EXPECT_EQ(map_output(r, inf), 40.0);
    EXPECT_EQ(map_output(r, -1e308), 0.5);
    EXPECT_EQ(map_output(r, 1e308), 40.0);
    const double mid = map_output(r, nan);
    EXPECT_TRUE(std::isfinite(mid));
    EXPECT_GT(mid, 0.5);
    EXPECT_LT(mid, 40.0);
  }
  EXPECT_EQ(logistic(-1000.0), 0.0);
  EXPECT_EQ(logistic(1000.0), 1.0);
  EXPECT_EQ(logistic(0.0), 0.5);
}

TEST(Gains, InverseAndDerivative) {
  for (GainScale sc : {GainScale::linear, GainScale::log}) {
    const GainRange r{0.01, 100.0, sc};
    for (double g : {0.02, 0.2, 1.0, 6.0, 10.0, 99.0}) {
      EXPECT_NEAR(map_output(r, gain_to_output(r, g)), g, 1e-9 * g);
    }
    EXPECT_TRUE(std::isfinite(gain_to_output(r, 1000.0)));  // outside: clamped, finite
    EXPECT_TRUE(std::isfinite(gain_to_output(r, -1.0)));
    for (double y : {-3.0, -0.5, 0.0, 0.7, 2.5}) {
      const double h = 1e-6;
      const double fd = (map_output(r, y + h) - map_output(r, y - h)) / (2 * h);
      EXPECT_NEAR(map_output_derivative(r, y), fd, 1e-6 * (1.0 + std::abs(fd)));
    }
  }
}

TEST(Gains, FiveOutputsKeepBaseEpsPhi) {
  GainRanges ranges;
  hil::Gains base;
  base.eps_force = 33.0;
  base.phi_valve = 0.7;
  base.gains_seq = 12;
  const double y[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  const hil::Gains g = map_to_gains(ranges, y, 5, base);
  EXPECT_EQ(g.eps_force, 33.0);
  EXPECT_EQ(g.phi_valve, 0.7);
  EXPECT_EQ(g.gains_seq, 12u);
  EXPECT_NEAR(g.lambda1, std::sqrt(0.1 * 200.0), 1e-12);  // log scale, logistic(0) = 1/2: geometric mean
}

TEST(Gains, ValidateReportsEveryProblem) {
  GainRanges r;
  r.range[0].lo = 0.0;                                         // lambda1: Hurwitz needs > 0
  r.range[3].hi = r.range[3].lo;                               // lambda4: empty range
  r.range[6].lo = std::numeric_limits<double>::quiet_NaN();    // phi_force
  const auto p = r.validate();
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p[0].key, "gain_ranges.lambda1.lo");
  bool saw4 = false, saw6 = false;
  for (const auto& q : p) {
    saw4 = saw4 || q.key == "gain_ranges.lambda4.hi";
    saw6 = saw6 || q.key == "gain_ranges.phi_force.lo";
  }
  EXPECT_TRUE(saw4);
  EXPECT_TRUE(saw6);
}

}  // namespace
}  // namespace hil::fuzzy
