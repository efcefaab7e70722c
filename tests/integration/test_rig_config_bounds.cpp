// Rig files that must not load: a duplicated key (a process named twice
// included) and timeouts past their documented upper bound. Each error
// names the key and the rig file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "hil/rig/rig.h"

namespace hil::rig {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
const std::string kDefault = std::string(HIL_SOURCE_DIR) + "/configs/rigs/default.yaml";

class RigFileBounds : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    dir_ = fs::temp_directory_path() / ("hil_rigb_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    const auto p = dir_ / "rig.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  static std::string error_of(const std::string& file, const std::vector<std::string>& sets = {}) {
    try {
      (void)load_rig(file, sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  static bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }
  fs::path dir_;
};

TEST_F(RigFileBounds, AProcessNamedTwiceIsAnErrorNamingItFileAndLine) {
  const std::string file = write("scenario: " + kScenario +
                                 "\nprocesses:\n"
                                 "  plant: {executable: hil-plant}\n"
                                 "  ingest: {executable: hil-ingest}\n"
                                 "  plant: {executable: hil-bridge}\n");
  const std::string e = error_of(file);
  EXPECT_TRUE(has(e, file) && has(e, "processes.plant") && has(e, "duplicate key at line 5 (first at line 3)")) << e;
}

TEST_F(RigFileBounds, ADuplicateKeyAnywhereInTheRigFileIsAnError) {
  const std::string file =
      write("scenario: " + kScenario + "\ntiming:\n  command_timeout_s: 1.0\n  command_timeout_s: 5.0\nmode: lockstep\n");
  const std::string e = error_of(file);
  EXPECT_TRUE(has(e, file) && has(e, "timing.command_timeout_s") && has(e, "line 4 (first at line 3)")) << e;
}

TEST_F(RigFileBounds, TimeoutsHaveAnUpperBound) {
  for (const std::string key : {"match_timeout_s", "command_timeout_s", "gains_timeout_s"}) {
    const std::string e = error_of(kDefault, {"timing." + key + "=1e12"});
    EXPECT_TRUE(has(e, "timing." + key) && has(e, "(0, 3600] s") && has(e, "default.yaml")) << e;
    EXPECT_EQ(error_of(kDefault, {"timing." + key + "=3600"}), "") << key << ": the bound itself loads";
  }
  const std::string e = error_of(kDefault, {"timing.status_period_s=1e12"});
  EXPECT_TRUE(has(e, "timing.status_period_s") && has(e, "[0.01, 3600] s")) << e;
}

TEST_F(RigFileBounds, StallTimeoutIsOffOrLongerThanTwoStatusPeriods) {
  EXPECT_EQ(error_of(kDefault, {"timing.stall_timeout_s=0"}), "") << "0 switches the watchdog off";
  EXPECT_EQ(error_of(kDefault, {"timing.stall_timeout_s=1"}), "") << "2 × 0.5 s: the bound itself loads";
  for (const std::string v : {"0.9", "-1", "1e12"}) {
    const std::string e = error_of(kDefault, {"timing.stall_timeout_s=" + v});
    EXPECT_TRUE(has(e, "timing.stall_timeout_s") && has(e, "status_period_s")) << v << ": " << e;
  }
  EXPECT_TRUE(has(error_of(kDefault, {"timing.stall_timeout_s=.nan"}), "timing.stall_timeout_s = .nan: must be a finite"));
}

}  // namespace
}  // namespace hil::rig
