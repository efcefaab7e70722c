// Configuration that must not load: a key given twice in one map (yaml-cpp
// would silently keep the first) and values outside their documented sane
// ranges. Each error names the key, the file and (for duplicates) the line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "hil/config/scenario.h"

namespace hil::config {
namespace {

namespace fs = std::filesystem;

class ConfigBounds : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    dir_ = fs::temp_directory_path() / ("hil_cfgb_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    const auto p = dir_ / "s.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// The error of loading `text` (with `sets`), "" if it loads; path_ is the file.
  std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
    path_ = write(text);
    try {
      (void)load_scenario(path_, sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  static bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }
  fs::path dir_;
  std::string path_;
};

TEST_F(ConfigBounds, DuplicateKeyIsAnErrorNamingKeyFileAndLine) {
  // Line 3 repeats vehicle.m_s of line 2: yaml-cpp alone would load m_s = 240.
  const std::string e = error_of("vehicle:\n  m_s: 240\n  m_s: 300\nsim:\n  rate_hz: 1000\n");
  EXPECT_TRUE(has(e, path_)) << e;
  EXPECT_TRUE(has(e, "vehicle.m_s")) << e;
  EXPECT_TRUE(has(e, "duplicate key at line 3 (first at line 2)")) << e;
}

TEST_F(ConfigBounds, EveryDuplicateAtEveryDepthIsNamedAtOnce) {
  const std::string e =
      error_of("duration: 1\nroad:\n  type: step\n  filter: {enabled: true, enabled: false}\nduration: 2\n");
  EXPECT_TRUE(has(e, "road.filter.enabled")) << e;
  EXPECT_TRUE(has(e, path_ + ": duration = 2: duplicate key at line 5 (first at line 1)")) << e;
}

TEST_F(ConfigBounds, DuplicateKeyInAnOverrideValueIsAnError) {
  const std::string e = error_of("duration: 1\n", {"vehicle={m_s: 1, m_s: 2}"});
  EXPECT_TRUE(has(e, "--set vehicle") && has(e, "m_s") && has(e, "duplicate key")) << e;
}

/// Found by hil fuzz: a key that is a map or null (an anchor with no key)
/// made yaml-cpp throw its own exceptions (bad conversion, invalid node)
/// with no file name; now a config error naming the file, map and line.
TEST_F(ConfigBounds, KeyThatIsNotAPlainNameIsNamed) {
  std::string e = error_of("duration: 1\ncontroller:\n  {}: fixed\n");
  EXPECT_TRUE(has(e, path_ + ": controller")) << e;
  EXPECT_TRUE(has(e, "key at line 3 is a map")) << e;
  e = error_of("duration: 1\nroad:\n  type: bump\n  &a : 72\n");
  EXPECT_TRUE(has(e, path_ + ": road")) << e;
  EXPECT_TRUE(has(e, "key at line 4 is null")) << e;
  e = error_of("[1, 2]: x\n");
  EXPECT_TRUE(has(e, "<top level>") && has(e, "is a sequence")) << e;
}

TEST_F(ConfigBounds, PlantStepHasALowerBound) {
  const std::string e = error_of("sim:\n  plant_step: 1e-12\n");
  EXPECT_TRUE(has(e, path_) && has(e, "sim.plant_step") && has(e, "[1e-7, 0.01] s")) << e;
  EXPECT_EQ(error_of("sim:\n  plant_step: 1e-7\n"), "") << "the bound itself loads";
}

TEST_F(ConfigBounds, VehicleAndActuatorValuesOutsideTheirRangesBlameTheirKey) {
  std::string e = error_of("vehicle:\n  m_u: 1e-300\n");
  EXPECT_TRUE(has(e, path_) && has(e, "vehicle.m_u = 1e-300") && has(e, "[1e-3, 1e5] kg")) << e;
  EXPECT_FALSE(has(e, "vehicle.m_s")) << "only the key at fault: " << e;
  e = error_of("vehicle:\n  k_s: 1e12\n");
  EXPECT_TRUE(has(e, "vehicle.k_s") && has(e, "(0, 1e8] N/m")) << e;
  e = error_of("vehicle:\n  k_t: 1e10\n  b_s: 1e8\n  g: 1000\n");
  EXPECT_TRUE(has(e, "vehicle.k_t") && has(e, "vehicle.b_s") && has(e, "vehicle.g")) << e;
  e = error_of("actuator:\n  tau: 1e-9\n  spool_stroke: 1\n  P_s: 1e12\n");
  EXPECT_TRUE(has(e, "actuator.tau") && has(e, "actuator.spool_stroke") && has(e, "actuator.P_s")) << e;
  // The edges load.
  EXPECT_EQ(error_of("vehicle:\n  m_u: 1e-3\n  m_s: 1e5\n  k_s: 1e8\n"), "");
}

}  // namespace
}  // namespace hil::config
