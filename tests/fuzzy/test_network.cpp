// Memberships (eq. 11), the forward pass (eq. 12-14) and the type-1 twin.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "hil/fuzzy/membership.h"
#include "hil/fuzzy/network.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

using test::random_input;
using test::random_network;
using test::reference_output;
using test::uni;

TEST(Membership, UpperAtLeastLowerBothInUnitInterval) {
  std::mt19937_64 rng(7);
  for (int t = 0; t < 20000; ++t) {
    const double c = uni(rng, -2.0, 2.0);
    const double h = (t % 4 == 0) ? 0.0 : uni(rng, 0.0, 1.0);
    const double s = uni(rng, 0.2, 2.0);
    // |u - c| / sigma <= 20: exp(-400) ~ 1e-174, representable, so "(0, 1]" is testable.
    const double u = uni(rng, c - h - 3.0 * s, c + h + 3.0 * s);
    const double up = upper_membership(u, c - h, c + h, s);
    const double lo = lower_membership(u, c - h, c + h, s);
    ASSERT_GT(lo, 0.0);
    ASSERT_LE(up, 1.0);
    ASSERT_GE(up, lo) << "u " << u << " c1 " << c - h << " c2 " << c + h;
    ASSERT_LE(lo, 1.0);
  }
}

TEST(Membership, PiecewiseShapeOfEq11) {
  const double c1 = -0.5, c2 = 0.5, s = 0.7;
  // Flat top of the upper MF between the centres.
  EXPECT_EQ(upper_membership(0.0, c1, c2, s), 1.0);
  EXPECT_EQ(upper_membership(c1, c1, c2, s), 1.0);
  EXPECT_EQ(upper_membership(c2, c1, c2, s), 1.0);
  // Outside: Gaussian around the nearer centre.
  EXPECT_DOUBLE_EQ(upper_membership(-1.5, c1, c2, s), std::exp(-1.0 / 0.49));
  EXPECT_DOUBLE_EQ(upper_membership(2.0, c1, c2, s), std::exp(-2.25 / 0.49));
  // Lower: Gaussian around the farther centre, switching at the midpoint.
  EXPECT_DOUBLE_EQ(lower_membership(-0.2, c1, c2, s), std::exp(-0.49 / 0.49));
  EXPECT_DOUBLE_EQ(lower_membership(0.3, c1, c2, s), std::exp(-0.64 / 0.49));
  EXPECT_DOUBLE_EQ(lower_membership(0.0, c1, c2, s), std::exp(-0.25 / 0.49));
  // c1 == c2: both are the same Gaussian (type-1 degeneration).
  for (double u : {-1.0, 0.1, 0.25, 2.0}) {
    EXPECT_EQ(upper_membership(u, 0.25, 0.25, s), lower_membership(u, 0.25, 0.25, s));
  }
}

TEST(Network, FiringIntervalsAreOrdered) {
  std::mt19937_64 rng(11);
  Network net = random_network(FuzzyType::type2, 3, 25, 2, 5);
  for (int t = 0; t < 2000; ++t) {
    net.evaluate(random_input(3, rng, 3.0));
    for (Eigen::Index i = 0; i < net.n_rules(); ++i) {
      ASSERT_GE(net.upper_firing()(i), net.lower_firing()(i));
      ASSERT_GT(net.lower_firing()(i), 0.0 - 1e-300);
    }
    // The shift makes the best lower firing exactly 1.
    ASSERT_EQ(net.lower_firing().maxCoeff(), 1.0);
  }
}

TEST(Network, MatchesNaiveReferenceForEveryReducer) {
  std::mt19937_64 rng(2);
  for (std::size_t m : {1u, 2u, 9u, 25u, 49u}) {
    for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
      Network net = random_network(FuzzyType::type2, 2, m, 3, 100 + m, r, {0});
      for (int t = 0; t < 200; ++t) {
        const Eigen::VectorXd x = random_input(net.n_inputs(), rng);
        const Eigen::VectorXd y = net.evaluate(x);
        const auto ref = reference_output(net, x);
        for (Eigen::Index k = 0; k < 3; ++k) {
          ASSERT_NEAR(net.y_left(k), ref.y_l(k), 1e-12) << "m " << m << " reducer " << to_string(r);
          ASSERT_NEAR(net.y_right(k), ref.y_r(k), 1e-12);
          ASSERT_NEAR(y(k), ref.y(k), 1e-12);
          ASSERT_LE(net.y_left(k), net.y_right(k) + 1e-12);
        }
      }
    }
  }
}

