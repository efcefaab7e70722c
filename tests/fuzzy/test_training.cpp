// Initialisation, offline training, online steps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "hil/fuzzy/training.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

using test::random_network;

Network make_net(FuzzyType type, std::size_t n_rules, std::size_t n_outputs = 2) {
  NetworkConfig cfg;
  cfg.shape.n_external = 2;
  cfg.shape.n_rules = n_rules;
  cfg.shape.n_outputs = n_outputs;
  cfg.shape.type = type;
  Network net(cfg);
  initialise(net, InitOptions{});
  return net;
}

// Smooth target on [-1, 1]^2, two outputs.
Dataset smooth_dataset(std::size_t samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Dataset d{Eigen::MatrixXd(2, static_cast<Eigen::Index>(samples)), Eigen::MatrixXd(2, static_cast<Eigen::Index>(samples))};
  for (Eigen::Index s = 0; s < d.inputs.cols(); ++s) {
    const double a = test::uni(rng, -1.0, 1.0), b = test::uni(rng, -1.0, 1.0);
    d.inputs.col(s) << a, b;
    d.targets.col(s) << 0.5 * std::sin(1.5 * a) + 0.3 * b, a * b - 0.2;
  }
  return d;
}

TEST(Init, GridForPerfectPowersLatinHypercubeOtherwise) {
  Network grid = make_net(FuzzyType::type2, 9);
  std::set<std::pair<double, double>> centres;
  for (Eigen::Index i = 0; i < 9; ++i) {
    const double c1x = grid.block(ParamKind::c1)(0, i), c2x = grid.block(ParamKind::c2)(0, i);
    const double c1y = grid.block(ParamKind::c1)(1, i), c2y = grid.block(ParamKind::c2)(1, i);
    EXPECT_LT(c1x, c2x);  // type 2 has a footprint
    centres.insert({0.5 * (c1x + c2x), 0.5 * (c1y + c2y)});
  }
  EXPECT_EQ(centres.size(), 9u);
  for (const auto& [x, y] : centres) {
    EXPECT_NEAR(std::abs(x) * (std::abs(x) - 1.0), 0.0, 1e-12);  // on {-1, 0, 1}
    EXPECT_NEAR(std::abs(y) * (std::abs(y) - 1.0), 0.0, 1e-12);
  }
  // 7 rules on 2 inputs: no grid; each input still gets 7 evenly spaced centres.
  Network lhs = make_net(FuzzyType::type1, 7);
  for (Eigen::Index j = 0; j < 2; ++j) {
    std::set<long> levels;
    for (Eigen::Index i = 0; i < 7; ++i) {
      EXPECT_EQ(lhs.block(ParamKind::c1)(j, i), lhs.block(ParamKind::c2)(j, i));  // type 1: no footprint
      levels.insert(std::lround((lhs.block(ParamKind::c1)(j, i) + 1.0) * 3.0));
    }
    EXPECT_EQ(levels.size(), 7u);
  }
}

TEST(Init, SeededAndReproducible) {
  Network a = make_net(FuzzyType::type2, 7), b = make_net(FuzzyType::type2, 7);
  EXPECT_EQ(a.parameters(), b.parameters());
  InitOptions other;
  other.seed = 12345;
  initialise(b, other);
  EXPECT_NE(a.parameters(), b.parameters());
}

TEST(Offline, AdamReducesLossOnASmoothTarget) {
  Network net = make_net(FuzzyType::type2, 9);
  const Dataset data = smooth_dataset(300, 1);
  OfflineOptions o;
  o.epochs = 60;
  o.learning_rate = 0.02;
  const auto hist = train_offline(net, data, o);
  ASSERT_EQ(hist.size(), 61u);
  EXPECT_LT(hist.back(), 0.1 * hist.front()) << "initial " << hist.front() << " final " << hist.back();
  EXPECT_TRUE(net.check_parameters(net.parameters()).empty());
  RecordProperty("initial_mse", std::to_string(hist.front()));
  RecordProperty("final_mse", std::to_string(hist.back()));
}

TEST(Offline, PlainGradientDescentReducesLoss) {
  Network net = make_net(FuzzyType::type2, 9);
  const Dataset data = smooth_dataset(200, 2);
  OfflineOptions o;
  o.optimiser = Optimiser::gradient_descent;
  o.learning_rate = 0.5;
  o.epochs = 40;
  o.batch_size = 16;
  const auto hist = train_offline(net, data, o);
  EXPECT_LT(hist.back(), 0.5 * hist.front()) << "initial " << hist.front() << " final " << hist.back();
}

TEST(Offline, TypeOneStaysTypeOne) {
  Network net = make_net(FuzzyType::type1, 9);
  const Dataset data = smooth_dataset(200, 3);
  OfflineOptions o;
  o.epochs = 30;
  const auto hist = train_offline(net, data, o);
  EXPECT_LT(hist.back(), 0.2 * hist.front());
  EXPECT_EQ(net.block(ParamKind::c1), net.block(ParamKind::c2));
  EXPECT_EQ(net.block(ParamKind::cw1), net.block(ParamKind::cw2));
}

TEST(Offline, BitForBitReproducibleWithTheSameSeed) {
  const Dataset data = smooth_dataset(150, 4);
  OfflineOptions o;
  o.epochs = 15;
  o.batch_size = 10;
  Network a = make_net(FuzzyType::type2, 9), b = make_net(FuzzyType::type2, 9);
  const auto ha = train_offline(a, data, o);
  const auto hb = train_offline(b, data, o);
  EXPECT_EQ(ha, hb);                          // exact, not near
  EXPECT_EQ(a.parameters(), b.parameters());  // exact
  Network c = make_net(FuzzyType::type2, 9);
  o.seed = 99;
  const auto hc = train_offline(c, data, o);
  EXPECT_NE(ha, hc);  // a different shuffle gives a different path
}

