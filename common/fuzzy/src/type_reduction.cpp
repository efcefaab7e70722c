#include "hil/fuzzy/type_reduction.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace hil::fuzzy {
namespace {

// Smallest-y-first switch search: the k in [1, n-1] with y[k-1] <= v < y[k]
// (clamped at both ends), walking from the previous k because KM-type
// iterations move the switch by a few places. Ties resolve to the largest
// such k; at a tie the weight of the tied element does not change the
// centroid, so either choice gives the same value.
std::size_t locate(const double* y, std::size_t n, std::size_t k, double v) noexcept {
  while (k < n - 1 && y[k] <= v) ++k;
  while (k > 1 && y[k - 1] > v) --k;
  return k;
}

// Every iteration of KM/EKM strictly improves the endpoint, so the switch
// visits at most N positions; the cap only matters for NaN input or a
// rounding-level oscillation at an exact tie (where both values agree).
std::size_t iteration_cap(std::size_t n) noexcept { return n + 1; }

std::size_t clamp_switch(long k, std::size_t n) noexcept {
  const long hi = static_cast<long>(n) - 1;
  return static_cast<std::size_t>(std::clamp(k, 1L, hi));
}

Endpoint single(std::span<const double> y) noexcept {
  if (y.empty()) return {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  return {y[0], 1, 0};
}

// The centroid with weights `below` for the elements before the switch k and
// `above` from k on. y_l takes the upper weights below its switch and the
// lower above it; y_r the reverse: every KM-type search below is written once
// for (below, above) and called with the pair swapped for the other end.
double value_at(std::span<const double> y, std::span<const double> below, std::span<const double> above,
                std::size_t k) noexcept {
  double a = 0.0;
  double b = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double w = (i < k) ? below[i] : above[i];
    a += w * y[i];
    b += w;
  }
  return a / b;
}

// ---------------------------------------------------------------- KM
// Karnik–Mendel: start from the centroid with mid weights, locate its switch
// point, recompute the endpoint at that switch, repeat until the switch no
// longer moves. Each step is a full O(N) recomputation (what EKM avoids).
Endpoint km(std::span<const double> y, std::span<const double> below, std::span<const double> above) noexcept {
  const std::size_t n = y.size();
  if (n < 2) return single(y);
  double a = 0.0;
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (below[i] + above[i]);  // symmetric: the same bits for either end
    a += w * y[i];
    b += w;
  }
  std::size_t k = locate(y.data(), n, n / 2 < 1 ? 1 : n / 2, a / b);
  double v = 0.0;
  std::size_t it = 0;
  while (it < iteration_cap(n)) {
    ++it;
    v = value_at(y, below, above, k);
    const std::size_t k2 = locate(y.data(), n, k, v);
    if (k2 == k) break;
    k = k2;
  }
  return {v, k, it};
}

// ---------------------------------------------------------------- EKM
// Wu & Mendel (2009): a better first switch guess (the optimum lies near
// N/2.4 for y_l and N/1.7 for y_r for typical rule bases) and incremental
// sums: moving the switch from k to k' changes only the elements between.
// d = below − above is exact up to sign whichever end (u − l = −(l − u)), so
// both ends round as when each was written out.
Endpoint ekm(std::span<const double> y, std::span<const double> below, std::span<const double> above,
             double first_switch_divisor) noexcept {
  const std::size_t n = y.size();
  if (n < 2) return single(y);
  std::size_t k = clamp_switch(std::lround(static_cast<double>(n) / first_switch_divisor), n);
  double a = 0.0;
  double b = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    a += below[i] * y[i];
    b += below[i];
  }
  for (std::size_t i = k; i < n; ++i) {
    a += above[i] * y[i];
    b += above[i];
  }
  double v = a / b;
  std::size_t it = 0;
  while (it < iteration_cap(n)) {
    ++it;
    const std::size_t k2 = locate(y.data(), n, k, v);
    if (k2 == k) break;
    if (k2 > k) {  // elements k..k2-1 take their `below` weight instead of `above`
      for (std::size_t i = k; i < k2; ++i) {
        const double d = below[i] - above[i];
        a += d * y[i];
        b += d;
      }
    } else {  // elements k2..k-1 take their `above` weight instead of `below`
      for (std::size_t i = k2; i < k; ++i) {
        const double d = below[i] - above[i];
        a -= d * y[i];
        b -= d;
      }
    }
    k = k2;
    v = a / b;
  }
  return {v, k, it};
}

}  // namespace

