// hil train: saved weights reproduce the recorded metrics, training is
// reproducible, the online step lowers its documented cost, and every gain
// set published with online learning on passes control::check_gains.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>

#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/sim/tuner_loading.h"
#include "train.h"

using namespace hil;

namespace {

const std::string kRoot = HIL_SOURCE_DIR;
const std::string kW2 = kRoot + "/configs/tuners/type2_default.json";
const std::string kW1 = kRoot + "/configs/tuners/type1_default.json";

train::Condition bump_case() { return train::evaluation_cases().front().condition; }

nlohmann::json reference() {
  std::ifstream in(kRoot + "/tests/train/data/reference_metrics.json");
  return nlohmann::json::parse(in);
}

}  // namespace

// Relative tolerance 1e-6: the run is deterministic; the margin only absorbs
// the decimal round trip of the recorded numbers and libm differences.
TEST(TrainedWeights, ReproduceRecordedMetrics) {
  const auto ref = reference();
  for (const auto& [key, mode, path] :
       {std::tuple{"type2_bump", config::ControllerMode::type2, kW2},
        std::tuple{"type1_bump", config::ControllerMode::type1, kW1}}) {
    train::Controller ctl;
    ctl.mode = mode;
    ctl.weights = path;
    const auto f = train::run(train::make_scenario(bump_case(), ctl));
    const auto& r = ref.at(key);
    EXPECT_NEAR(f.rms_z_s, r.at("rms_z_s_m").get<double>(), 1e-6 * r.at("rms_z_s_m").get<double>()) << key;
    EXPECT_NEAR(f.rms_dz_s, r.at("rms_dz_s_mps").get<double>(), 1e-6 * r.at("rms_dz_s_mps").get<double>()) << key;
    EXPECT_NEAR(f.rms_ddz_s, r.at("rms_ddz_s_mps2").get<double>(), 1e-6 * r.at("rms_ddz_s_mps2").get<double>())
        << key;
    EXPECT_NEAR(f.rms_wk, r.at("rms_wk_mps2").get<double>(), 1e-6 * r.at("rms_wk_mps2").get<double>()) << key;
    EXPECT_EQ(f.rejected_gains, 0u) << key;
  }
}

TEST(Training, BitReproducibleWithSameSeed) {
  train::Condition c = bump_case();
  c.duration_s = 1.5;
  const std::vector<train::Condition> conds{c};
  const std::vector<Gains> targets{train::tuner_base_gains()};
  const auto ranges = train::tuner_ranges();
  const auto d1 = train::build_dataset(conds, targets, ranges, 50, 1.0, 7);
  const auto d2 = train::build_dataset(conds, targets, ranges, 50, 1.0, 7);
  ASSERT_EQ(d1.inputs, d2.inputs);
  ASSERT_EQ(d1.targets, d2.targets);
  train::NetOptions o;
  o.epochs = 5;
  o.batch = 8;
  o.seed = 7;
  for (const auto type : {fuzzy::FuzzyType::type2, fuzzy::FuzzyType::type1}) {
    std::vector<double> l1, l2;
    const auto a = train::train_network(d1, type, o, &l1);
    const auto b = train::train_network(d2, type, o, &l2);
    EXPECT_EQ(a.network().parameters(), b.network().parameters());  // bit for bit
    EXPECT_EQ(l1, l2);
    EXPECT_LT(l1.back(), l1.front());
    o.seed = 8;
    const auto c2 = train::train_network(d1, type, o, nullptr);
    EXPECT_NE(a.network().parameters(), c2.network().parameters());
    o.seed = 7;
  }
}

// The documented cost: J = ½ (z̈_s + (T/m_s)(ḟ_d(λ) − ḟ_d(λ_ref)))². A state with
// z̈_s > 0 far inside no boundary layer: the step must change the next gains so
// that the force law's ḟ_d falls (less upward force rate), lowering J.
TEST(OnlineStep, LowersDocumentedCost) {
  train::Controller ctl;
  ctl.mode = config::ControllerMode::type2;
  ctl.weights = kW2;
  const auto sc = train::make_scenario(bump_case(), ctl);
  config::TunerConfig on = sc.controller.tuner;
  on.online = true;
  on.learning_rate = 10.0;
  on.max_step = 0.05;
  config::TunerConfig off = on;
  off.online = false;
  fuzzy::TunerStage learner = sim::make_tuner_stage(on, config::ControllerMode::type2);
  fuzzy::TunerStage frozen = sim::make_tuner_stage(off, config::ControllerMode::type2);

  PlantState st;
  st.z_s_m = 0.01;
  st.dz_s_mps = 0.1;
  st.ddz_s_mps2 = 2.0;
  ForceDemand fd;
  fd.s = 1.0;
  ValveCommand vc;
  const double T = 1e-3;
  const double m_s = sc.controller.control.force.vehicle.m_s_kg;
  auto fdot = [&](const Gains& g) {
    control::ForceLoop loop(sc.controller.control.force);
    loop.reset(0.0);
    return loop.update(st, g).df_d_nps;
  };
  double j_before = 0.0, j_after = 0.0;
  for (int k = 0; k < 2; ++k) {
    st.t_s = k * T;
    st.stamp.frame_seq = static_cast<std::uint64_t>(k);
    const Gains ga = learner.update(st, fd, vc);
    const Gains gb = frozen.update(st, fd, vc);
    if (k == 1) {
      const double ref = fdot(gb);
      j_before = 0.5 * st.ddz_s_mps2 * st.ddz_s_mps2;
      const double next = st.ddz_s_mps2 + T / m_s * (fdot(ga) - ref);
      j_after = 0.5 * next * next;
    }
  }
  EXPECT_GT(learner.learn_steps(), 0u);
  EXPECT_LT(j_after, j_before);

  // The analytic gradient agrees in sign with finite differences of the force law.
  const Gains g = frozen.tuner().last_gains();
  double grad[fuzzy::kLambdaCount];
  fuzzy::online_cost_gradient(st, g, T, grad);
  for (std::size_t i = 0; i < 3; ++i) {
    Gains gp = g;
    const double h = 1e-6 * fuzzy::gain_value(g, i);
    fuzzy::set_gain_value(gp, i, fuzzy::gain_value(g, i) + h);
    const double fd_grad = st.ddz_s_mps2 * T / m_s * (fdot(gp) - fdot(g)) / h;
    EXPECT_NEAR(grad[i], fd_grad, 0.1 * std::abs(fd_grad) + 1e-9) << "lambda" << i + 1;
  }
}

TEST(OnlineStep, EveryPublishedGainSetIsHurwitz) {
  train::Controller ctl;
  ctl.mode = config::ControllerMode::type2;
  ctl.weights = kW2;
  ctl.online = true;
  ctl.learning_rate = 10.0;  // aggressive on purpose
  ctl.max_step = 0.05;
  train::Condition c = bump_case();
  c.duration_s = 3.0;
  std::size_t rows = 0, bad = 0;
  const auto f = train::run(train::make_scenario(c, ctl), [&](const run::RunRow& r) {
    Gains g = train::tuner_base_gains();
    g.lambda1 = r.lambda1;
    g.lambda2 = r.lambda2;
    g.lambda3 = r.lambda3;
    g.lambda4 = r.lambda4;
    g.lambda5 = r.lambda5;
    ++rows;
    if (!control::check_gains(g).ok()) ++bad;
  });
  EXPECT_EQ(rows, 3000u);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(f.rejected_gains, 0u);
}
