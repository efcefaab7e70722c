#pragma once
/// @file nelder_mead.h
/// A seeded, reproducible Nelder–Mead minimiser (Lagarias et al. 1998
/// coefficients: reflection 1, expansion 2, contraction 1/2, shrink 1/2) with
/// random restarts, for `hil tune`.
///
/// Reproducibility: the only randomness is the initial-simplex jitter and the
/// restart points, both drawn from std::mt19937_64(seed) with our own
/// uniform mapping (no std::uniform_real_distribution, whose output is not
/// specified across standard libraries). Batches of points (initial simplex,
/// shrink) may be evaluated in parallel by the caller's `BatchCost`, but the
/// results are used in index order, so the answer does not depend on the thread
/// count.
///
/// The optimiser works in whatever coordinates the caller gives it; `hil tune`
/// passes log(gains), so every candidate is positive (Hurwitz, ε, φ > 0) by
/// construction.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace hil::tune {

using Point = std::vector<double>;
/// Cost of each point of a batch, same order. Non-finite costs count as +inf.
using BatchCost = std::function<std::vector<double>(const std::vector<Point>&)>;

struct NelderMeadOptions {
  std::uint64_t seed = 1;
  int max_evaluations = 200;     ///< over all restarts
  int restarts = 0;              ///< extra starts after the first, from jittered best
  double initial_step = 0.3;     ///< simplex edge in each coordinate
  double jitter = 0.1;           ///< relative random jitter of the initial edges, [0, 1)
  double restart_radius = 0.5;   ///< restart point = best + U(−r, r) per coordinate
  double f_tolerance = 1e-9;     ///< stop when max − min cost over the simplex is below
  double x_tolerance = 1e-9;     ///< ... and its largest edge is below
  Point lower;                   ///< optional box (clamped), empty = unbounded
  Point upper;
};

struct NelderMeadResult {
  Point x;
  double f = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  int iterations = 0;
  /// Best cost after each evaluation batch (monotone), for the tool's log.
  std::vector<double> history;
};

/// Uniform on [0, 1) from a 64-bit engine, portable.
inline double unit_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

inline NelderMeadResult nelder_mead(const BatchCost& cost, Point x0, const NelderMeadOptions& o) {
  const std::size_t n = x0.size();
  std::mt19937_64 rng(o.seed);
  NelderMeadResult res;
  auto clamp = [&](Point p) {
    if (o.lower.size() == n && o.upper.size() == n) {
      for (std::size_t i = 0; i < n; ++i) p[i] = std::clamp(p[i], o.lower[i], o.upper[i]);
    }
    return p;
  };
  auto eval = [&](const std::vector<Point>& pts) {
    std::vector<double> f = cost(pts);
    f.resize(pts.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!std::isfinite(f[i])) f[i] = std::numeric_limits<double>::infinity();
      ++res.evaluations;
      if (f[i] < res.f) {
        res.f = f[i];
        res.x = pts[i];
      }
    }
    res.history.push_back(res.f);
    return f;
  };
  if (n == 0) return res;

  Point start = clamp(std::move(x0));
  for (int run = 0; run <= o.restarts && res.evaluations < o.max_evaluations; ++run) {
    if (run > 0) {
      start = res.x;
      for (double& v : start) v += o.restart_radius * (2.0 * unit_uniform(rng) - 1.0);
      start = clamp(start);
    }
    std::vector<Point> simplex{start};
    for (std::size_t i = 0; i < n; ++i) {
      Point p = start;
      const double step = o.initial_step * (1.0 + o.jitter * (2.0 * unit_uniform(rng) - 1.0));
      p[i] += step;
      simplex.push_back(clamp(p));
    }
    std::vector<double> f = eval(simplex);

    while (res.evaluations < o.max_evaluations) {
      ++res.iterations;
      std::vector<std::size_t> idx(n + 1);
      std::iota(idx.begin(), idx.end(), 0);
      std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
      std::vector<Point> s2;
      std::vector<double> f2;
      for (std::size_t i : idx) {
        s2.push_back(simplex[i]);
        f2.push_back(f[i]);
      }
      simplex = std::move(s2);
      f = std::move(f2);
      double edge = 0.0;
      for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 0; j < n; ++j) edge = std::max(edge, std::abs(simplex[i][j] - simplex[0][j]));
      }
      if (std::isfinite(f[n]) && f[n] - f[0] <= o.f_tolerance && edge <= o.x_tolerance) break;

      Point c(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) c[j] += simplex[i][j] / static_cast<double>(n);
      }
      auto along = [&](double t) {  // c + t (c − worst)
        Point p(n);
        for (std::size_t j = 0; j < n; ++j) p[j] = c[j] + t * (c[j] - simplex[n][j]);
        return clamp(p);
      };
      const Point xr = along(1.0);
      const double fr = eval({xr})[0];
      if (fr < f[0]) {
        const Point xe = along(2.0);
        const double fe = eval({xe})[0];
        if (fe < fr) {
          simplex[n] = xe;
          f[n] = fe;
        } else {
          simplex[n] = xr;
          f[n] = fr;
        }
        continue;
      }
      if (fr < f[n - 1]) {
        simplex[n] = xr;
        f[n] = fr;
        continue;
      }
      const bool outside = fr < f[n];
      const Point xc = along(outside ? 0.5 : -0.5);
      const double fc = eval({xc})[0];
      if (fc < (outside ? fr : f[n])) {
        simplex[n] = xc;
        f[n] = fc;
        continue;
      }
      // Shrink toward the best vertex: one parallel batch.
      std::vector<Point> shrunk;
      for (std::size_t i = 1; i <= n; ++i) {
        Point p(n);
        for (std::size_t j = 0; j < n; ++j) p[j] = simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j]);
        shrunk.push_back(clamp(p));
      }
      const std::vector<double> fs = eval(shrunk);
      for (std::size_t i = 1; i <= n; ++i) {
        simplex[i] = shrunk[i - 1];
        f[i] = fs[i - 1];
      }
    }
  }
  return res;
}

}  // namespace hil::tune