double left_value_at(std::span<const double> y, std::span<const double> w_lower,
                     std::span<const double> w_upper, std::size_t L) noexcept {
  return value_at(y, w_upper, w_lower, L);
}

double right_value_at(std::span<const double> y, std::span<const double> w_lower,
                      std::span<const double> w_upper, std::size_t R) noexcept {
  return value_at(y, w_lower, w_upper, R);
}

Endpoint km_left(std::span<const double> y, std::span<const double> w_lower,
                 std::span<const double> w_upper) noexcept {
  return km(y, w_upper, w_lower);
}

Endpoint km_right(std::span<const double> y, std::span<const double> w_lower,
                  std::span<const double> w_upper) noexcept {
  return km(y, w_lower, w_upper);
}

Endpoint ekm_left(std::span<const double> y, std::span<const double> w_lower,
                  std::span<const double> w_upper) noexcept {
  return ekm(y, w_upper, w_lower, 2.4);
}

Endpoint ekm_right(std::span<const double> y, std::span<const double> w_lower,
                   std::span<const double> w_upper) noexcept {
  return ekm(y, w_lower, w_upper, 1.7);
}

// ---------------------------------------------------------------- EIASC
// Wu & Nie (2011): start from all-lower weights (whose centroid lies between
// y_l and y_r) and raise one weight per step from the end that moves the
// centroid outwards; stop as soon as the next element lies beyond it. No
// search, no recomputation: one multiply-add per step.

Endpoint eiasc_left(std::span<const double> y, std::span<const double> w_lower,
                    std::span<const double> w_upper) noexcept {
  const std::size_t n = y.size();
  if (n < 2) return single(y);
  double a = 0.0;
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    a += w_lower[i] * y[i];
    b += w_lower[i];
  }
  std::size_t L = 0;
  double v = 0.0;
  do {
    const double d = w_upper[L] - w_lower[L];
    a += d * y[L];
    b += d;
    ++L;
    v = a / b;
  } while (L < n - 1 && !(v <= y[L]));  // "!(<=)" also ends a NaN run at the cap
  return {v, L, L};
}

Endpoint eiasc_right(std::span<const double> y, std::span<const double> w_lower,
                     std::span<const double> w_upper) noexcept {
  const std::size_t n = y.size();
  if (n < 2) return single(y);
  double a = 0.0;
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    a += w_lower[i] * y[i];
    b += w_lower[i];
  }
  std::size_t R = n;
  double v = 0.0;
  do {
    --R;
    const double d = w_upper[R] - w_lower[R];
    a += d * y[R];
    b += d;
    v = a / b;
  } while (R > 1 && !(v >= y[R - 1]));
  return {v, R, n - R};
}

Endpoint reduce_left(Reducer reducer, std::span<const double> y, std::span<const double> w_lower,
                     std::span<const double> w_upper) noexcept {
  switch (reducer) {
    case Reducer::km: return km_left(y, w_lower, w_upper);
    case Reducer::ekm: return ekm_left(y, w_lower, w_upper);
    case Reducer::eiasc: break;
  }
  return eiasc_left(y, w_lower, w_upper);
}

Endpoint reduce_right(Reducer reducer, std::span<const double> y, std::span<const double> w_lower,
                      std::span<const double> w_upper) noexcept {
  switch (reducer) {
    case Reducer::km: return km_right(y, w_lower, w_upper);
    case Reducer::ekm: return ekm_right(y, w_lower, w_upper);
    case Reducer::eiasc: break;
  }
  return eiasc_right(y, w_lower, w_upper);
}

const char* to_string(Reducer reducer) noexcept {
  switch (reducer) {
    case Reducer::km: return "km";
    case Reducer::ekm: return "ekm";
    case Reducer::eiasc: return "eiasc";
  }
  return "eiasc";
}

bool parse_reducer(const char* text, Reducer& out) noexcept {
  if (text == nullptr) return false;
  if (std::strcmp(text, "km") == 0) { out = Reducer::km; return true; }
  if (std::strcmp(text, "ekm") == 0) { out = Reducer::ekm; return true; }
  if (std::strcmp(text, "eiasc") == 0) { out = Reducer::eiasc; return true; }
  return false;
}

}  // namespace hil::fuzzy
