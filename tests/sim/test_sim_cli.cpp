// `hil sim` as a process: a diverging run exits non-zero with the step, time
// and state component, and SIGTERM stops a long run within one control step
// with every CSV row complete and the metrics marked interrupted (exit code
// 128 + 15, as hil launch).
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
  // Always removed: a run that ignored its signal may have written GBs (the output is in the failure message).
  void TearDown() override { fs::remove_all(dir_); }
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

std::size_t fields(const std::string& line) { return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1; }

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

TEST_F(SimCli, SigtermStopsALongRunWithinAStepWithCompleteRowsAndInterruptedMetrics) {
  const fs::path csv = dir_ / "run.csv";
  const fs::path metrics = dir_ / "m.json";
  // 24 h of road: hours of wall time if the signal were only read between runs.
  Process p({bin("hil-sim"), "--config", src("configs/scenarios/paper_road1.yaml"), "--set", "duration=86400",
             "--out", csv.string(), "--metrics", metrics.string()},
            dir_ / "sim.log");
  // Started writing: the CSV holds rows beyond the header (a condition, polled).
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < until && p.running()) {
    std::error_code ec;
    if (fs::file_size(csv, ec) > 64 * 1024 && !ec) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(p.running()) << p.output();
  const auto t0 = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  const int code = p.wait(10s);
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[measured] hil sim exited " << stop_s << " s after SIGTERM\n";
  EXPECT_EQ(code, 128 + SIGTERM) << p.output();
  EXPECT_LT(stop_s, 5.0);
  bool complete = false;
  const auto lines = lines_of(read_file(csv), complete);
  ASSERT_GE(lines.size(), 2U);
  EXPECT_TRUE(complete) << "the last row ends with its newline";
  const std::size_t n = fields(lines.front());
  for (std::size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(fields(lines[i]), n) << "row " << i << ": " << lines[i];
  EXPECT_LT(lines.size() - 1, 86'400'000U);
  const auto j = nlohmann::json::parse(read_file(metrics));
  EXPECT_EQ(j["outcome"], "interrupted");
  EXPECT_EQ(j["steps"], lines.size() - 1);
  EXPECT_EQ(j["steps_expected"], 86'400'000U);
  EXPECT_NE(p.output().find("interrupted by signal 15"), std::string::npos) << p.output();
}

}  // namespace
}  // namespace hil::test
