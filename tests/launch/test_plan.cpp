// What hil launch starts (plan.h), from rig files written here: roles come
// from the rig file's `role:`, never from an executable's or a process's
// name; the launcher's own processes come first with theirs; hil-* programs
// get the rig's arguments and nothing else does; every mistake is a
// configuration error naming its key, before anything starts.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "hil/core/problems.h"
#include "hil/rig/rig_config.h"
#include "plan.h"

namespace hil::launch {
namespace {

namespace fs = std::filesystem;
using rig::ProcessRole;

class LaunchPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hil_test_plan_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
    for (const char* exe : {"hil-plant", "hil-ingest", "hil-record", "hil-monitor", "hil-discovery-server"}) {
      std::ofstream(dir_ / "bin" / exe) << "#!/bin/sh\n";
      fs::permissions(dir_ / "bin" / exe, fs::perms::owner_all);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The rig file: a lockstep rig on paper road 1 with these `processes:` lines and more top-level text.
  std::string write(const std::string& processes, const std::string& more = "") {
    const fs::path p = dir_ / "rig.yaml";
    std::ofstream(p) << "name: t\nscenario: " << HIL_SOURCE_DIR << "/configs/scenarios/paper_road1.yaml\n"
                     << "mode: lockstep\n" << more << "processes:\n" << processes;
    return p.string();
  }
  LaunchPlan plan(const std::string& file, LaunchOptions o = {}) {
    o.rig_path = file;
    return make_plan(rig::load_rig(file, o.overrides), o, dir_ / "bin");
  }
  static const ChildSpec& child(const LaunchPlan& p, const std::string& name) {
    const auto it = std::find_if(p.children.begin(), p.children.end(), [&](const auto& c) { return c.name == name; });
    if (it == p.children.end()) throw std::runtime_error("no child " + name);
    return *it;
  }
  static bool has_arg_pair(const ChildSpec& c, const std::string& a, const std::string& b) {
    for (std::size_t i = 0; i + 1 < c.args.size(); ++i) {
      if (c.args[i] == a && c.args[i + 1] == b) return true;
    }
    return false;
  }
  static std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(LaunchPlanTest, RolesComeFromTheRigFileNotFromNames) {
  // A loop process named "plant" and a plant under another name.
  const auto file = write(
      "  plant: {executable: hil-ingest}\n"
      "  road_and_car: {executable: hil-plant, role: plant}\n"
      "  ds: {executable: hil-discovery-server, role: auxiliary}\n"
      "  logger: {executable: /bin/sh, role: monitor, args: [-c, 'sleep 1']}\n");
  LaunchOptions o;
  o.collect = false;
  const LaunchPlan p = plan(file, o);
  EXPECT_EQ(p.plant_name, "road_and_car");
  ASSERT_EQ(p.children.size(), 4U);
  EXPECT_EQ(child(p, "plant").role, ProcessRole::loop);
  EXPECT_EQ(child(p, "road_and_car").role, ProcessRole::plant);
  EXPECT_EQ(child(p, "ds").role, ProcessRole::auxiliary);
  EXPECT_EQ(child(p, "logger").role, ProcessRole::monitor);
  // hil-* programs get the rig (absolute) and their name; another program only its args.
  const std::string abs = fs::absolute(file).lexically_normal().string();
  EXPECT_EQ(child(p, "road_and_car").args, (std::vector<std::string>{"--rig", abs, "--name", "road_and_car"}));
  EXPECT_EQ(child(p, "logger").args, (std::vector<std::string>{"-c", "sleep 1"}));
  EXPECT_EQ(child(p, "logger").path, "/bin/sh");
  EXPECT_EQ(child(p, "ds").path, (dir_ / "bin" / "hil-discovery-server").string());
  // No collector, no recorder: no observer added.
  EXPECT_EQ(p.rig.timing.observers, 0);
  EXPECT_FALSE(has_arg_pair(child(p, "plant"), "--set", "timing.observers=1"));
}

TEST_F(LaunchPlanTest, NoPlantDeclaredMeansNone) {
  const LaunchPlan p = plan(write("  plant: {executable: hil-plant}\n  ingest: {executable: hil-ingest}\n"));
  EXPECT_EQ(p.plant_name, "") << "a process named plant running hil-plant is a loop process unless it says so";
  for (const auto& c : p.children) EXPECT_EQ(c.role, ProcessRole::loop) << c.name;
}

TEST_F(LaunchPlanTest, TheLauncherAddsItsRecorderAndMonitorFirstAndCountsItsObservers) {
  const auto file = write("  car: {executable: hil-plant, role: plant}\n  ingest: {executable: hil-ingest}\n",
                          "record: {enabled: true, file: " + (dir_ / "s.db3").string() + "}\n");
  LaunchOptions o;
  o.monitor_summary = (dir_ / "m.json").string();
  o.overrides = {"scenario.duration=1"};
  o.log_level = "debug";
  const LaunchPlan p = plan(file, o);
  ASSERT_EQ(p.children.size(), 4U);
  EXPECT_EQ(p.children[0].name, kMonitorName);
  EXPECT_EQ(p.children[0].role, ProcessRole::monitor);
  EXPECT_EQ(p.children[0].restart, rig::RestartPolicy::on_failure);
  EXPECT_EQ(p.children[1].name, kRecorderName);
  EXPECT_EQ(p.children[1].role, ProcessRole::recorder);
  EXPECT_EQ(p.children[1].restart, rig::RestartPolicy::never) << "a second recorder would start a second session";
  EXPECT_TRUE(p.records);
  // The collector and the recorder: two more observers, told to every hil-* process.
  EXPECT_EQ(p.rig.timing.observers, 2);
  for (const auto& c : p.children) {
    EXPECT_TRUE(has_arg_pair(c, "--set", "timing.observers=2")) << c.name;
    EXPECT_TRUE(has_arg_pair(c, "--set", "scenario.duration=1")) << c.name;
    EXPECT_TRUE(has_arg_pair(c, "--log-level", "debug")) << c.name;
    // Lockstep with the collector: deep writer histories.
    EXPECT_TRUE(has_arg_pair(c, "--set", "timing.depth=" + std::to_string(kLockstepObserverDepth))) << c.name;
  }
  // Lockstep: the monitor at normal priority, writing its summary where asked.
  EXPECT_TRUE(has_arg_pair(p.children[0], "--nice", "0"));
  EXPECT_TRUE(has_arg_pair(p.children[0], "--summary-out", fs::absolute(o.monitor_summary).string()));
}

TEST_F(LaunchPlanTest, EveryMistakeNamesItsKey) {
  // Two plants: the second names the first.
  EXPECT_NE(error_of([&] {
              plan(write("  a: {executable: hil-plant, role: plant}\n  b: {executable: hil-plant, role: plant}\n"));
            }).find("processes.b.role = plant: process 'a' is the plant already"),
            std::string::npos);
  // An unknown role names the choices.
  const std::string bad_role = error_of([&] { plan(write("  a: {executable: hil-plant, role: boss}\n")); });
  EXPECT_NE(bad_role.find("processes.a.role"), std::string::npos) << bad_role;
  EXPECT_NE(bad_role.find("auxiliary"), std::string::npos) << bad_role;
  // Nothing that ends on its own: the run could never end.
  const std::string no_end = error_of([&] {
    plan(write("  ds: {executable: hil-discovery-server, role: auxiliary}\n  m: {executable: hil-monitor, role: monitor}\n"));
  });
  EXPECT_NE(no_end.find("no process has role plant or loop"), std::string::npos) << no_end;
  // ... also when the launcher adds its recorder (which waits for a plant's SHUTDOWN).
  const std::string no_end_recorded = error_of([&] {
    plan(write("  ds: {executable: hil-discovery-server, role: auxiliary}\n",
               "record: {enabled: true, file: " + (dir_ / "s.db3").string() + "}\n"));
  });
  EXPECT_NE(no_end_recorded.find("no process has role plant or loop"), std::string::npos) << no_end_recorded;
  // A name the launcher needs for its own process.
  LaunchOptions with_monitor;
  with_monitor.monitor_summary = (dir_ / "m.json").string();
  const std::string taken =
      error_of([&] { plan(write("  monitor: {executable: hil-plant, role: plant}\n"), with_monitor); });
  EXPECT_NE(taken.find("processes.monitor: the name is taken by --monitor-summary"), std::string::npos) << taken;
  // --out without the collector.
  LaunchOptions no_collect;
  no_collect.collect = false;
  no_collect.out_csv = "x.csv";
  EXPECT_NE(error_of([&] { plan(write("  a: {executable: hil-plant, role: plant}\n"), no_collect); })
                .find("--out needs the collector"),
            std::string::npos);
  // An executable that is not there.
  const std::string missing = error_of([&] { plan(write("  a: {executable: hil-nope, role: plant}\n")); });
  EXPECT_NE(missing.find("processes.a.executable = hil-nope: not found in"), std::string::npos) << missing;
}

}  // namespace
}  // namespace hil::launch
