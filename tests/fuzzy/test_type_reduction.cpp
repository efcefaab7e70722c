// KM, EKM and EIASC against brute-force enumeration of every switch point.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hil/fuzzy/type_reduction.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

using test::brute_left;
using test::brute_right;

struct Case {
  std::vector<double> y, wl, wu;
};

// Generators covering the awkward corners: ties in y, all-equal y, equal
// weights everywhere, degenerate (point) weight intervals, zero lower weights.
Case random_case(std::mt19937_64& rng, int y_mode, int w_mode, bool single) {
  std::uniform_int_distribution<int> nd(1, 60);
  const auto n = static_cast<std::size_t>(single ? 1 : nd(rng));
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Case c{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  // y_mode: 0 continuous, 1 heavy ties, 2 all equal.
  // w_mode: 0 random, 1 all equal, 2 degenerate, 3 zero lowers, 4 wide.
  const double same_y = -3.0 + 6.0 * U(rng);
  for (std::size_t i = 0; i < n; ++i) {
    switch (y_mode) {
      case 0: c.y[i] = -10.0 + 20.0 * U(rng); break;
      case 1: c.y[i] = std::floor(U(rng) * 4.0) - 2.0; break;  // values in {-2,-1,0,1}
      default: c.y[i] = same_y; break;
    }
    const double lo = U(rng);
    switch (w_mode) {
      case 0: c.wl[i] = lo; c.wu[i] = lo + U(rng); break;
      case 1: c.wl[i] = 0.3; c.wu[i] = 0.8; break;
      case 2: c.wl[i] = lo + 0.01; c.wu[i] = c.wl[i]; break;
      case 3: c.wl[i] = (U(rng) < 0.7) ? 0.0 : lo; c.wu[i] = c.wl[i] + U(rng); break;
      default: c.wl[i] = 1e-3 * lo; c.wu[i] = 1e3 * (lo + 0.1); break;
    }
  }
  // Precondition of the reducers: sum of lower weights > 0.
  double s = 0.0;
  for (double w : c.wl) s += w;
  if (!(s > 0.0)) {
    c.wl[0] = 0.5;
    c.wu[0] = std::max(c.wu[0], 0.5);
  }
  std::sort(c.y.begin(), c.y.end());
  return c;
}

TEST(TypeReduction, AllReducersEqualBruteForceOnThousandsOfCases) {
  std::mt19937_64 rng(20240611);
  int checked = 0;
  for (int t = 0; t < 6000; ++t) {
    const Case c = random_case(rng, t % 3, (t / 3) % 5, t % 50 == 0);
    const double yl = brute_left(c.y, c.wl, c.wu);
    const double yr = brute_right(c.y, c.wl, c.wu);
    const std::size_t n = c.y.size();
    using Fn = Endpoint (*)(std::span<const double>, std::span<const double>, std::span<const double>) noexcept;
    const Fn lefts[] = {km_left, ekm_left, eiasc_left};
    const Fn rights[] = {km_right, ekm_right, eiasc_right};
    for (int r = 0; r < 3; ++r) {
      const Endpoint L = lefts[r](c.y, c.wl, c.wu);
      const Endpoint R = rights[r](c.y, c.wl, c.wu);
      ASSERT_NEAR(L.value, yl, 1e-12) << "reducer " << r << " case " << t << " n " << n;
      ASSERT_NEAR(R.value, yr, 1e-12) << "reducer " << r << " case " << t << " n " << n;
      ASSERT_LE(L.value, R.value + 1e-12);
      if (n >= 2) {
        // Switch points are in [1, N-1] and reproduce the endpoint by the KM formula.
        ASSERT_GE(L.switch_point, 1u);
        ASSERT_LE(L.switch_point, n - 1);
        ASSERT_GE(R.switch_point, 1u);
        ASSERT_LE(R.switch_point, n - 1);
        ASSERT_NEAR(left_value_at(c.y, c.wl, c.wu, L.switch_point), yl, 1e-12);
        ASSERT_NEAR(right_value_at(c.y, c.wl, c.wu, R.switch_point), yr, 1e-12);
        ASSERT_LE(L.iterations, n + 1);
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6000);
}

TEST(TypeReduction, SingleElement) {
  const std::vector<double> y{2.5}, wl{0.2}, wu{0.9};
  for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
    EXPECT_EQ(reduce_left(r, y, wl, wu).value, 2.5);
    EXPECT_EQ(reduce_right(r, y, wl, wu).value, 2.5);
    EXPECT_EQ(reduce_left(r, y, wl, wu).switch_point, 1u);
  }
}

TEST(TypeReduction, HandComputedTwoPoints) {
  // y = {0, 1}, w in [1, 3]: y_l puts 3 on 0 and 1 on 1 -> 1/4; y_r the mirror -> 3/4.
  const std::vector<double> y{0.0, 1.0}, wl{1.0, 1.0}, wu{3.0, 3.0};
  for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
    EXPECT_NEAR(reduce_left(r, y, wl, wu).value, 0.25, 1e-15);
    EXPECT_NEAR(reduce_right(r, y, wl, wu).value, 0.75, 1e-15);
  }
}

TEST(TypeReduction, DegenerateIntervalsGiveTheWeightedMean) {
  // w_lower == w_upper: the set is type 1 and both endpoints are the weighted mean.
  const std::vector<double> y{-1.0, 0.5, 2.0, 4.0}, w{0.1, 0.4, 0.2, 0.3};
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) { num += w[i] * y[i]; den += w[i]; }
  for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
    EXPECT_NEAR(reduce_left(r, y, w, w).value, num / den, 1e-15);
    EXPECT_NEAR(reduce_right(r, y, w, w).value, num / den, 1e-15);
  }
}

TEST(TypeReduction, AllEqualPointsAndWeights) {
  const std::vector<double> y(7, 1.25), wl(7, 0.5), wu(7, 0.5);
  for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
    EXPECT_DOUBLE_EQ(reduce_left(r, y, wl, wu).value, 1.25);
    EXPECT_DOUBLE_EQ(reduce_right(r, y, wl, wu).value, 1.25);
  }
}

TEST(TypeReduction, ReducerNamesRoundTrip) {
  for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
    Reducer back = Reducer::km;
    ASSERT_TRUE(parse_reducer(to_string(r), back));
    EXPECT_EQ(back, r);
  }
  Reducer x = Reducer::ekm;
  EXPECT_FALSE(parse_reducer("nie-tan", x));
  EXPECT_EQ(x, Reducer::ekm);
}

}  // namespace
}  // namespace hil::fuzzy
