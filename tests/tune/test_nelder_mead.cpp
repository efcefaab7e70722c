// The optimiser of hil tune against functions with known minima.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hil/tune/nelder_mead.h"

namespace hil::tune {
namespace {

BatchCost batch(double (*f)(const Point&)) {
  return [f](const std::vector<Point>& pts) {
    std::vector<double> out;
    for (const auto& p : pts) out.push_back(f(p));
    return out;
  };
}

double rosenbrock(const Point& x) {  // minimum 0 at (1, 1)
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

double shifted_quadratic(const Point& x) {  // minimum 3 at (1, −2, 0.5, 4), anisotropic
  const double c[4] = {1.0, -2.0, 0.5, 4.0};
  const double w[4] = {1.0, 10.0, 0.1, 3.0};
  double s = 3.0;
  for (int i = 0; i < 4; ++i) s += w[i] * (x[static_cast<std::size_t>(i)] - c[i]) * (x[static_cast<std::size_t>(i)] - c[i]);
  return s;
}

TEST(NelderMead, FindsRosenbrockMinimum) {
  NelderMeadOptions o;
  o.max_evaluations = 2000;
  o.initial_step = 0.5;
  o.f_tolerance = 1e-14;
  o.x_tolerance = 1e-8;
  const auto r = nelder_mead(batch(rosenbrock), {-1.2, 1.0}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 1.0, 2e-4);
  EXPECT_LT(r.f, 1e-8);
}

TEST(NelderMead, FindsQuadraticMinimumIn4D) {
  NelderMeadOptions o;
  o.max_evaluations = 3000;
  o.f_tolerance = 1e-14;
  o.x_tolerance = 1e-9;
  o.restarts = 1;
  const auto r = nelder_mead(batch(shifted_quadratic), {0.0, 0.0, 0.0, 0.0}, o);
  EXPECT_NEAR(r.f, 3.0, 1e-8);
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
  EXPECT_NEAR(r.x[1], -2.0, 1e-3);
  EXPECT_NEAR(r.x[2], 0.5, 1e-3);
  EXPECT_NEAR(r.x[3], 4.0, 1e-3);
}

TEST(NelderMead, SameSeedSameAnswerOtherSeedOtherPath) {
  NelderMeadOptions o;
  o.max_evaluations = 60;  // stop early: the path, not the optimum, is compared
  o.jitter = 0.3;
  o.restarts = 2;
  o.seed = 7;
  const auto a = nelder_mead(batch(rosenbrock), {-1.2, 1.0}, o);
  const auto b = nelder_mead(batch(rosenbrock), {-1.2, 1.0}, o);
  EXPECT_EQ(a.x, b.x);  // bit-identical
  EXPECT_EQ(a.f, b.f);
  EXPECT_EQ(a.history, b.history);
  o.seed = 8;
  const auto c = nelder_mead(batch(rosenbrock), {-1.2, 1.0}, o);
  EXPECT_NE(a.history, c.history);
}

TEST(NelderMead, RespectsBudgetBoxAndNonFiniteCosts) {
  NelderMeadOptions o;
  o.max_evaluations = 50;
  o.lower = {2.0, -10.0};
  o.upper = {10.0, 10.0};
  int calls = 0;
  const BatchCost f = [&](const std::vector<Point>& pts) {
    std::vector<double> out;
    for (const auto& p : pts) {
      ++calls;
      EXPECT_GE(p[0], 2.0);
      out.push_back(p[1] > 5.0 ? std::numeric_limits<double>::quiet_NaN() : rosenbrock(p));  // NaN counts as +inf
    }
    return out;
  };
  const auto r = nelder_mead(f, {3.0, 0.0}, o);
  EXPECT_LE(r.evaluations, 50 + 2);  // a step may finish its own evaluation
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_TRUE(std::isfinite(r.f));
  EXPECT_GE(r.x[0], 2.0);
  for (std::size_t i = 1; i < r.history.size(); ++i) EXPECT_LE(r.history[i], r.history[i - 1]);
}

TEST(NelderMead, UnitUniformIsInRangeAndPortable) {
  std::mt19937_64 a(1), b(1);
  for (int i = 0; i < 1000; ++i) {
    const double u = unit_uniform(a);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_EQ(u, unit_uniform(b));
  }
}

}  // namespace
}  // namespace hil::tune
