// Every service binary answers --help, and refuses a bad rig key with a
// message naming the key and the file (exit code 2, nothing runs).

#include <gtest/gtest.h>

#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

class Cli : public RigProcessTest {};

TEST_F(Cli, EveryBinaryAnswersHelp) {
  for (const auto& [name, exe] : services()) {
    children_->start(name, bin(exe), {"--help"});
  }
  ASSERT_TRUE(children_->wait_all(20000ms));
  for (const auto& [name, exe] : services()) {
    EXPECT_EQ(children_->exit_code(name), 0) << exe;
    const std::string out = children_->log(name);
    EXPECT_TRUE(contains(out, "--rig")) << exe << ":\n" << out;
    EXPECT_TRUE(contains(out, "--set")) << exe;
    EXPECT_TRUE(contains(out, "--log-level")) << exe;
  }
  for (const std::string exe : {"hil-force-controller", "hil-valve-controller"}) {
    EXPECT_TRUE(contains(children_->log(exe == "hil-force-controller" ? "force_controller" : "valve_controller"),
                         "--inject-delay-ms"));
  }
}

TEST_F(Cli, BadRigKeyNamesKeyAndFile) {
  const std::string rig = source_path("configs/rigs/default.yaml");
  children_->start("unknown", bin("hil-ingest"), {"--rig", rig, "--set", "timing.bogus=1"});
  children_->start("range", bin("hil-plant"), {"--rig", rig, "--set", "safe_state.max_missed_commands=0"});
  children_->start("scenario", bin("hil-tuner"), {"--rig", rig, "--set", "scenario.vehicle.m_s=-1"});
  children_->start("qos", bin("hil-valve-controller"), {"--rig", rig, "--set", "qos.plant_state.depth=0"});
  ASSERT_TRUE(children_->wait_all(20000ms));
  for (const std::string n : {"unknown", "range", "scenario", "qos"}) EXPECT_EQ(children_->exit_code(n), 2) << n;
  EXPECT_TRUE(contains(children_->log("unknown"), "timing.bogus")) << children_->log("unknown");
  EXPECT_TRUE(contains(children_->log("unknown"), "default.yaml"));
  EXPECT_TRUE(contains(children_->log("unknown"), "unknown key"));
  EXPECT_TRUE(contains(children_->log("range"), "safe_state.max_missed_commands")) << children_->log("range");
  EXPECT_TRUE(contains(children_->log("scenario"), "vehicle.m_s")) << children_->log("scenario");
  EXPECT_TRUE(contains(children_->log("scenario"), "paper_road1.yaml"));
  EXPECT_TRUE(contains(children_->log("qos"), "qos.plant_state.depth")) << children_->log("qos");
}

}  // namespace
}  // namespace hil::rig::test