TEST(Network, NormalisationIsApplied) {
  NetworkConfig cfg;
  cfg.shape.n_external = 2;
  cfg.shape.n_rules = 4;
  cfg.shape.n_outputs = 1;
  cfg.normalisation.offset = Eigen::Vector2d(0.5, -2.0);
  cfg.normalisation.scale = Eigen::Vector2d(0.1, 4.0);
  Network net(cfg);
  Network ref_net = random_network(FuzzyType::type2, 2, 4, 1, 3);
  net.set_parameters(ref_net.parameters());
  const Eigen::Vector2d x(0.57, 1.0);
  const Eigen::Vector2d u((0.57 - 0.5) / 0.1, (1.0 + 2.0) / 4.0);
  EXPECT_NEAR(net.evaluate(x)(0), ref_net.evaluate(u)(0), 1e-14);
  EXPECT_NEAR(net.normalised_input()(0), u(0), 1e-15);
}

TEST(Network, FarFromEveryRuleStaysFinite) {
  // Every firing strength would underflow to 0 (0/0); the log-domain shift avoids it.
  Network net = random_network(FuzzyType::type2, 3, 9, 2, 9);
  const Eigen::Vector3d x(300.0, -250.0, 400.0);
  const Eigen::VectorXd& y = net.evaluate(x);
  EXPECT_TRUE(y.allFinite());
}

// A 2-input, 4-rule, 2-output type-1 system computed by hand:
// f_i = exp(-(u1-c_1i)^2/s_1i^2 - (u2-c_2i)^2/s_2i^2), y_k = sum f_i sw_ik w_ik / sum f_i sw_ik.
TEST(TypeOneTwin, EqualsHandComputedSystem) {
  NetworkConfig cfg;
  cfg.shape.n_external = 2;
  cfg.shape.n_rules = 4;
  cfg.shape.n_outputs = 2;
  cfg.shape.type = FuzzyType::type1;
  Network net(cfg);
  const double cx[4] = {-0.5, 0.5, -0.5, 0.5};
  const double cy[4] = {-0.5, -0.5, 0.5, 0.5};
  const double sx[4] = {0.6, 0.7, 0.8, 0.9};
  const double sy[4] = {1.0, 0.5, 0.75, 0.6};
  const double w[2][4] = {{1.0, -2.0, 3.0, 0.5}, {-1.0, 0.25, 2.0, 4.0}};
  const double sw[2][4] = {{1.0, 1.0, 1.0, 1.0}, {0.5, 2.0, 1.0, 1.5}};
  Eigen::VectorXd th = net.parameters();
  for (Eigen::Index i = 0; i < 4; ++i) {
    th(net.param_index(ParamKind::c1, 0, i)) = cx[i];
    th(net.param_index(ParamKind::c2, 0, i)) = cx[i];
    th(net.param_index(ParamKind::c1, 1, i)) = cy[i];
    th(net.param_index(ParamKind::c2, 1, i)) = cy[i];
    th(net.param_index(ParamKind::sigma, 0, i)) = sx[i];
    th(net.param_index(ParamKind::sigma, 1, i)) = sy[i];
    for (Eigen::Index k = 0; k < 2; ++k) {
      th(net.param_index(ParamKind::cw1, i, k)) = w[k][i];
      th(net.param_index(ParamKind::cw2, i, k)) = w[k][i];
      th(net.param_index(ParamKind::sigma_w, i, k)) = sw[k][i];
    }
  }
  net.set_parameters(th);

  const double u1 = 0.2, u2 = -0.3;
  // Rule by rule, exponents written out:
  const double f0 = std::exp(-(0.7 * 0.7) / 0.36 - (0.2 * 0.2) / 1.0);      // (u1+0.5)=0.7, (u2+0.5)=0.2
  const double f1 = std::exp(-(0.3 * 0.3) / 0.49 - (0.2 * 0.2) / 0.25);     // (u1-0.5)=-0.3
  const double f2 = std::exp(-(0.7 * 0.7) / 0.64 - (0.8 * 0.8) / 0.5625);   // (u2-0.5)=-0.8
  const double f3 = std::exp(-(0.3 * 0.3) / 0.81 - (0.8 * 0.8) / 0.36);
  const double y0 = (f0 * 1.0 + f1 * -2.0 + f2 * 3.0 + f3 * 0.5) / (f0 + f1 + f2 + f3);
  const double y1 = (f0 * 0.5 * -1.0 + f1 * 2.0 * 0.25 + f2 * 1.0 * 2.0 + f3 * 1.5 * 4.0) /
                    (f0 * 0.5 + f1 * 2.0 + f2 * 1.0 + f3 * 1.5);

  for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
    net.set_reducer(r);
    const Eigen::VectorXd& y = net.evaluate(Eigen::Vector2d(u1, u2));
    EXPECT_NEAR(y(0), y0, 1e-14);
    EXPECT_NEAR(y(1), y1, 1e-14);
    EXPECT_NEAR(net.y_left(0), net.y_right(0), 1e-14);  // crisp: the interval collapses
    EXPECT_NEAR(net.y_left(1), net.y_right(1), 1e-14);
  }
}

