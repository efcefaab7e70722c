// Analytic gradients against central finite differences, every parameter kind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <random>

#include "hil/fuzzy/network.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

using test::random_input;
using test::random_network;

// J(theta) = sum_k g_k y_k(theta; x) with the input held fixed (the recurrent
// slot included: truncated back-propagation treats it as an input).
double objective(Network& net, const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  return g.dot(net.evaluate(x));
}

const char* kind_name(int k) {
  static const char* names[] = {"c1", "c2", "sigma", "cw1", "cw2", "sigma_w"};
  return names[k];
}

// Checks every parameter. For type 1, c1/c2 and cw1/cw2 are one tied
// parameter: perturb both slots together and expect the tied derivative in both.
void check_gradients(Network net, int n_points, std::uint64_t seed, const Eigen::VectorXd* fixed_input = nullptr) {
  std::mt19937_64 rng(seed);
  const bool t1 = net.is_type1();
  const Eigen::Index P = net.n_parameters();
  double worst[kParamKindCount] = {};
  long checked = 0, skipped = 0;
  for (int t = 0; t < n_points; ++t) {
    const Eigen::VectorXd x = fixed_input ? *fixed_input : random_input(net.n_inputs(), rng);
    Eigen::VectorXd g(net.n_outputs());
    for (Eigen::Index k = 0; k < g.size(); ++k) g(k) = test::uni(rng, -1.0, 1.0);
    net.evaluate(x);
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(P);
    net.accumulate_gradient(g, grad);

    const Eigen::VectorXd theta0 = net.parameters();
    for (int kind = 0; kind < kParamKindCount; ++kind) {
      const auto pk = static_cast<ParamKind>(kind);
      const Eigen::Index off = net.param_offset(pk);
      for (Eigen::Index q = 0; q < net.param_count(pk); ++q) {
        const Eigen::Index idx = off + q;
        // The tied partner in type 1: c1 <-> c2, cw1 <-> cw2.
        Eigen::Index partner = -1;
        if (t1 && (pk == ParamKind::c1 || pk == ParamKind::c2))
          partner = pk == ParamKind::c1 ? net.param_offset(ParamKind::c2) + q : net.param_offset(ParamKind::c1) + q;
        if (t1 && (pk == ParamKind::cw1 || pk == ParamKind::cw2))
          partner = pk == ParamKind::cw1 ? net.param_offset(ParamKind::cw2) + q : net.param_offset(ParamKind::cw1) + q;
        const double h = 1e-6 * std::max(1.0, std::abs(theta0(idx)));
        Eigen::VectorXd tp = theta0, tm = theta0;
        tp(idx) += h;
        tm(idx) -= h;
        if (partner >= 0) {
          tp(partner) += h;
          tm(partner) -= h;
        }
        // Stay feasible for set_parameters: a type-2 perturbation may not cross c1 <= c2.
        if (!net.check_parameters(tp).empty() || !net.check_parameters(tm).empty()) {
          ++skipped;
          continue;
        }
        ++checked;
        net.set_parameters(tp);
        const double jp = objective(net, x, g);
        net.set_parameters(tm);
        const double jm = objective(net, x, g);
        const double fd = (jp - jm) / (2.0 * h);
        worst[kind] = std::max(worst[kind], std::abs(fd - grad(idx)) / (1.0 + std::abs(fd)));
        ASSERT_NEAR(grad(idx), fd, 1e-6 * (1.0 + std::abs(fd)))
            << kind_name(kind) << " q " << q << " point " << t << (t1 ? " type1" : " type2");
        if (partner >= 0) {
          ASSERT_EQ(grad(idx), grad(partner));
        }
      }
    }
    net.set_parameters(theta0);
  }
  EXPECT_GT(checked, 0);
  EXPECT_LE(skipped * 100, checked) << "too many parameters skipped";
  for (int k = 0; k < kParamKindCount; ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2e", worst[k]);
    ::testing::Test::RecordProperty(std::string("worst_rel_err_") + kind_name(k), buf);
  }
}

TEST(Gradients, TypeTwoAllParameterKindsMatchFiniteDifferences) {
  // 2 external + 1 recurrent input, 7 rules, 3 outputs.
  check_gradients(random_network(FuzzyType::type2, 2, 7, 3, 41, Reducer::eiasc, {2}), 30, 1);
}

TEST(Gradients, TypeTwoWithKmAndEkm) {
  check_gradients(random_network(FuzzyType::type2, 3, 5, 2, 42, Reducer::km), 15, 2);
  check_gradients(random_network(FuzzyType::type2, 3, 5, 2, 43, Reducer::ekm), 15, 3);
}

TEST(Gradients, TypeOneTiedParametersMatchFiniteDifferences) {
  check_gradients(random_network(FuzzyType::type1, 2, 6, 2, 44, Reducer::eiasc, {0}), 30, 4);
}

TEST(Gradients, InsideTheFlatTopTheUpperCentresDoNotMatter) {
  // Input between c1 and c2 of every MF: the upper MF is 1 there, so the upper
  // firing has no centre derivative; the lower still does.
  NetworkConfig cfg;
  cfg.shape.n_external = 1;
  cfg.shape.n_rules = 2;
  cfg.shape.n_outputs = 1;
  Network net(cfg);
  Eigen::VectorXd th = net.parameters();
  th(net.param_index(ParamKind::c1, 0, 0)) = -0.5;
  th(net.param_index(ParamKind::c2, 0, 0)) = 0.5;
  th(net.param_index(ParamKind::c1, 0, 1)) = -0.4;
  th(net.param_index(ParamKind::c2, 0, 1)) = 0.6;
  th(net.param_index(ParamKind::cw1, 0, 0)) = -1.0;
  th(net.param_index(ParamKind::cw2, 0, 0)) = -0.5;
  th(net.param_index(ParamKind::cw1, 1, 0)) = 1.0;
  th(net.param_index(ParamKind::cw2, 1, 0)) = 2.0;
  net.set_parameters(th);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, -0.05);  // inside both flat tops, below both midpoints
  net.evaluate(x);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(net.n_parameters());
  net.accumulate_gradient(Eigen::VectorXd::Ones(1), grad);
  // Upper MF flat: only the lower MF's farther centre (c2 below the midpoint) moves the output.
  EXPECT_EQ(grad(net.param_index(ParamKind::c1, 0, 0)), 0.0);
  EXPECT_EQ(grad(net.param_index(ParamKind::c1, 0, 1)), 0.0);
  EXPECT_NE(grad(net.param_index(ParamKind::c2, 0, 0)), 0.0);
  check_gradients(net, 1, 5, &x);
}

}  // namespace
}  // namespace hil::fuzzy
