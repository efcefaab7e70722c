// Forged samples are stopped where they enter, while a lockstep rig runs:
// this process adds a second writer to hil/sensor_frame, hil/plant_state and
// hil/valve_command and, once the plant is at frame 20, publishes a sensor
// frame, a plant state and a valve command claiming frame 2^63, a NaN valve
// command for the current frame, and a plausible valve command for each of
// the next 40 frames (a second valve controller). The oracle is `hil sim`:
// the run CSV still equals its CSV byte for byte (every genuine input
// taken, no forged one applied), and every process reports on Health what
// it rejected and why.

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "hil/control/gains.h"
#include "hil/fuzzy/tuner.h"
#include "hil/rig/rig.h"
#include "hil/transport/convert.h"
#include "probe.h"
#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

class FrameWatch;

class ForgedInputs : public RigProcessTest {
 protected:
  /// Starts the rig's services, collects the run, then stops the forger
  /// (`watch` wakes it, `forger` is joined) and checks every process exited.
  /// Returns whether the collection completed.
  bool run_rig(const std::string& rig_file, const std::vector<std::string>& sets, RunCollector& collector,
               RunRecorder& recorder, FrameWatch& watch, std::thread& forger);

  /// The oracle: hil sim on the rig's scenario (with `sets`) writes the same CSV, byte for byte.
  void expect_rig_csv_equals_sim(const RigConfig& rig, const std::string& rig_csv, std::vector<std::string> sets) {
    const std::string sim_csv = dir_ + "/sim.csv";
    std::vector<std::string> args{"--config", rig.scenario_path, "--out", sim_csv, "--log-level", "warn"};
    for (auto& set : sets) args.insert(args.end(), {"--set", std::move(set)});
    children_->start("hil-sim", bin("hil-sim"), args);
    ASSERT_TRUE(children_->wait("hil-sim", 60000ms));
    ASSERT_EQ(children_->exit_code("hil-sim"), 0) << children_->log("hil-sim");
    const std::string a = read_file(rig_csv);
    EXPECT_GT(a.size(), 1000U);
    EXPECT_TRUE(a == read_file(sim_csv)) << "rig CSV " << rig_csv << " differs from hil sim's " << sim_csv;
  }
};

/// The forger's view of the rig's progress: the newest genuine sensor frame
/// (its own forged frames, numbered from 2^62 up, are not counted).
class FrameWatch {
 public:
  FrameWatch(transport::Participant& p, const RigConfig& rig)
      : reader_(p, std::string(topic_name(Topic::sensor_frame)), observer_qos(rig.qos_of(Topic::sensor_frame)),
                [this](const hil_idl::SensorFrame& f, const transport::SampleMeta&) {
                  if (f.stamp().frame_seq() >= (std::uint64_t{1} << 62)) return;
                  std::lock_guard<std::mutex> lock(m_);
                  newest_ = std::max(newest_, f.stamp().frame_seq());
                  cv_.notify_all();
                }) {}

