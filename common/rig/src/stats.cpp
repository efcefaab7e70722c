#include "hil/rig/stats.h"

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdlib>

#include "hil/core/percentile.h"

namespace hil::rig {

std::size_t LatencyHistogram::bucket_of(std::int64_t ns) noexcept {
  if (ns < 16) return ns < 0 ? 0 : static_cast<std::size_t>(ns);
  const auto v = static_cast<std::uint64_t>(ns);
  const int msb = 63 - std::countl_zero(v);  // >= 4
  const std::size_t sub = static_cast<std::size_t>((v >> (msb - kSubBits)) & 15U);
  const std::size_t idx = 16 + static_cast<std::size_t>(msb - kSubBits) * 16 + sub;
  return std::min(idx, kBuckets - 1);
}

std::int64_t LatencyHistogram::upper_edge(std::size_t bucket) noexcept {
  if (bucket < 16) return static_cast<std::int64_t>(bucket);
  const std::size_t octave = (bucket - 16) / 16;  // msb - 4
  const std::size_t sub = (bucket - 16) % 16;
  const std::uint64_t lo = (std::uint64_t{16} + sub) << octave;
  return static_cast<std::int64_t>(lo + (std::uint64_t{1} << octave) - 1);
}

void LatencyHistogram::record(std::int64_t ns) noexcept {
  ++buckets_[bucket_of(ns)];
  ++count_;
  max_ = std::max(max_, ns);
}

std::int64_t LatencyHistogram::percentile(double p) const noexcept {
  if (count_ == 0) return 0;
  const std::uint64_t rank = nearest_rank(p, count_);  // hil/core/percentile.h
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBuckets; ++i) {
    seen += buckets_[i];
    if (seen >= rank) return std::min(upper_edge(i), max_);
  }
  return max_;
}

void LatencyHistogram::clear() noexcept {
  buckets_.fill(0);
  count_ = 0;
  max_ = 0;
}

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

ProcSample read_proc_self() noexcept {
  ProcSample s;
  s.wall_ns = monotonic_ns();
  char buf[1024];
  const int fd = ::open("/proc/self/stat", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return s;
  const ssize_t n = ::read(fd, buf, sizeof(buf) - 1);
  ::close(fd);
  if (n <= 0) return s;
  buf[n] = '\0';
  // The command name (field 2) is in parentheses and may hold spaces: start after the last ')'.
  char* p = nullptr;
  for (ssize_t i = n - 1; i >= 0; --i) {
    if (buf[i] == ')') {
      p = buf + i + 1;
      break;
    }
  }
  if (p == nullptr) return s;
  // Fields after ')': 3 state, 4 ppid, ... 14 utime, 15 stime, ... 24 rss.
  std::uint64_t fields[25] = {};
  int field = 3;
  while (*p != '\0' && field <= 24) {
    while (*p == ' ') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    if (field == 3) {  // state: a letter
      while (*p != ' ' && *p != '\0') ++p;
    } else {
      fields[field] = std::strtoull(p, &end, 10);
      if (end == p) return s;
      p = end;
    }
    ++field;
  }
  if (field <= 24) return s;
  s.cpu_ticks = fields[14] + fields[15];
  s.rss_bytes = fields[24] * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  s.ok = true;
  return s;
}

double cpu_percent(const ProcSample& a, const ProcSample& b) noexcept {
  if (!a.ok || !b.ok || b.wall_ns <= a.wall_ns || b.cpu_ticks < a.cpu_ticks) return 0.0;
  static const double tick_s = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
  const double cpu_s = static_cast<double>(b.cpu_ticks - a.cpu_ticks) * tick_s;
  return 100.0 * cpu_s / (static_cast<double>(b.wall_ns - a.wall_ns) * 1e-9);
}

}  // namespace hil::rig
