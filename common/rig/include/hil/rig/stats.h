#pragma once
/// @file stats.h
/// What a service measures about itself for RigStatus / Health: a
/// fixed-size latency histogram (recorded in the cyclic step: no
/// allocation, no lock), and CPU time and resident memory from /proc/self.

#include <array>
#include <cstdint>

namespace hil::rig {

/// Log-linear histogram of durations in ns: 16 sub-buckets per power of
/// two (relative resolution <= 6.25 %), from 0 to ~2^40 ns (18 min).
/// Percentiles are reported as the upper edge of their bucket
/// (conservative). One writer thread; no allocation.
class LatencyHistogram {
 public:
  static constexpr int kSubBits = 4;
  static constexpr std::size_t kBuckets = 16 + 37 * 16;

  void record(std::int64_t ns) noexcept;
  /// p in [0, 1]; 0 when empty.
  std::int64_t percentile(double p) const noexcept;
  std::int64_t max() const noexcept { return max_; }
  std::uint64_t count() const noexcept { return count_; }
  void clear() noexcept;

  static std::size_t bucket_of(std::int64_t ns) noexcept;
  /// Largest value that falls into `bucket`.
  static std::int64_t upper_edge(std::size_t bucket) noexcept;

 private:
  std::array<std::uint32_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
};

/// One reading of /proc/self/stat (no allocation: a stack buffer).
struct ProcSample {
  bool ok = false;
  std::uint64_t cpu_ticks = 0;   ///< utime + stime [clock ticks]
  std::uint64_t rss_bytes = 0;
  std::int64_t wall_ns = 0;      ///< CLOCK_MONOTONIC when read
};
ProcSample read_proc_self() noexcept;
/// CPU use between two samples in % of one core.
double cpu_percent(const ProcSample& before, const ProcSample& after) noexcept;

/// CLOCK_MONOTONIC [ns] (the rig's clock for periods and timeouts).
std::int64_t monotonic_ns() noexcept;
/// CLOCK_REALTIME [ns] (frame stamps in real-time mode: comparable across hosts
/// whose clocks are synchronised, e.g. by PTP).
std::int64_t realtime_ns() noexcept;

}  // namespace hil::rig
