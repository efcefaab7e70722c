// Bad samples are rejected with a logged reason: ingest marks a frame with a
// NaN or an out-of-range channel invalid (and says which channel); the
// controllers hold their outputs on an invalid or non-finite plant state and
// say so. This test process plays the plant (and, for the controllers, the
// ingest) over DDS.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hil/rig/rig.h"
#include "hil/transport/convert.h"
#include "probe.h"
#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

class BadSamples : public RigProcessTest {};

TEST_F(BadSamples, IngestRejectsWithReason) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  // Only ingest runs: its writer's other readers never come (1 s, then it goes on).
  const std::vector<std::string> sets = with(loopback(), {domain(156), "timing.match_timeout_s=1", "timing.status_period_s=0.1"});
  const RigConfig rig = load_rig(rig_file, sets);
  ASSERT_EQ(rig.transport.interfaces.size(), 1U);
  transport::Participant p(rig.participant("fake_plant"));
  transport::Writer<hil_idl::SensorFrame> frame_w(p, std::string(topic_name(Topic::sensor_frame)),
                                                  rig.qos_of(Topic::sensor_frame));
  transport::Reader<hil_idl::PlantState> state_r(p, std::string(topic_name(Topic::plant_state)),
                                                 observer_qos(rig.qos_of(Topic::plant_state)));
  SupervisionProbe sup(rig, "bad_probe");
  children_->start("ingest", bin("hil-ingest"), service_args(rig_file, sets));
  ASSERT_TRUE(frame_w.wait_for_matched(1, 30s));
  ASSERT_TRUE(state_r.wait_for_matched(1, 30s));
  // Ingest is ready: its side of every match is done too (as the plant waits for it).
  ASSERT_TRUE(SupervisionProbe::eventually([&] { return sup.seen_state("ingest", hil_idl::PROCESS_RUNNING); }, 30000ms));

  // Frames from a resting plant through the scenario's sensor model, then spoiled.
  model::SensorModel sensors(rig.scenario.sensors);
  constexpr int kFrames = 6;
  const int nan_at = 2;
  const int range_at = 4;
  std::vector<hil_idl::PlantState> got;
  for (int k = 0; k < kFrames; ++k) {
    PlantTruth truth;
    truth.t_s = k * rig.period_s();
    truth.z_s_m = 0.001 * k;
    SensorFrame f = sensors.sample(truth, FrameStamp{static_cast<std::uint64_t>(k), k * 1000000LL});
    if (k == nan_at) f.raw[static_cast<std::size_t>(SensorChannel::body_accel)] = std::numeric_limits<double>::quiet_NaN();
    if (k == range_at) f.raw[static_cast<std::size_t>(SensorChannel::wheel_disp)] = 1e6;
    ASSERT_TRUE(frame_w.write(transport::to_idl(f)));
    hil_idl::PlantState s;
    transport::SampleMeta meta;
    ASSERT_TRUE(state_r.wait_take(s, meta, 20s)) << "no plant state for frame " << k;
    got.push_back(s);
  }
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(got[k].stamp().frame_seq(), static_cast<std::uint64_t>(k));
    const bool bad = k == nan_at || k == range_at;
    EXPECT_EQ(got[k].valid(), !bad) << "frame " << k;
  }
  EXPECT_NE(got[nan_at].reject_mask() & (1u << static_cast<unsigned>(SensorChannel::body_accel)), 0U);
  EXPECT_NE(got[range_at].reject_mask() & (1u << static_cast<unsigned>(SensorChannel::wheel_disp)), 0U);
  EXPECT_TRUE(std::isfinite(got[nan_at].ddz_s_mps2())) << "a rejected frame holds the last good values";

  std::this_thread::sleep_for(400ms);  // one status period: the reporter logs
  children_->signal("ingest", SIGTERM);
  ASSERT_TRUE(children_->wait("ingest", 10000ms));
  EXPECT_EQ(children_->exit_code("ingest"), 0);
  const std::string log = children_->log("ingest");
  EXPECT_TRUE(contains(log, "rejected")) << log;
  EXPECT_TRUE(contains(log, "non-finite")) << log;
  EXPECT_TRUE(contains(log, "out of range")) << log;
  EXPECT_TRUE(contains(log, "body_accel") || contains(log, "wheel_disp")) << log;
}