TEST(Offline, RejectsBadOptionsAndData) {
  Network net = make_net(FuzzyType::type2, 4);
  Dataset data = smooth_dataset(10, 5);
  OfflineOptions o;
  o.learning_rate = -1.0;
  EXPECT_THROW(train_offline(net, data, o), std::invalid_argument);
  o = {};
  data.targets.resize(3, 10);
  EXPECT_THROW(train_offline(net, data, o), std::invalid_argument);
}

TEST(Dataset, TeacherForcingFillsRecurrentSlotsWithPreviousTargets) {
  NetworkShape shape{1, 2, 4, {1}, FuzzyType::type2};
  Eigen::MatrixXd ext(1, 3), tgt(2, 3);
  ext << 10, 11, 12;
  tgt << 1, 2, 3, 4, 5, 6;
  const Dataset d = make_sequence_dataset(shape, ext, tgt, Eigen::Vector2d(-1.0, -2.0));
  ASSERT_EQ(d.inputs.rows(), 2);
  EXPECT_EQ(d.inputs(0, 0), 10.0);
  EXPECT_EQ(d.inputs(1, 0), -2.0);  // initial output of output 1
  EXPECT_EQ(d.inputs(1, 1), 4.0);   // target of output 1 at t = 0
  EXPECT_EQ(d.inputs(1, 2), 5.0);
  EXPECT_EQ(d.targets, tgt);
}

TEST(Online, DisabledDoesNothing) {
  Network net = random_network(FuzzyType::type2, 2, 9, 2, 1);
  OnlineTrainer tr(net);
  net.evaluate(Eigen::Vector2d(0.1, 0.2));
  const Eigen::VectorXd before = net.parameters();
  const double dJ[2] = {1.0, -1.0};
  const auto r = tr.step(net, dJ, OnlineOptions{});  // enabled = false by default
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(net.parameters(), before);
}

TEST(Online, NeedsAFreshForwardPass) {
  // After a step the cached forward pass belongs to the old parameters: a
  // second step (or gradient) without evaluate() must refuse, not mix them.
  Network net = random_network(FuzzyType::type2, 2, 9, 1, 4);
  OnlineTrainer tr(net);
  OnlineOptions o;
  o.enabled = true;
  const double dJ = 1.0;
  EXPECT_FALSE(tr.step(net, &dJ, o).applied);  // never evaluated
  net.evaluate(Eigen::Vector2d(0.1, 0.2));
  EXPECT_TRUE(net.has_forward_pass());
  EXPECT_TRUE(tr.step(net, &dJ, o).applied);
  EXPECT_FALSE(net.has_forward_pass());
  EXPECT_FALSE(tr.step(net, &dJ, o).applied);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(net.n_parameters());
  EXPECT_FALSE(net.accumulate_gradient(Eigen::VectorXd::Ones(1), g));
  EXPECT_EQ(g, Eigen::VectorXd::Zero(net.n_parameters()));
}

TEST(Online, RespectsBoundsAndMaximumStep) {
  std::mt19937_64 rng(9);
  for (FuzzyType type : {FuzzyType::type2, FuzzyType::type1}) {
    Network net = random_network(type, 2, 9, 3, 2, Reducer::eiasc, {0});
    OnlineTrainer tr(net);
    OnlineOptions o;
    o.enabled = true;
    o.learning_rate = 50.0;  // huge on purpose: every step would break the bounds unclipped
    o.max_step = 0.05;
    int clipped = 0;
    for (int t = 0; t < 2000; ++t) {
      net.evaluate(test::random_input(net.n_inputs(), rng));
      const double dJ[3] = {test::uni(rng, -5, 5), test::uni(rng, -5, 5), test::uni(rng, -5, 5)};
      const Eigen::VectorXd before = net.parameters();
      const auto r = tr.step(net, dJ, o);
      ASSERT_TRUE(r.applied);
      clipped += r.clipped ? 1 : 0;
      const double change = (net.parameters() - before).cwiseAbs().maxCoeff();
      ASSERT_LE(change, o.max_step * (1.0 + 1e-12));
      ASSERT_EQ(change, r.max_change);
      ASSERT_TRUE(net.check_parameters(net.parameters()).empty())
          << describe(net.check_parameters(net.parameters()));
    }
    EXPECT_GT(clipped, 1000);
  }
}

TEST(Online, SmallStepReducesTheSquaredError) {
  Network net = random_network(FuzzyType::type2, 2, 9, 1, 3);
  OnlineTrainer tr(net);
  OnlineOptions o;
  o.enabled = true;
  o.learning_rate = 0.02;
  o.max_step = 1.0;
  const Eigen::Vector2d x(0.3, -0.4);
  const double target = 1.5;
  const double e0 = net.evaluate(x)(0) - target;
  double prev = e0 * e0;
  for (int t = 0; t < 100; ++t) {
    const double e = net.evaluate(x)(0) - target;
    ASSERT_LE(e * e, prev * (1.0 + 1e-9)) << "step " << t;  // small steps never increase the error
    prev = e * e;
    const double dJ = 2.0 * e;
    tr.step(net, &dJ, o);
  }
  const double e1 = net.evaluate(x)(0) - target;
  EXPECT_LT(e1 * e1, 0.5 * e0 * e0);
}

}  // namespace
}  // namespace hil::fuzzy
