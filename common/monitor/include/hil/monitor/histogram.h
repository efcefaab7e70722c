#pragma once
/// @file histogram.h
/// Latency statistics of the monitor: an exact window (every value of the
/// current refresh period, percentiles by selection) and a log-linear
/// histogram of everything since the monitor attached (32 sub-buckets per
/// power of two: a percentile is the midpoint of its bucket, within 1.6 %
/// of the true value; count, max and mean are exact).
///
/// Not real-time code: the monitor's DDS callbacks record under its lock.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hil::monitor {

/// p50 / p99 / max [ns] of a set of durations; `count` 0 means "no data".
struct Percentiles {
  std::uint64_t count = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
  double mean_ns = 0.0;
};

/// Exact percentiles of `values` (reordered). Nearest-rank: p-th percentile
/// is the value at rank ceil(p * n).
Percentiles exact_percentiles(std::vector<std::int64_t>& values);

class Histogram {
 public:
  static constexpr int kSubBits = 5;
  static constexpr std::int64_t kSub = std::int64_t{1} << kSubBits;  ///< 32
  static constexpr int kMaxBits = 42;                                 ///< ~73 min in ns
  static constexpr std::size_t kBuckets = static_cast<std::size_t>((kMaxBits - kSubBits + 1) * kSub);

  /// Negative values count as 0 (clock skew between hosts), values beyond the
  /// range fall into the last bucket (max stays exact).
  void record(std::int64_t ns) noexcept;
  void merge(const Histogram& other) noexcept;
  void clear() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max() const noexcept { return max_; }
  double mean() const noexcept { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  /// p in [0, 1]: the midpoint of the bucket holding rank ceil(p * count), at most max(). 0 when empty.
  std::int64_t percentile(double p) const noexcept;
  Percentiles percentiles() const noexcept;

  /// Counts of values in [edges[i], edges[i+1]) for ascending `edges_ns`;
  /// values below the first edge go to bin 0, at or above the last to the last bin.
  /// Returns edges.size() - 1 counts (a value is binned by its bucket's midpoint).
  std::vector<std::uint64_t> bin(const std::vector<std::int64_t>& edges_ns) const;

  static std::size_t bucket_of(std::int64_t ns) noexcept;
  static std::int64_t lower_edge(std::size_t bucket) noexcept;
  static std::int64_t midpoint(std::size_t bucket) noexcept;

 private:
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
  double sum_ = 0.0;
};

/// Display bins for the loop-latency histogram: 10 per decade from 10 us to
/// 1 s (edges in ns), so every rig's histogram has the same axis.
const std::vector<std::int64_t>& display_edges_ns();

}  // namespace hil::monitor