  /// Blocks until a frame >= `frame` was seen: the newest frame, or nothing
  /// after stop() or the timeout.
  std::optional<std::uint64_t> wait_for(std::uint64_t frame, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    if (!cv_.wait_for(lock, timeout, [&] { return stop_ || newest_ >= frame; }) || stop_) return std::nullopt;
    return newest_;
  }
  void stop() {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t newest_ = 0;
  bool stop_ = false;
  transport::Reader<hil_idl::SensorFrame> reader_;  // last: its callback uses the members above
};

bool ForgedInputs::run_rig(const std::string& rig_file, const std::vector<std::string>& sets,
                           RunCollector& collector, RunRecorder& recorder, FrameWatch& watch, std::thread& forger) {
  start_services(rig_file, sets);
  const auto t0 = std::chrono::steady_clock::now();
  const bool complete = collector.run(20s, [&] { return std::chrono::steady_clock::now() - t0 < 90s; });
  recorder.close();
  watch.stop();
  forger.join();
  expect_all_exit_cleanly(20000ms);
  return complete;
}

std::uint64_t by_reason(const hil_idl::Health& h, InputFault f) {
  const auto i = static_cast<std::size_t>(f);
  return i < h.rejected_by_reason().size() ? h.rejected_by_reason()[i] : 0;
}

TEST_F(ForgedInputs, LockstepRigKeepsTheGenuineInputsAndEqualsSim) {
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  const std::vector<std::string> sets =
      with(loopback(), {domain(158), "timing.observers=1", "timing.status_period_s=0.1", "scenario.duration=1.0"});
  const RigConfig rig = load_rig(rig_file, sets);
  ASSERT_EQ(rig.timing.frame_window, 2);
  const std::string rig_csv = dir_ + "/rig.csv";
  RunRecorder recorder(rig.scenario, rig_csv);
  RunCollector collector(rig, recorder.sink());
  SupervisionProbe sup(rig, "forged_probe");

  // The forger: its own participant, a second writer of three loop topics.
  transport::Participant p(rig.participant("forger"));
  transport::Writer<hil_idl::SensorFrame> frame_w(p, std::string(topic_name(Topic::sensor_frame)),
                                                  rig.qos_of(Topic::sensor_frame));
  transport::Writer<hil_idl::PlantState> state_w(p, std::string(topic_name(Topic::plant_state)),
                                                 rig.qos_of(Topic::plant_state));
  transport::Writer<hil_idl::ValveCommand> cmd_w(p, std::string(topic_name(Topic::valve_command)),
                                                 rig.qos_of(Topic::valve_command));
  FrameWatch watch(p, rig);
  constexpr std::uint64_t kForged = std::uint64_t{1} << 63;
  constexpr std::uint64_t kStart = 20;
  constexpr std::uint64_t kRogueFrames = 40;
  std::atomic<std::uint64_t> rogue_sent{0};
  std::thread forger([&] {
    const auto started = watch.wait_for(kStart, 60s);
    if (!started) return;
    const std::uint64_t k = *started;
    hil::SensorFrame f;  // a plausible frame (zeros are within every range)
    f.stamp = {kForged, 0};
    frame_w.write(transport::to_idl(f));
    hil::PlantState s;
    s.stamp = {kForged, 0};
    s.valid = true;
    state_w.write(transport::to_idl(s));
    hil::ValveCommand c;
    c.stamp = {kForged, 0};
    c.i_sv_m = 0.5 * rig.scenario.plant.actuator.spool_stroke_m;
    cmd_w.write(transport::to_idl(c));
    c.stamp = {k, 0};
    c.i_sv_m = std::numeric_limits<double>::quiet_NaN();
    cmd_w.write(transport::to_idl(c));
    // A second valve controller: a plausible answer to every frame it sees.
    for (std::uint64_t next = k; next < k + kRogueFrames;) {
      const auto now = watch.wait_for(next, 10s);
      if (!now) return;
      for (; next <= *now && next < k + kRogueFrames; ++next) {
        c.stamp = {next, 0};
        c.i_sv_m = -0.5 * rig.scenario.plant.actuator.spool_stroke_m;
        cmd_w.write(transport::to_idl(c));
        ++rogue_sent;
      }
    }
  });

  const bool complete = run_rig(rig_file, sets, collector, recorder, watch, forger);
  EXPECT_TRUE(complete);
  EXPECT_EQ(collector.counts().rows, rig.step_count());
  EXPECT_EQ(collector.counts().incomplete_rows, 0U);
  EXPECT_EQ(collector.safe_state_entries(), 0U);
  EXPECT_EQ(rogue_sent.load(), kRogueFrames);
  EXPECT_GE(collector.counts().rejected_commands, 2U + kRogueFrames);

  // What every process rejected, by reason (the last Health before it stopped).
  const auto plant = sup.health("plant");
  ASSERT_TRUE(plant.has_value());
  EXPECT_GE(by_reason(*plant, InputFault::future_frame), 1U);
  EXPECT_GE(by_reason(*plant, InputFault::non_finite), 1U);
  EXPECT_GE(by_reason(*plant, InputFault::foreign_writer), kRogueFrames - 5);  // the last Health may precede a few
  for (const std::string name : {"ingest", "force_controller", "valve_controller"}) {
    const auto h = sup.health(name);
    ASSERT_TRUE(h.has_value()) << name;
    EXPECT_GE(by_reason(*h, InputFault::future_frame), 1U) << name;
  }
  const std::string plant_log = children_->log("plant");
  EXPECT_TRUE(contains(plant_log, "frame beyond the window")) << plant_log;
  EXPECT_TRUE(contains(plant_log, "from a second writer")) << plant_log;

  // The oracle: hil sim on the same scenario.
  expect_rig_csv_equals_sim(rig, rig_csv, {"duration=1.0"});
}


// The tuner's inputs pass the same window: with the type-2 tuner in the loop
// (every step waits for its gains), samples of frame 2^63 on its three inputs
// must not make it drop the genuine ones (it would stop publishing gains, and
// every step would run on stale gains after timing.gains_timeout_s).
TEST_F(ForgedInputs, TunerIgnoresFramesBeyondTheWindowAndTheRigEqualsSim) {
  fuzzy::TunerConfig cfg;
  cfg.base_gains = control::recommended_fixed_gains();
  const std::string weights = dir_ + "/type2.json";
  fuzzy::GainTuner(cfg).save(weights);
  const std::string rig_file = source_path("configs/rigs/default.yaml");
  const std::vector<std::string> sets =
      with(loopback(), {domain(160), "timing.observers=1", "timing.status_period_s=0.1", "scenario.duration=1.0",
                        "scenario.controller.mode=type2", "scenario.controller.tuner.weights=" + weights});
  const RigConfig rig = load_rig(rig_file, sets);
  const std::string rig_csv = dir_ + "/rig.csv";
  RunRecorder recorder(rig.scenario, rig_csv);
  RunCollector collector(rig, recorder.sink());
  SupervisionProbe sup(rig, "forged_probe");

  transport::Participant p(rig.participant("forger"));
  transport::Writer<hil_idl::PlantState> state_w(p, std::string(topic_name(Topic::plant_state)),
                                                 rig.qos_of(Topic::plant_state));
  transport::Writer<hil_idl::ForceDemand> demand_w(p, std::string(topic_name(Topic::force_demand)),
                                                   rig.qos_of(Topic::force_demand));
  transport::Writer<hil_idl::ValveCommand> cmd_w(p, std::string(topic_name(Topic::valve_command)),
                                                 rig.qos_of(Topic::valve_command));
  FrameWatch watch(p, rig);
  std::atomic<bool> forged{false};
  std::thread forger([&] {
    if (!watch.wait_for(20, 60s)) return;
    const hil::FrameStamp far{std::uint64_t{1} << 63, 0};
    hil::PlantState s;
    s.stamp = far;
    s.valid = true;
    state_w.write(transport::to_idl(s));
    hil::ForceDemand d;
    d.stamp = far;
    demand_w.write(transport::to_idl(d));
    hil::ValveCommand c;
    c.stamp = far;
    cmd_w.write(transport::to_idl(c));
    forged = true;
  });

  const bool complete = run_rig(rig_file, sets, collector, recorder, watch, forger);
  EXPECT_TRUE(forged.load());
  EXPECT_TRUE(complete);
  EXPECT_EQ(collector.counts().incomplete_rows, 0U);
  const auto tuner = sup.health("tuner");
  ASSERT_TRUE(tuner.has_value());
  EXPECT_GE(by_reason(*tuner, InputFault::future_frame), 1U);

  expect_rig_csv_equals_sim(rig, rig_csv,
                            {"duration=1.0", "controller.mode=type2", "controller.tuner.weights=" + weights});
}

}  // namespace
}  // namespace hil::rig::test
