#include "hil/monitor/histogram.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "hil/core/percentile.h"
namespace hil::monitor {

Percentiles exact_percentiles(std::vector<std::int64_t>& v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  double sum = 0.0;
  std::int64_t mx = v.front();
  for (const auto x : v) {
    sum += static_cast<double>(x);
    mx = std::max(mx, x);
  }
  p.p50_ns = percentile(v, 0.50);
  p.p99_ns = percentile(v, 0.99);
  p.max_ns = mx;
  p.mean_ns = sum / static_cast<double>(v.size());
  return p;
}

std::size_t Histogram::bucket_of(std::int64_t ns) noexcept {
  if (ns < kSub) return ns < 0 ? 0 : static_cast<std::size_t>(ns);
  const auto u = static_cast<std::uint64_t>(ns);
  const int msb = 63 - std::countl_zero(u);
  const int shift = msb - kSubBits;
  const auto idx = static_cast<std::size_t>((shift + 1) * kSub + static_cast<std::int64_t>(u >> shift) - kSub);
  return std::min(idx, kBuckets - 1);
}

std::int64_t Histogram::lower_edge(std::size_t b) noexcept {
  const auto bi = static_cast<std::int64_t>(b);
  if (bi < kSub) return bi;
  const std::int64_t shift = bi / kSub - 1;
  const std::int64_t sub = bi % kSub;
  return (kSub + sub) << shift;
}

std::int64_t Histogram::midpoint(std::size_t b) noexcept {
  if (static_cast<std::int64_t>(b) < kSub) return static_cast<std::int64_t>(b);
  const std::int64_t lo = lower_edge(b);
  const std::int64_t hi = lower_edge(b + 1);
  return lo + (hi - lo) / 2;
}

void Histogram::record(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  ++buckets_[bucket_of(ns)];
  ++count_;
  max_ = std::max(max_, ns);
  sum_ += static_cast<double>(ns);
}

void Histogram::merge(const Histogram& o) noexcept {
  for (std::size_t i = 0; i < kBuckets; ++i) buckets_[i] += o.buckets_[i];
  count_ += o.count_;
  max_ = std::max(max_, o.max_);
  sum_ += o.sum_;
}

void Histogram::clear() noexcept { *this = Histogram{}; }

std::int64_t Histogram::percentile(double p) const noexcept {
  if (count_ == 0) return 0;
  const std::uint64_t rank = nearest_rank(p, count_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBuckets; ++i) {
    seen += buckets_[i];
    if (seen >= rank) return std::min(midpoint(i), max_);
  }
  return max_;
}

Percentiles Histogram::percentiles() const noexcept {
  Percentiles p;
  p.count = count_;
  if (count_ == 0) return p;
  p.p50_ns = percentile(0.50);
  p.p99_ns = percentile(0.99);
  p.max_ns = max_;
  p.mean_ns = mean();
  return p;
}

std::vector<std::uint64_t> Histogram::bin(const std::vector<std::int64_t>& edges) const {
  std::vector<std::uint64_t> out(edges.size() > 1 ? edges.size() - 1 : 0, 0);
  if (out.empty()) return out;
  for (std::size_t i = 0; i < kBuckets; ++i) {
    if (buckets_[i] == 0) continue;
    const std::int64_t v = midpoint(i);
    const auto it = std::upper_bound(edges.begin(), edges.end(), v);
    std::size_t k = it == edges.begin() ? 0 : static_cast<std::size_t>(it - edges.begin()) - 1;
    k = std::min(k, out.size() - 1);
    out[k] += buckets_[i];
  }
  return out;
}

const std::vector<std::int64_t>& display_edges_ns() {
  static const std::vector<std::int64_t> edges = [] {
    std::vector<std::int64_t> e;
    for (int k = 0; k <= 50; ++k) e.push_back(std::llround(1e4 * std::pow(10.0, k / 10.0)));  // 10 us .. 1 s
    return e;
  }();
  return edges;
}

}  // namespace hil::monitor
