// A diverging plant is not silent in the rig either: the plant service stops
// at the first non-finite state, logs the step, time and state component,
// reports it in its final RigStatus, shuts the rig down and exits 1 (as hil
// sim does for the same scenario).

#include <gtest/gtest.h>

#include "hil/rig/rig.h"
#include "probe.h"
#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

class Divergence : public RigProcessTest {};

TEST_F(Divergence, PlantStopsTheRigAndExitsNonZeroNamingStepTimeAndComponent) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  // Within every documented range; explicit RK4 at 1e-4 s cannot hold a 1 g
  // wheel on a 1e9 N/m tyre (passive: the valve loop would refuse such a wheel).
  const std::vector<std::string> sets =
      with(loopback(), {domain(159), "timing.status_period_s=0.1", "scenario.duration=2",
                        "scenario.controller.mode=passive", "scenario.vehicle.k_t=1e9", "scenario.vehicle.m_u=1e-3"});
  const RigConfig rig = load_rig(rig_file, sets);
  SupervisionProbe sup(rig, "divergence_probe");
  start_services(rig_file, sets);
  ASSERT_TRUE(children_->wait("plant", 60000ms)) << children_->all_logs();
  EXPECT_EQ(children_->exit_code("plant"), 1);
  const std::string log = children_->log("plant");
  EXPECT_TRUE(contains(log, "[error] plant state diverged at step ")) << log;
  EXPECT_TRUE(contains(log, "(t = ")) << log;
  // Every other process ends on the plant's shutdown, cleanly.
  ASSERT_TRUE(children_->wait_all(20000ms));
  for (const std::string name : {"ingest", "force_controller", "valve_controller", "tuner"}) {
    EXPECT_EQ(children_->exit_code(name), 0) << name;
    EXPECT_TRUE(contains(children_->log(name), "plant diverged")) << name << ":\n" << children_->log(name);
  }
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        const auto s = sup.last_status("plant");
        return s && s->state == hil_idl::PROCESS_STOPPED;
      },
      5000ms));
  bool said_why = false;
  for (const auto& e : sup.transitions("plant")) said_why |= contains(e.detail, "plant state diverged at step ");
  EXPECT_TRUE(said_why) << "the plant's RigStatus detail names the divergence";
}

}  // namespace
}  // namespace hil::rig::test
