// `hil sim` as a process: a diverging run exits non-zero with the step, time
// and state component, and writes its rows up to there.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "child_process.h"

namespace hil::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class SimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fresh_temp_dir(info->test_suite_name(), info->name());
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

/// Lines of a CSV; `complete` is false if the last one lacks its newline.
std::vector<std::string> lines_of(const std::string& text, bool& complete) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  complete = !text.empty() && text.back() == '\n';
  return out;
}

TEST_F(SimCli, ADivergingRunExitsNonZeroNamingStepTimeAndComponentAndWritesItsRows) {
  const fs::path csv = dir_ / "run.csv";
  const fs::path metrics = dir_ / "m.json";
  const Result r = run({bin("hil-sim"), "--config", src("configs/scenarios/paper_road1.yaml"), "--set",
                        "vehicle.k_t=1e9", "--set", "vehicle.m_u=1e-3", "--set", "controller.mode=passive", "--set", "duration=2", "--out", csv.string(),
                        "--metrics", metrics.string()},
                       dir_ / "sim.log", 60s);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("plant state diverged at step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(t = "), std::string::npos) << r.output;
  bool complete = false;
  const auto lines = lines_of(read_file(csv), complete);
  ASSERT_GE(lines.size(), 2U) << "the header and the rows before the divergence";
  EXPECT_TRUE(complete);
  EXPECT_EQ(lines.back().find("nan"), std::string::npos) << lines.back();
  const auto j = nlohmann::json::parse(read_file(metrics));
  EXPECT_EQ(j["outcome"], "diverged");
  EXPECT_EQ(j["steps"], lines.size() - 1);
  EXPECT_NE(j["error"].get<std::string>().find("step " + std::to_string(lines.size() - 1) + " "), std::string::npos)
      << j["error"];
}

}  // namespace
}  // namespace hil::test
