// RoadParams: validation reports every problem with its key, the factory
// refuses invalid parameters, the text setter maps configuration keys.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hil/road/iso8608.h"
#include "hil/road/profiles.h"
#include "hil/road/road.h"

namespace hil::road {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool has_key(const std::vector<Problem>& ps, const std::string& key) {
  for (const auto& p : ps) {
    if (p.key == key) return true;
  }
  return false;
}

std::string message_of(const RoadParams& p) {
  try {
    (void)make_road(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RoadParams, DefaultsOfEveryTypeAreValid) {
  for (RoadType t : {RoadType::paper1, RoadType::step, RoadType::bump, RoadType::sine,
                     RoadType::iso8608}) {
    RoadParams p;
    p.type = t;
    EXPECT_TRUE(p.validate().empty()) << to_string(t);
    const auto road = make_road(p);
    ASSERT_NE(road, nullptr);
    EXPECT_FALSE(road->describe().empty());
  }
  RoadParams table;
  table.type = RoadType::table;
  EXPECT_TRUE(has_key(table.validate(), "road.file"));  // a file is required
}

TEST(RoadParams, DefaultsAreTheBriefs) {
  const RoadParams p;
  EXPECT_EQ(p.step.height_m, 0.10);
  EXPECT_EQ(p.step.start_s, 1.0);
  EXPECT_EQ(p.bump.height_m, 0.05);
  EXPECT_EQ(p.bump.length_s, 0.5);
  EXPECT_EQ(p.bump.start_s, 1.0);
}

TEST(RoadParams, ValidateReturnsEveryProblemWithItsKey) {
  RoadParams p;
  p.type = RoadType::bump;
  p.bump = {kNan, 0.0, -1.0};
  const auto ps = p.validate();
  ASSERT_EQ(ps.size(), 3u);
  EXPECT_EQ(ps[0].key, "road.height_m");
  EXPECT_EQ(ps[0].value, "nan");
  EXPECT_EQ(ps[1].key, "road.length_s");
  EXPECT_EQ(ps[1].value, "0");
  EXPECT_EQ(ps[2].key, "road.start_s");
  EXPECT_EQ(ps[2].value, "-1");
  for (const auto& q : ps) EXPECT_FALSE(q.why.empty());

  const std::string msg = message_of(p);
  EXPECT_NE(msg.find("road.height_m = nan"), std::string::npos) << msg;
  EXPECT_NE(msg.find("road.length_s = 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("road.start_s = -1"), std::string::npos) << msg;
}

TEST(RoadParams, OnlyTheSelectedTypeIsValidated) {
  RoadParams p;
  p.type = RoadType::step;
  p.bump.length_s = -5.0;  // not used by a step
  EXPECT_TRUE(p.validate().empty());
}

TEST(RoadParams, RangeChecks) {
  RoadParams p;
  p.type = RoadType::sine;
  p.sine = {2.0, 0.0, std::numeric_limits<double>::infinity(), 0.0};
  const auto ps = p.validate();
  EXPECT_TRUE(has_key(ps, "road.amplitude_m"));
  EXPECT_TRUE(has_key(ps, "road.frequency_hz"));
  EXPECT_TRUE(has_key(ps, "road.phase_rad"));

  p.type = RoadType::iso8608;
  p.iso8608.iso_class = 'J';
  p.iso8608.speed_mps = 0.0;
  p.iso8608.duration_s = -1.0;
  p.iso8608.fade_in_s = -0.1;
  const auto qs = p.validate();
  EXPECT_TRUE(has_key(qs, "road.iso_class"));
  EXPECT_TRUE(has_key(qs, "road.speed_mps"));
  EXPECT_TRUE(has_key(qs, "road.duration_s"));
  EXPECT_TRUE(has_key(qs, "road.fade_in_s"));

  Iso8608Params long_road;
  long_road.speed_mps = 50.0;
  long_road.duration_s = 3000.0;  // 150 km
  EXPECT_TRUE(has_key(long_road.validate(), "road.duration_s"));
  Iso8608Params fade_too_long;
  fade_too_long.duration_s = 1.0;
  fade_too_long.fade_in_s = 2.0;
  EXPECT_TRUE(has_key(fade_too_long.validate(), "road.fade_in_s"));
}

TEST(RoadParams, ConstructorsThrowToo) {
  EXPECT_THROW(StepRoad(StepParams{kNan, 1.0}), std::invalid_argument);
  EXPECT_THROW(BumpRoad(BumpParams{0.05, -0.5, 1.0}), std::invalid_argument);
  EXPECT_THROW(SineRoad(SineParams{0.01, -1.0, 0.0, 0.0}), std::invalid_argument);
  Iso8608Params ip;
  ip.iso_class = 'a';
  EXPECT_THROW(Iso8608Road{ip}, std::invalid_argument);
}

TEST(RoadType, NamesRoundTrip) {
  for (RoadType t : {RoadType::paper1, RoadType::step, RoadType::bump, RoadType::sine,
                     RoadType::iso8608, RoadType::table}) {
    EXPECT_EQ(parse_road_type(to_string(t)), t);
  }
  try {
    (void)parse_road_type("cobbles");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("road.type"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cobbles"), std::string::npos);
  }
}

TEST(SetRoadParam, MapsKeysOfTheCurrentType) {
  RoadParams p;
  set_road_param(p, "road.type", "bump");
  set_road_param(p, "road.height_m", "0.08");
  set_road_param(p, "road.length_s", " 0.25 ");
  set_road_param(p, "road.start_s", "2");
  EXPECT_EQ(p.type, RoadType::bump);
  EXPECT_EQ(p.bump.height_m, 0.08);
  EXPECT_EQ(p.bump.length_s, 0.25);
  EXPECT_EQ(p.bump.start_s, 2.0);
  EXPECT_EQ(p.step.height_m, 0.10);  // the step block is untouched

  set_road_param(p, "road.type", "iso8608");
  set_road_param(p, "road.iso_class", "D");
  set_road_param(p, "road.speed_kmh", "72");
  set_road_param(p, "road.seed", "18446744073709551615");
  EXPECT_EQ(p.iso8608.iso_class, 'D');
  EXPECT_NEAR(p.iso8608.speed_mps, 20.0, 1e-12);
  EXPECT_EQ(p.iso8608.seed, 18446744073709551615ull);

  set_road_param(p, "road.type", "table");
  set_road_param(p, "road.file", "data/road.csv");
  EXPECT_EQ(p.table.file, "data/road.csv");
}

TEST(SetRoadParam, RefusesUnknownKeysWrongTypesAndBadNumbers) {
  RoadParams p;
  set_road_param(p, "road.type", "step");
  EXPECT_THROW(set_road_param(p, "road.amplitude_m", "0.1"), std::invalid_argument);
  EXPECT_THROW(set_road_param(p, "road.nonsense", "1"), std::invalid_argument);
  EXPECT_THROW(set_road_param(p, "road.height_m", "0.1m"), std::invalid_argument);
  EXPECT_THROW(set_road_param(p, "road.height_m", ""), std::invalid_argument);
  EXPECT_THROW(set_road_param(p, "road.type", "Step"), std::invalid_argument);
  set_road_param(p, "road.type", "iso8608");
  EXPECT_THROW(set_road_param(p, "road.iso_class", "CC"), std::invalid_argument);
  EXPECT_THROW(set_road_param(p, "road.iso_class", "I"), std::invalid_argument);
  EXPECT_THROW(set_road_param(p, "road.seed", "-1"), std::invalid_argument);
  try {
    set_road_param(p, "road.height_m", "1");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("road.height_m"), std::string::npos) << m;
    EXPECT_NE(m.find("iso8608"), std::string::npos) << m;
    EXPECT_NE(m.find("road.speed_mps"), std::string::npos) << m;  // lists the valid keys
  }
  // Every listed key is accepted by the setter.
  for (RoadType t : {RoadType::paper1, RoadType::step, RoadType::bump, RoadType::sine,
                     RoadType::iso8608, RoadType::table}) {
    RoadParams q;
    q.type = t;
    for (const auto& k : road_param_keys(t)) {
      const std::string v = k == "road.iso_class" ? "B" : k == "road.file" ? "x.csv" : "1";
      EXPECT_NO_THROW(set_road_param(q, k, v)) << k;
    }
  }
}

TEST(FormatValue, ShortestRoundTrip) {
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(-2.0), "-2");
  EXPECT_EQ(format_value(kNan), "nan");
  EXPECT_EQ(format_value(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace hil::road