TEST(TypeOneTwin, SameCodePathAsTypeTwoWithCollapsedIntervals) {
  // A type-2 network whose footprints happen to be zero gives bit-identical
  // outputs to the type-1 network with the same parameters.
  Network t1 = random_network(FuzzyType::type1, 3, 9, 2, 77, Reducer::ekm, {1});
  NetworkConfig cfg = t1.config();
  cfg.shape.type = FuzzyType::type2;
  Network t2(cfg);
  t2.set_parameters(t1.parameters());
  std::mt19937_64 rng(3);
  for (int t = 0; t < 500; ++t) {
    const Eigen::VectorXd x = random_input(t1.n_inputs(), rng);
    const Eigen::VectorXd a = t1.evaluate(x);
    const Eigen::VectorXd b = t2.evaluate(x);
    ASSERT_EQ(a, b);
  }
}

TEST(Network, RejectsBadConfigurationAndParameters) {
  NetworkConfig cfg;
  cfg.shape.n_external = 0;
  cfg.shape.n_rules = 0;
  cfg.shape.n_outputs = 2;
  cfg.shape.recurrent_outputs = {2};
  try {
    Network bad(cfg);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("shape.n_rules"), std::string::npos) << what;
    EXPECT_NE(what.find("shape.recurrent_outputs[0]"), std::string::npos) << what;
  }

  Network net = random_network(FuzzyType::type2, 2, 4, 1, 1);
  Eigen::VectorXd th = net.parameters();
  th(net.param_index(ParamKind::c1, 1, 2)) = th(net.param_index(ParamKind::c2, 1, 2)) + 0.1;
  try {
    net.set_parameters(th);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("antecedents.c1[1][2]"), std::string::npos) << e.what();
  }
  th = net.parameters();
  th(net.param_index(ParamKind::sigma_w, 3, 0)) = 0.0;
  EXPECT_THROW(net.set_parameters(th), std::invalid_argument);

  Network t1 = random_network(FuzzyType::type1, 2, 4, 1, 1);
  th = t1.parameters();
  th(t1.param_index(ParamKind::cw2, 0, 0)) += 0.5;  // cw1 < cw2 is fine for type 2, not type 1
  EXPECT_THROW(t1.set_parameters(th), std::invalid_argument);
}

TEST(Network, ProjectionRestoresTheValidSet) {
  Network net = random_network(FuzzyType::type2, 2, 4, 2, 4);
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(net.n_parameters());
  const Eigen::Index c1 = net.param_index(ParamKind::c1, 0, 1), c2 = net.param_index(ParamKind::c2, 0, 1);
  delta(c1) = 5.0;  // pushes c1 far beyond c2
  delta(net.param_index(ParamKind::sigma, 1, 3)) = -10.0;
  delta(net.param_index(ParamKind::sigma_w, 2, 1)) = -10.0;
  const double before_c1 = net.parameters()(c1), before_c2 = net.parameters()(c2);
  net.apply_step(delta);
  EXPECT_TRUE(net.check_parameters(net.parameters()).empty());
  EXPECT_DOUBLE_EQ(net.parameters()(c1), 0.5 * (before_c1 + 5.0 + before_c2));
  EXPECT_EQ(net.parameters()(c1), net.parameters()(c2));
  EXPECT_EQ(net.parameters()(net.param_index(ParamKind::sigma, 1, 3)), net.config().limits.sigma_min);
  EXPECT_EQ(net.parameters()(net.param_index(ParamKind::sigma_w, 2, 1)), net.config().limits.sigma_w_min);
}

TEST(Network, SwitchPointsAreExposedAndConsistent) {
  Network net = random_network(FuzzyType::type2, 2, 9, 2, 8, Reducer::km);
  std::mt19937_64 rng(5);
  for (int t = 0; t < 100; ++t) {
    net.evaluate(random_input(2, rng));
    for (Eigen::Index k = 0; k < 2; ++k) {
      const Eigen::Index L = net.switch_left(k), R = net.switch_right(k);
      ASSERT_GE(L, 1);
      ASSERT_LE(L, 8);
      ASSERT_GE(R, 1);
      ASSERT_LE(R, 8);
      // Recompute y_l from L with the network's own firing strengths.
      double num = 0.0, den = 0.0;
      for (Eigen::Index p = 0; p < 9; ++p) {
        const Eigen::Index r = net.left_rule_order(p, k);
        const double f = p < L ? net.upper_firing()(r) : net.lower_firing()(r);
        const double w = f * net.block(ParamKind::sigma_w)(r, k);
        num += w * net.block(ParamKind::cw1)(r, k);
        den += w;
      }
      ASSERT_NEAR(num / den, net.y_left(k), 1e-12);
    }
  }
}

}  // namespace
}  // namespace hil::fuzzy
