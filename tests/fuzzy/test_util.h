#pragma once
// Shared helpers for test_fuzzy: random networks and an independent,
// deliberately naive reference of eq. (11)-(14) (direct products of
// memberships, no log-domain shift, brute-force switch points) that shares
// no code with the library.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "hil/fuzzy/network.h"

namespace hil::fuzzy::test {

inline double uni(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Random, valid parameters: centres in [-1, 1], footprint half-width up to
/// 0.3, sigma in [0.3, 1.2], consequents in [-2, 2] with half-width up to 0.5,
/// sigma_w in [0.5, 2]. Type 1 gets zero footprints.
inline Network random_network(FuzzyType type, std::size_t n_external, std::size_t n_rules, std::size_t n_outputs,
                              std::uint64_t seed, Reducer reducer = Reducer::eiasc,
                              std::vector<std::size_t> recurrent = {}) {
  NetworkConfig cfg;
  cfg.shape.n_external = n_external;
  cfg.shape.n_rules = n_rules;
  cfg.shape.n_outputs = n_outputs;
  cfg.shape.recurrent_outputs = std::move(recurrent);
  cfg.shape.type = type;
  cfg.reducer = reducer;
  Network net(cfg);
  std::mt19937_64 rng(seed);
  Eigen::VectorXd th = net.parameters();
  const bool t1 = type == FuzzyType::type1;
  for (Eigen::Index i = 0; i < net.n_rules(); ++i)
    for (Eigen::Index j = 0; j < net.n_inputs(); ++j) {
      const double c = uni(rng, -1.0, 1.0);
      const double h = t1 ? 0.0 : uni(rng, 0.0, 0.3);
      th(net.param_index(ParamKind::c1, j, i)) = c - h;
      th(net.param_index(ParamKind::c2, j, i)) = c + h;
      th(net.param_index(ParamKind::sigma, j, i)) = uni(rng, 0.3, 1.2);
    }
  for (Eigen::Index k = 0; k < net.n_outputs(); ++k)
    for (Eigen::Index i = 0; i < net.n_rules(); ++i) {
      const double c = uni(rng, -2.0, 2.0);
      const double h = t1 ? 0.0 : uni(rng, 0.0, 0.5);
      th(net.param_index(ParamKind::cw1, i, k)) = c - h;
      th(net.param_index(ParamKind::cw2, i, k)) = c + h;
      th(net.param_index(ParamKind::sigma_w, i, k)) = uni(rng, 0.5, 2.0);
    }
  net.set_parameters(th);
  return net;
}

inline Eigen::VectorXd random_input(Eigen::Index n, std::mt19937_64& rng, double range = 1.5) {
  Eigen::VectorXd x(n);
  for (Eigen::Index j = 0; j < n; ++j) x(j) = uni(rng, -range, range);
  return x;
}

/// Brute-force left endpoint: min over every switch point L = 0..N of the KM
/// ratio with upper weights on the L smallest y. Inputs need not be sorted.
inline double brute_left(std::vector<double> y, std::vector<double> wl, std::vector<double> wu) {
  const std::size_t n = y.size();
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return y[a] < y[b]; });
  double best = INFINITY;
  for (std::size_t L = 0; L <= n; ++L) {
    double num = 0.0, den = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      const std::size_t i = idx[p];
      const double w = p < L ? wu[i] : wl[i];
      num += w * y[i];
      den += w;
    }
    if (den > 0.0) best = std::min(best, num / den);
  }
  return best;
}

/// Brute-force right endpoint: max over R = 0..N with lower weights on the R smallest y.
inline double brute_right(std::vector<double> y, std::vector<double> wl, std::vector<double> wu) {
  const std::size_t n = y.size();
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return y[a] < y[b]; });
  double best = -INFINITY;
  for (std::size_t R = 0; R <= n; ++R) {
    double num = 0.0, den = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      const std::size_t i = idx[p];
      const double w = p < R ? wl[i] : wu[i];
      num += w * y[i];
      den += w;
    }
    if (den > 0.0) best = std::max(best, num / den);
  }
  return best;
}

/// Eq. (11) written out again, independently of membership.h.
inline double ref_upper_mf(double u, double c1, double c2, double s) {
  double d = 0.0;
  if (u < c1) d = (u - c1) * (u - c1);
  else if (u > c2) d = (u - c2) * (u - c2);
  return std::exp(-d / (s * s));
}
inline double ref_lower_mf(double u, double c1, double c2, double s) {
  const double d = (u <= (c1 + c2) / 2.0) ? (u - c2) * (u - c2) : (u - c1) * (u - c1);
  return std::exp(-d / (s * s));
}

struct RefOutput {
  Eigen::VectorXd y, y_l, y_r;
};

/// The network's output computed the naive way from its parameters.
inline RefOutput reference_output(const Network& net, const Eigen::VectorXd& x) {
  const auto& norm = net.config().normalisation;
  const Eigen::Index n = net.n_inputs(), m = net.n_rules(), K = net.n_outputs();
  const auto c1 = net.block(ParamKind::c1), c2 = net.block(ParamKind::c2), sg = net.block(ParamKind::sigma);
  const auto w1 = net.block(ParamKind::cw1), w2 = net.block(ParamKind::cw2), sw = net.block(ParamKind::sigma_w);
  std::vector<double> fu(static_cast<std::size_t>(m), 1.0), fl(static_cast<std::size_t>(m), 1.0);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double u = (x(j) - norm.offset(j)) / norm.scale(j);
      fu[static_cast<std::size_t>(i)] *= ref_upper_mf(u, c1(j, i), c2(j, i), sg(j, i));
      fl[static_cast<std::size_t>(i)] *= ref_lower_mf(u, c1(j, i), c2(j, i), sg(j, i));
    }
  RefOutput r{Eigen::VectorXd(K), Eigen::VectorXd(K), Eigen::VectorXd(K)};
  for (Eigen::Index k = 0; k < K; ++k) {
    std::vector<double> yl(static_cast<std::size_t>(m)), yr(yl), wl(yl), wu(yl);
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      yl[ui] = w1(i, k);
      yr[ui] = w2(i, k);
      wl[ui] = fl[ui] * sw(i, k);
      wu[ui] = fu[ui] * sw(i, k);
    }
    r.y_l(k) = brute_left(yl, wl, wu);
    r.y_r(k) = brute_right(yr, wl, wu);
    r.y(k) = 0.5 * (r.y_l(k) + r.y_r(k));
  }
  return r;
}

}  // namespace hil::fuzzy::test
