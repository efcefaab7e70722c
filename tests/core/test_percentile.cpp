// The project's one percentile definition (hil/core/percentile.h) against
// its characterisation, checked by counting: the q-quantile v of n values
// has at least ceil(q n) values <= v and fewer than ceil(q n) values < v.
// Over random sets with ties, every q of a grid, and the documented examples.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hil/core/percentile.h"

namespace hil {
namespace {

TEST(Percentile, DocumentedExamples) {
  std::vector<int> v = {4, 1, 3, 2};
  EXPECT_EQ(percentile(v, 0.5), 2);
  EXPECT_EQ(percentile(v, 1.0), 4);
  EXPECT_EQ(percentile(v, 0.0), 1) << "rank clamped to 1: the minimum";
  std::vector<int> hundred(100);
  for (int i = 0; i < 100; ++i) hundred[static_cast<std::size_t>(i)] = 100 - i;  // 1..100 reversed
  EXPECT_EQ(percentile(hundred, 0.99), 99);
  EXPECT_EQ(percentile(hundred, 0.999), 100);
  std::vector<int> empty;
  EXPECT_EQ(percentile(empty, 0.5), 0);
  EXPECT_EQ(nearest_rank(0.5, 0), 0U);
  static_assert(nearest_rank(0.99, 1000) == 990);
  static_assert(nearest_rank(0.5, 3) == 2);
}

TEST(Percentile, EveryQuantileOfRandomSetsSatisfiesTheRankDefinition) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 1 + rng() % 200;
    std::vector<std::int64_t> values(n);
    for (auto& x : values) x = static_cast<std::int64_t>(rng() % 50);  // ties on purpose
    std::vector<std::int64_t> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k <= 1000; k += 7) {
      const double q = k / 1000.0;
      std::vector<std::int64_t> work = values;
      const std::int64_t v = percentile(work, q);
      const auto r = static_cast<std::ptrdiff_t>(std::ceil(q * static_cast<double>(n)) < 1 ? 1 : std::ceil(q * static_cast<double>(n)));
      const auto le = std::count_if(values.begin(), values.end(), [&](std::int64_t x) { return x <= v; });
      const auto lt = std::count_if(values.begin(), values.end(), [&](std::int64_t x) { return x < v; });
      ASSERT_GE(le, r) << "n " << n << " q " << q;
      ASSERT_LT(lt, r) << "n " << n << " q " << q;
      ASSERT_EQ(percentile_of_sorted(sorted, q), v);
    }
  }
}

}  // namespace
}  // namespace hil
