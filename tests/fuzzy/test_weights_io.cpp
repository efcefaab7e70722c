// Weights file: exact round trip and every load error.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "hil/fuzzy/training.h"
#include "hil/fuzzy/weights_io.h"
#include "test_util.h"

namespace hil::fuzzy {
namespace {

using json = nlohmann::ordered_json;

Network trained_network(FuzzyType type) {
  NetworkConfig cfg;
  cfg.shape = NetworkShape{2, 5, 9, {0, 3}, type};
  cfg.normalisation.offset = Eigen::Vector4d(0.1, -0.2, 0.0, 1.0);
  cfg.normalisation.scale = Eigen::Vector4d(0.5, 2.0, 3.0, 0.25);
  cfg.reducer = Reducer::ekm;
  Network net(cfg);
  initialise(net, InitOptions{});
  // A few training steps so the numbers are "ugly" (full 17-digit mantissas).
  std::mt19937_64 rng(1);
  Dataset d{Eigen::MatrixXd(4, 40), Eigen::MatrixXd(5, 40)};
  for (Eigen::Index s = 0; s < 40; ++s) {
    d.inputs.col(s) = test::random_input(4, rng);
    for (Eigen::Index k = 0; k < 5; ++k) d.targets(k, s) = std::sin(d.inputs(0, s) + static_cast<double>(k));
  }
  OfflineOptions o;
  o.epochs = 3;
  (void)train_offline(net, d, o);
  return net;
}

std::string good_json(FuzzyType type = FuzzyType::type2) {
  GainRanges r;
  r.range[2].scale = GainScale::linear;
  hil::Gains base;
  base.lambda1 = 25.0;
  return weights_to_json(trained_network(type), r, base);
}

TEST(WeightsIo, RoundTripReproducesOutputsExactly) {
  for (FuzzyType type : {FuzzyType::type2, FuzzyType::type1}) {
    Network net = trained_network(type);
    GainRanges ranges;
    ranges.range[4] = {0.02, 7.5, GainScale::linear};
    hil::Gains base;
    base.phi_valve = 0.123456789012345678;
    const std::string path = ::testing::TempDir() + "/fuzzy_weights_roundtrip.json";
    save_weights(path, net, ranges, base);
    WeightsFile back = load_weights(path);
    std::remove(path.c_str());

    EXPECT_EQ(back.network.parameters(), net.parameters());
    EXPECT_EQ(back.network.shape().recurrent_outputs, net.shape().recurrent_outputs);
    EXPECT_EQ(back.network.shape().type, type);
    EXPECT_EQ(back.network.reducer(), Reducer::ekm);
    EXPECT_EQ(back.network.config().normalisation.scale, net.config().normalisation.scale);
    EXPECT_EQ(back.gain_ranges.range[4].hi, 7.5);
    EXPECT_EQ(back.gain_ranges.range[4].scale, GainScale::linear);
    EXPECT_EQ(back.base_gains.phi_valve, base.phi_valve);
    std::mt19937_64 rng(2);
    for (int t = 0; t < 200; ++t) {
      const Eigen::VectorXd x = test::random_input(4, rng);
      const Eigen::VectorXd a = net.evaluate(x);
      const Eigen::VectorXd b = back.network.evaluate(x);
      ASSERT_EQ(a, b);  // bit for bit
    }
  }
}

// Applies `edit` to a valid file and expects a load error naming `field`.
void expect_error(const std::string& field, const std::function<void(json&)>& edit,
                  FuzzyType type = FuzzyType::type2) {
  json j = json::parse(good_json(type));
  edit(j);
  try {
    (void)weights_from_json(j.dump());
    ADD_FAILURE() << "no error for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << "message: " << e.what();
  }
}

TEST(WeightsIo, EveryLoadErrorNamesItsField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_error("format", [](json& j) { j["format"] = "something_else"; });
  expect_error("format_version", [](json& j) { j["format_version"] = 2; });
  expect_error("type", [](json& j) { j["type"] = "type3"; });
  expect_error("reducer", [](json& j) { j["reducer"] = "nie_tan"; });
  expect_error("shape", [](json& j) { j.erase("shape"); });
  expect_error("extra_key", [](json& j) { j["extra_key"] = 1; });
  expect_error("shape.n_outputs", [](json& j) { j["shape"]["n_outputs"] = 7; });
  expect_error("shape.n_rules", [](json& j) { j["shape"]["n_rules"] = -3; });
  expect_error("shape.n_rules", [](json& j) { j["shape"]["n_rules"] = "nine"; });
  expect_error("shape.recurrent_outputs[1]", [](json& j) { j["shape"]["recurrent_outputs"][1] = 5; });
  expect_error("normalisation.scale", [](json& j) { j["normalisation"]["scale"].erase(0); });
  expect_error("normalisation.scale[1]", [](json& j) { j["normalisation"]["scale"][1] = 0.0; });
  expect_error("limits.sigma_min", [](json& j) { j["limits"]["sigma_min"] = -1.0; });
  // Wrong shapes.
  expect_error("antecedents.c1", [](json& j) { j["antecedents"]["c1"].erase(0); });
  expect_error("antecedents.c1[2]", [](json& j) { j["antecedents"]["c1"][2].push_back(0.0); });
  expect_error("consequents.cw2[8]", [](json& j) { j["consequents"]["cw2"][8].erase(0); });
  // A shape that disagrees with the arrays: the first array that does not fit is named.
  expect_error("antecedents.c1[0]", [](json& j) { j["shape"]["n_rules"] = 8; });
  // Non-finite (JSON has no NaN: it is written as null) and wrong types.
  expect_error("antecedents.c2[0][3]", [nan](json& j) { j["antecedents"]["c2"][0][3] = nan; });
  expect_error("antecedents.sigma[1][1]", [](json& j) { j["antecedents"]["sigma"][1][1] = "wide"; });
  expect_error("consequents.cw1[4][2]",
               [](json& j) { j["consequents"]["cw1"][4][2] = std::numeric_limits<double>::infinity(); });
  // Ordering and positivity.
  expect_error("antecedents.c1[1][4]", [](json& j) {
    j["antecedents"]["c1"][1][4] = j["antecedents"]["c2"][1][4].get<double>() + 0.01;
  });
  expect_error("consequents.cw1[3][0]", [](json& j) {
    j["consequents"]["cw1"][3][0] = j["consequents"]["cw2"][3][0].get<double>() + 0.01;
  });
  expect_error("antecedents.sigma[0][0]", [](json& j) { j["antecedents"]["sigma"][0][0] = 0.0; });
  expect_error("antecedents.sigma[3][8]", [](json& j) { j["antecedents"]["sigma"][3][8] = -0.5; });
  expect_error("consequents.sigma_w[2][1]", [](json& j) { j["consequents"]["sigma_w"][2][1] = 0.0; });
  // Type 1 needs collapsed intervals.
  expect_error("antecedents.c1[0][0]", [](json& j) {
    j["antecedents"]["c1"][0][0] = j["antecedents"]["c1"][0][0].get<double>() - 0.1;
  }, FuzzyType::type1);
  // Gains.
  expect_error("gain_ranges.lambda2.lo", [](json& j) { j["gain_ranges"]["lambda2"]["lo"] = 0.0; });
  expect_error("gain_ranges.lambda5.hi", [](json& j) { j["gain_ranges"]["lambda5"]["hi"] = 0.001; });
  expect_error("gain_ranges.phi_force.scale", [](json& j) { j["gain_ranges"]["phi_force"]["scale"] = "cubic"; });
  expect_error("gain_ranges.eps_valve", [](json& j) { j["gain_ranges"].erase("eps_valve"); });
  expect_error("base_gains.lambda3", [](json& j) { j["base_gains"]["lambda3"] = -6.0; });
}

TEST(WeightsIo, BadTextAndMissingFile) {
  try {
    (void)weights_from_json("{ not json");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
  EXPECT_THROW((void)weights_from_json("[1, 2]"), std::invalid_argument);
  // A literal that overflows a double must not load as infinity.
  std::string t = good_json();
  const auto pos = t.find("\"sigma_min\": ");
  ASSERT_NE(pos, std::string::npos);
  const auto start = pos + 13;
  t.replace(start, t.find_first_of(",\n}", start) - start, "1e400");
  EXPECT_THROW((void)weights_from_json(t), std::invalid_argument);
  try {
    (void)load_weights("/nonexistent/dir/weights.json");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/weights.json"), std::string::npos);
  }
}

TEST(WeightsIo, DocumentedLayout) {
  const json j = json::parse(good_json());
  EXPECT_EQ(j["format"], kWeightsFormatName);
  EXPECT_EQ(j["format_version"], kWeightsFormatVersion);
  EXPECT_EQ(j["type"], "type2");
  EXPECT_EQ(j["antecedents"]["c1"].size(), 4u);     // [input][rule]
  EXPECT_EQ(j["antecedents"]["c1"][0].size(), 9u);
  EXPECT_EQ(j["consequents"]["cw1"].size(), 9u);    // [rule][output]
  EXPECT_EQ(j["consequents"]["cw1"][0].size(), 5u);
  EXPECT_EQ(j["gain_ranges"]["lambda3"]["scale"], "linear");
  EXPECT_EQ(j["base_gains"]["lambda1"], 25.0);
}

}  // namespace
}  // namespace hil::fuzzy
