#pragma once
/// @file percentile.h
/// The one definition of a percentile in the project: what "p99" means in
/// hil bench, hil monitor, hil launch, hil replay and docs/performance.md.
///
/// Nearest rank: the q-quantile of n values is the value of rank
/// ceil(q * n) (1-based, clamped to [1, n]) in ascending order, a value of
/// the set, never an interpolation. p50 of {1, 2, 3, 4} is 2; p99 of 100
/// values is the 99th smallest; p100 is the maximum. A histogram uses the
/// same rank over its bucket counts (hil/monitor/histogram.h, hil/rig/stats.h).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hil {

/// The 1-based rank of the q-quantile among n values; 0 when n is 0.
constexpr std::uint64_t nearest_rank(double q, std::uint64_t n) noexcept {
  if (n == 0) return 0;
  const double clamped = q < 0.0 ? 0.0 : (q > 1.0 ? 1.0 : q);
  const double r = clamped * static_cast<double>(n);
  auto rank = static_cast<std::uint64_t>(r);
  if (static_cast<double>(rank) < r) ++rank;  // ceil, constexpr
  return std::clamp<std::uint64_t>(rank, 1, n);
}

/// The q-quantile of `values` (reordered in place, O(n)); T{} when empty.
template <class T>
T percentile(std::vector<T>& values, double q) {
  if (values.empty()) return T{};
  const auto i = static_cast<std::ptrdiff_t>(nearest_rank(q, values.size()) - 1);
  std::nth_element(values.begin(), values.begin() + i, values.end());
  return values[static_cast<std::size_t>(i)];
}

/// The q-quantile of `sorted` (ascending); T{} when empty.
template <class T>
T percentile_of_sorted(const std::vector<T>& sorted, double q) {
  if (sorted.empty()) return T{};
  return sorted[static_cast<std::size_t>(nearest_rank(q, sorted.size()) - 1)];
}

}  // namespace hil
