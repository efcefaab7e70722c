// GainTuner facade: recurrence, reset, bad samples, persistence, online learning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "hil/fuzzy/tuner.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

TunerConfig small_config(std::size_t n_rules = 9, std::size_t n_outputs = 5) {
  TunerConfig c;
  c.shape.n_external = 3;
  c.shape.n_rules = n_rules;
  c.shape.n_outputs = n_outputs;
  c.shape.recurrent_outputs.clear();
  for (std::size_t k = 0; k < n_outputs; ++k) c.shape.recurrent_outputs.push_back(k);
  return c;
}

TEST(Tuner, StartsNearTheBaseGains) {
  GainTuner tuner(small_config());
  const double x[3] = {0.1, -0.2, 0.3};
  const hil::Gains g = tuner.update(x);
  const hil::Gains base;  // the paper's (37)
  EXPECT_NEAR(g.lambda1 / base.lambda1, 1.0, 0.3);
  EXPECT_NEAR(g.lambda2 / base.lambda2, 1.0, 0.3);
  EXPECT_NEAR(g.lambda3 / base.lambda3, 1.0, 0.3);
  EXPECT_NEAR(g.lambda4 / base.lambda4, 1.0, 0.3);
  EXPECT_NEAR(g.lambda5 / base.lambda5, 1.0, 0.3);
  EXPECT_EQ(g.eps_force, base.eps_force);  // 5 outputs: eps/phi from base
  EXPECT_EQ(g.gains_seq, 1u);
  EXPECT_EQ(tuner.update(x).gains_seq, 2u);
}

TEST(Tuner, FeedsBackItsPreviousOutput) {
  GainTuner tuner(small_config());
  Network probe = tuner.network();  // same parameters, evaluated by hand
  const Eigen::VectorXd y0 = tuner.previous_output();
  const Eigen::Vector3d x1(0.3, 0.1, -0.5), x2(-0.4, 0.2, 0.9);
  tuner.update(x1);
  Eigen::VectorXd in(8);
  in << x1, y0;
  const Eigen::VectorXd y1 = probe.evaluate(in);
  EXPECT_EQ(tuner.previous_output(), y1);
  const hil::Gains g2 = tuner.update(x2);
  in << x2, y1;
  const Eigen::VectorXd y2 = probe.evaluate(in);
  EXPECT_EQ(tuner.previous_output(), y2);
  EXPECT_EQ(g2.lambda3, map_output(tuner.gain_ranges().range[2], y2(2)));
}

TEST(Tuner, ResetReproducesTheSequence) {
  GainTuner tuner(small_config(25));
  std::mt19937_64 rng(4);
  std::vector<Eigen::Vector3d> xs;
  for (int t = 0; t < 50; ++t) xs.push_back(test::random_input(3, rng));
  std::vector<double> first, second;
  for (const auto& x : xs) first.push_back(tuner.update(x).lambda2);
  tuner.reset();
  for (const auto& x : xs) second.push_back(tuner.update(x).lambda2);
  EXPECT_EQ(first, second);
}

TEST(Tuner, NonFiniteInputHoldsTheLastGoodGains) {
  GainTuner tuner(small_config());
  const double good[3] = {0.1, 0.2, 0.3};
  const hil::Gains g1 = tuner.update(good);
  const Eigen::VectorXd state = tuner.previous_output();
  const double bad[3] = {0.1, std::numeric_limits<double>::quiet_NaN(), 0.3};
  const hil::Gains g2 = tuner.update(bad);
  EXPECT_EQ(g2.gains_seq, g1.gains_seq);
  EXPECT_EQ(g2.lambda1, g1.lambda1);
  EXPECT_EQ(tuner.previous_output(), state);
  EXPECT_EQ(tuner.rejected_count(), 1u);
  const double inf[3] = {std::numeric_limits<double>::infinity(), 0.0, 0.0};
  tuner.update(inf);
  EXPECT_EQ(tuner.rejected_count(), 2u);
}

TEST(Tuner, SaveAndLoadGiveTheSameGainSequence) {
  GainTuner a(small_config(9, 9));
  const std::string path = ::testing::TempDir() + "/fuzzy_tuner.json";
  a.save(path);
  GainTuner b = GainTuner::from_file(path);
  std::remove(path.c_str());
  std::mt19937_64 rng(6);
  for (int t = 0; t < 100; ++t) {
    const Eigen::VectorXd x = test::random_input(3, rng);
    const hil::Gains ga = a.update(x), gb = b.update(x);
    ASSERT_EQ(ga.lambda1, gb.lambda1);
    ASSERT_EQ(ga.lambda5, gb.lambda5);
    ASSERT_EQ(ga.eps_valve, gb.eps_valve);  // 9 outputs: tuned
    ASSERT_EQ(ga.phi_force, gb.phi_force);
    ASSERT_TRUE(gains_admissible(ga));
  }
}

TEST(Tuner, OnlineLearningIsSwitchable) {
  TunerConfig cfg = small_config();
  cfg.online.learning_rate = 0.05;
  cfg.online.max_step = 0.01;
  GainTuner tuner(cfg);
  const double x[3] = {0.2, 0.1, -0.1};
  const double dJ[5] = {1.0, 0.0, 0.0, 0.0, 0.0};
  tuner.update(x);
  EXPECT_FALSE(tuner.learn(dJ).applied);  // off by default
  tuner.set_online_enabled(true);
  const Eigen::VectorXd before = tuner.network().parameters();
  const auto r = tuner.learn(dJ);
  EXPECT_TRUE(r.applied);
  EXPECT_LE(r.max_change, 0.01 * (1 + 1e-12));
  EXPECT_NE(tuner.network().parameters(), before);
  // Descending dJ/dy_0 = +1 lowers y_0 and hence lambda1.
  tuner.reset();
  GainTuner fresh(cfg);
  const double l_before = fresh.update(x).lambda1;
  const double l_after = tuner.update(x).lambda1;
  EXPECT_LT(l_after, l_before);
  // In gain units: dJ/dlambda chained through the mapping.
  const double dJg[5] = {0.0, 0.0, 0.0, -1.0, 0.0};
  EXPECT_TRUE(tuner.learn_from_gain_error(dJg).applied);
}

TEST(Tuner, RejectsBadConfig) {
  TunerConfig c = small_config();
  c.shape.n_outputs = 4;
  c.shape.recurrent_outputs = {0};
  c.gain_ranges.range[1].lo = -1.0;
  c.base_gains.lambda2 = 0.0;
  try {
    GainTuner t(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("shape.n_outputs"), std::string::npos) << w;
    EXPECT_NE(w.find("gain_ranges.lambda2.lo"), std::string::npos) << w;
    EXPECT_NE(w.find("base_gains.lambda2"), std::string::npos) << w;
  }
  EXPECT_FALSE(small_config().validate().size());
}

}  // namespace
}  // namespace hil::fuzzy