TEST_F(BadSamples, ControllersHoldWithReason) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  // The controllers run without ingest and tuner: this process publishes the plant states
  // (fixed gains: the configured set is in force without a tuner).
  const std::vector<std::string> sets = with(loopback(), {domain(157), "timing.match_timeout_s=1", "timing.status_period_s=0.1"});
  const RigConfig rig = load_rig(rig_file, sets);
  ASSERT_EQ(rig.transport.interfaces.size(), 1U);
  transport::Participant p(rig.participant("fake_ingest"));
  transport::Writer<hil_idl::PlantState> state_w(p, std::string(topic_name(Topic::plant_state)),
                                                 rig.qos_of(Topic::plant_state));
  transport::Reader<hil_idl::ForceDemand> demand_r(p, std::string(topic_name(Topic::force_demand)),
                                                   observer_qos(rig.qos_of(Topic::force_demand)));
  transport::Reader<hil_idl::ValveCommand> cmd_r(p, std::string(topic_name(Topic::valve_command)),
                                                 observer_qos(rig.qos_of(Topic::valve_command)));
  SupervisionProbe sup(rig, "bad_probe");
  children_->start("force_controller", bin("hil-force-controller"), service_args(rig_file, sets));
  children_->start("valve_controller", bin("hil-valve-controller"), service_args(rig_file, sets));
  ASSERT_TRUE(state_w.wait_for_matched(2, 30s));
  ASSERT_TRUE(demand_r.wait_for_matched(1, 30s));
  ASSERT_TRUE(cmd_r.wait_for_matched(1, 30s));
  // Both controllers past their start handshake (1 s without the missing peers).
  ASSERT_TRUE(SupervisionProbe::eventually(
      [&] {
        return sup.seen_state("force_controller", hil_idl::PROCESS_RUNNING) &&
               sup.seen_state("valve_controller", hil_idl::PROCESS_RUNNING);
      },
      30000ms));

  constexpr int kFrames = 10;
  const int invalid_at = 4;
  const int nan_at = 7;
  std::vector<hil_idl::ForceDemand> demands;
  std::vector<hil_idl::ValveCommand> commands;
  for (int k = 0; k < kFrames; ++k) {
    PlantState s;
    s.stamp = {static_cast<std::uint64_t>(k), k * 1000000LL};
    s.t_s = k * rig.period_s();
    s.z_s_m = 0.01;          // body 1 cm up, moving: the force loop acts
    s.dz_s_mps = 0.1;
    s.ddz_s_mps2 = 1.0;
    s.f_a_n = 100.0;
    if (k == invalid_at) {
      s.valid = false;
      s.reject_mask = 1u << static_cast<unsigned>(SensorChannel::body_disp);
    }
    if (k == nan_at) s.dz_s_mps = std::numeric_limits<double>::quiet_NaN();  // valid = true, but NaN
    ASSERT_TRUE(state_w.write(transport::to_idl(s)));
    hil_idl::ForceDemand d;
    hil_idl::ValveCommand c;
    transport::SampleMeta meta;
    ASSERT_TRUE(demand_r.wait_take(d, meta, 20s)) << "no demand for frame " << k;
    ASSERT_TRUE(cmd_r.wait_take(c, meta, 20s)) << "no command for frame " << k;
    EXPECT_EQ(d.stamp().frame_seq(), static_cast<std::uint64_t>(k));
    EXPECT_EQ(c.stamp().frame_seq(), static_cast<std::uint64_t>(k));
    demands.push_back(d);
    commands.push_back(c);
  }
  for (int k : {invalid_at, nan_at}) {
    // Held: f_d frozen, no rate; the command stays finite.
    EXPECT_EQ(demands[k].df_d_nps(), 0.0) << "frame " << k;
    EXPECT_EQ(demands[k].ddf_d_nps2(), 0.0) << "frame " << k;
    EXPECT_TRUE(std::isfinite(demands[k].f_d_n())) << "frame " << k;
    EXPECT_TRUE(std::isfinite(commands[k].i_sv_m())) << "frame " << k;
  }
  EXPECT_NE(demands[invalid_at - 1].df_d_nps(), 0.0) << "the force loop acts on a valid state";

  std::this_thread::sleep_for(400ms);
  children_->signal("force_controller", SIGTERM);
  children_->signal("valve_controller", SIGTERM);
  expect_all_exit_cleanly(10000ms);
  for (const std::string name : {"force_controller", "valve_controller"}) {
    const std::string log = children_->log(name);
    EXPECT_TRUE(contains(log, "2 in total: 1 marked invalid by ingest, 1 non-finite value")) << name << ":\n" << log;
  }
}

}  // namespace
}  // namespace hil::rig::test
