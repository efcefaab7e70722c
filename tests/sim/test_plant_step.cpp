// The plant side of a step (hil::sim::PlantStep) and its safe state, without
// DDS: misses → hold → passive → resume against the rule written out here; the
// step with fresh commands against the Simulator bit for bit (a second
// composition of the same parts); the safe state's "actuator disabled" as the
// bypass opened, and as the passive twin without a bypass.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hil/ingest/ingest.h"
#include "hil/sim/control_stack.h"
#include "hil/sim/plant_step.h"
#include "hil/run/run_row.h"
#include "hil/sim/safe_state.h"
#include "hil/sim/simulator.h"

namespace hil::sim {
namespace {

TEST(SafeState, MissesHoldThenSafeThenPassiveThenResume) {
  SafeStateConfig c;
  c.max_missed_commands = 3;
  c.safe_i_sv_m = -1e-4;
  c.hold_s = 0.01;
  c.resume_after = 2;
  SafeStateMachine m(c);
  const double dt = 1e-3;
  double t = 0.0;
  auto step = [&](bool fresh, double cmd) {
    const SafeDecision d = m.step(fresh, cmd, t);
    t += dt;
    return d;
  };
  EXPECT_EQ(step(true, 2e-4).i_sv_m, 2e-4);
  EXPECT_EQ(step(false, 9.0).i_sv_m, 2e-4);  // zero-order hold
  EXPECT_EQ(step(false, 9.0).i_sv_m, 2e-4);
  EXPECT_EQ(m.mode(), SafeMode::normal);
  SafeDecision d = step(false, 9.0);  // third consecutive miss
  EXPECT_EQ(m.mode(), SafeMode::hold);
  EXPECT_EQ(d.i_sv_m, -1e-4);
  EXPECT_FALSE(d.passive);
  EXPECT_EQ(m.safe_entries(), 1U);
  d = step(true, 3e-4);  // one fresh is not enough
  EXPECT_EQ(m.mode(), SafeMode::hold);
  d = step(false, 0.0);
  for (int i = 0; i < 12; ++i) d = step(false, 0.0);
  EXPECT_EQ(m.mode(), SafeMode::passive);
  EXPECT_TRUE(d.passive);
  EXPECT_EQ(step(true, 5e-4).i_sv_m, -1e-4);
  d = step(true, 6e-4);
  EXPECT_EQ(m.mode(), SafeMode::normal);
  EXPECT_EQ(d.i_sv_m, 6e-4);
  EXPECT_FALSE(d.passive);
  EXPECT_EQ(m.held_cycles(), 2U);
}

TEST(PlantStep, FreshCommandsReproduceTheSimulator) {
  config::Scenario sc = config::load_scenario(std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml",
                                              {"duration=0.3"});
  Simulator simulator(sc);
  std::vector<run::RunRow> ref;
  simulator.run([&](const run::RunRow& r) { ref.push_back(r); });

  PlantStep plant(sc, SafeStateConfig{});
  ingest::Ingest ingest(sc.ingest);
  ingest.reset();
  ControlStack stack(sc);
  stack.reset();
  for (std::uint64_t k = 0; k < plant.step_count(); ++k) {
    PlantTruth truth;
    RoadSample road;
    SensorFrame frame;
    const double t = static_cast<double>(k) * plant.period_s();
    plant.sample(k, std::llround(t * 1e9), truth, road, frame);
    const PlantState state = ingest.process(frame);
    const ControlOutput out = stack.step(state);
    const run::RunRow row = run::make_row(truth, state, out.demand, out.command, out.gains_used);
    const auto x = run::row_values(row);
    const auto y = run::row_values(ref[k]);
    for (std::size_t c = 0; c < x.size(); ++c) {
      ASSERT_EQ(std::memcmp(&x[c], &y[c], sizeof(double)), 0)
          << "step " << k << " column " << run::kRunColumns[c] << ": " << x[c] << " vs " << y[c];
    }
    EXPECT_EQ(road.z_r_m, truth.z_r_m);
    plant.advance(true, out.command.i_sv_m, out.command.bypass_cmd);
  }
}

/// Road 1 with `sets`, a safe state after 5 misses and 50 ms of hold: 100
/// steps of a steady opening (f_a builds up), then 100 misses (hold, then
/// passive). Returns the truth at step 200; `k` is left there.
struct SafeStateRun {
  explicit SafeStateRun(const std::vector<std::string>& sets)
      : sc(config::load_scenario(std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml", sets)),
        plant(sc, [] {
          SafeStateConfig c;
          c.max_missed_commands = 5;
          c.hold_s = 0.05;
          return c;
        }()) {}
  PlantTruth drive_into_safe_state() {
    for (; k < 100; ++k) step(true, 1e-4);
    sample();
    EXPECT_GT(std::abs(truth.f_a_n), 1.0);
    for (; k < 200; ++k) step(false, 0.0);
    sample();
    return truth;
  }
  void sample() { plant.sample(k, 0, truth, road, frame); }
  void step(bool fresh, double i_sv) {
    sample();
    plant.advance(fresh, i_sv);
  }
  config::Scenario sc;
  PlantStep plant;
  PlantTruth truth;
  RoadSample road;
  SensorFrame frame;
  std::uint64_t k = 0;
};

TEST(PlantStep, SafeStateDisablesTheActuator) {
  SafeStateRun run({"duration=1"});
  const PlantTruth t = run.drive_into_safe_state();
  EXPECT_EQ(run.plant.mode(), SafeMode::passive);
  // "Actuator disabled" is the bypass opened (BypassParams): the force bleeds
  // away through it, to within what the open bypass's ≈24 N·s/m leave.
  EXPECT_GT(t.bypass_opening, 0.9);
  EXPECT_LT(std::abs(t.f_a_n), 20.0);
  EXPECT_TRUE(std::isfinite(t.z_s_m));
  for (int i = 0; i < 3; ++i, ++run.k) run.step(true, 0.0);
  EXPECT_EQ(run.plant.mode(), SafeMode::normal);
}

TEST(PlantStep, WithoutABypassTheSafeStateIsThePassiveTwin) {
  SafeStateRun run({"duration=1", "actuator.bypass.enabled=false"});
  const PlantTruth t = run.drive_into_safe_state();
  EXPECT_EQ(run.plant.mode(), SafeMode::passive);
  EXPECT_EQ(t.f_a_n, 0.0);
  EXPECT_EQ(t.bypass_opening, 0.0);
}

}  // namespace
}  // namespace hil::sim

namespace hil::sim {
namespace {

// The scenario's faults act in the plant side of the step, on the frame
// only: with a stuck body accelerometer from 0.6 s to 0.7 s (road 1's first
// piece runs from 0.3 s) the frames differ
// from the un-faulted step's on that channel, in that window, and nowhere
// else, and the truth does not differ at all while the commands are the same.
TEST(PlantStep, SensorFaultsChangeTheFrameInTheirWindowOnly) {
  const std::string file = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
  const config::Scenario clean = config::load_scenario(file, {"duration=0.8"});
  const config::Scenario faulted = config::load_scenario(
      file, {"duration=0.8", "faults=[{kind: stuck, channel: body_accel, start_s: 0.6, duration_s: 0.1}]"});
  ASSERT_EQ(faulted.sensor_faults.size(), 1U);
  const SafeStateConfig safe{};
  PlantStep a(clean, safe);
  PlantStep b(faulted, safe);
  const auto ch = static_cast<std::size_t>(SensorChannel::body_accel);
  std::size_t changed = 0;
  double held = 0.0;
  for (std::uint64_t k = 0; k < a.step_count(); ++k) {
    PlantTruth ta, tb;
    SensorFrame fa, fb;
    a.sample(k, static_cast<std::int64_t>(k) * 1'000'000, ta, fa);
    b.sample(k, static_cast<std::int64_t>(k) * 1'000'000, tb, fb);
    const bool in_window = k >= 600 && k < 700;
    ASSERT_EQ(tb.faults_active, in_window ? 1U : 0U) << "the truth tells the fault's window, step " << k;
    tb.faults_active = ta.faults_active;
    ASSERT_EQ(std::memcmp(&ta, &tb, sizeof ta), 0) << "truth at step " << k;
    for (std::size_t c = 0; c < kSensorChannelCount; ++c) {
      if (c == ch && in_window) {
        if (k == 600) held = fa.raw[c];  // the value at the fault's first sample (identity calibration)
        ASSERT_EQ(fb.raw[c], held) << k;
        changed += fa.raw[c] != fb.raw[c] ? 1 : 0;
      } else {
        ASSERT_EQ(std::memcmp(&fa.raw[c], &fb.raw[c], sizeof(double)), 0) << "channel " << c << " step " << k;
      }
    }
    (void)a.advance(true, 0.0);
    (void)b.advance(true, 0.0);
  }
  EXPECT_GT(changed, 90U) << "the body moves: a stuck sensor differs from the live one";
}

// Actuator faults act in the plant side of the step, on the plant. A supply
// pressure of 30 % from 0.3 s to 0.7 s under a bang-bang valve: |f_a| stays
// within the new P_s A_p in every frame of the window (and reaches it), and
// exceeds it outside, where the supply is whole.
TEST(PlantStep, SupplyPressureDropBoundsTheForceByTheNewSupply) {
  const std::string file = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
  const config::Scenario sc = config::load_scenario(
      file, {"duration=1.0", "faults=[{kind: supply_pressure, start_s: 0.3, duration_s: 0.4, value: 3102750}]"});
  ASSERT_EQ(sc.actuator_faults.size(), 1U);
  const double bound_n = 3102750.0 * sc.plant.actuator.A_p_m2;
  ASSERT_NEAR(bound_n, 0.3 * sc.plant.actuator.force_limit_n(), 1e-6);
  PlantStep step(sc, SafeStateConfig{});
  double in_max = 0.0, out_max = 0.0;
  for (std::uint64_t k = 0; k < step.step_count(); ++k) {
    PlantTruth truth;
    SensorFrame frame;
    step.sample(k, static_cast<std::int64_t>(k) * 1'000'000, truth, frame);
    const bool in_window = k >= 300 && k < 700;
    (in_window ? in_max : out_max) = std::max(in_window ? in_max : out_max, std::abs(truth.f_a_n));
    if (in_window) {
      ASSERT_LE(std::abs(truth.f_a_n), bound_n) << "frame " << k;
    }
    const double stroke = sc.plant.actuator.spool_stroke_m;
    (void)step.advance(true, (k / 125) % 2 == 0 ? stroke : -stroke);  // ±full stroke at 4 Hz
  }
  EXPECT_GT(in_max, 0.95 * bound_n) << "the valve pushes the force to the lower supply's limit";
  EXPECT_GT(out_max, 1.5 * bound_n) << "outside the window the whole supply is there";
}

// A stuck spool holds its position bit for bit while the commands go on; a
// bypass stuck closed stays closed when the safe state asks it to open; one
// stuck open opens with its lag, o(t) = 1 + (o(t0) − 1) e^{−(t − t0)/τ_b}, under a
// controller asking it closed.
TEST(PlantStep, StuckSpoolAndStuckBypassIgnoreTheirCommands) {
  const std::string file = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
  const config::Scenario sc = config::load_scenario(
      file, {"duration=1.0", "faults=[{kind: spool_stuck, start_s: 0.2, duration_s: 0.1},"
                             " {kind: bypass_stuck, start_s: 0.5, duration_s: 0.2, value: 0},"
                             " {kind: bypass_stuck, start_s: 0.8, value: 1}]"});
  ASSERT_EQ(sc.actuator_faults.size(), 3U);
  SafeStateConfig safe;
  safe.max_missed_commands = 3;
  safe.hold_s = 0.02;
  PlantStep step(sc, safe);
  const double tau_b = sc.plant.bypass.time_constant_s;
  double x_sp_stuck = 0.0, last_cmd = 0.0, o_800 = 0.0;
  std::size_t safe_frames_closed = 0;
  for (std::uint64_t k = 0; k < step.step_count(); ++k) {
    PlantTruth truth;
    SensorFrame frame;
    step.sample(k, static_cast<std::int64_t>(k) * 1'000'000, truth, frame);
    // Bit i of the truth's faults_active: item i's window holds at frame k.
    const std::uint64_t want = (k >= 200 && k < 300 ? 1U : 0U) | (k >= 500 && k < 700 ? 2U : 0U) | (k >= 800 ? 4U : 0U);
    ASSERT_EQ(truth.faults_active, want) << "frame " << k;
    if (k == 200) x_sp_stuck = truth.x_sp_m;
    if (k > 200 && k <= 300) {
      ASSERT_EQ(truth.x_sp_m, x_sp_stuck) << "frame " << k;
      ASSERT_EQ(truth.i_sv_applied_m, last_cmd) << "the valve was still given its command";
    }
    if (k >= 501 && k < 700) {
      ASSERT_EQ(truth.bypass_opening, 0.0) << "stuck closed, frame " << k;
      if (step.mode() == SafeMode::passive) ++safe_frames_closed;
    }
    if (k == 800) o_800 = truth.bypass_opening;
    if (k > 800) {
      const double t = static_cast<double>(k - 800) * 1e-3;
      ASSERT_NEAR(truth.bypass_opening, 1.0 + (o_800 - 1.0) * std::exp(-t / tau_b), 1e-12) << "frame " << k;
    }
    // Commands: a sine on the spool; none from 0.5 s to 0.7 s (the safe state
    // would open the bypass), the bypass asked closed throughout.
    const bool fresh = !(k >= 500 && k < 700);
    last_cmd = 0.5 * sc.plant.actuator.spool_stroke_m * std::sin(2 * M_PI * 5.0 * static_cast<double>(k) * 1e-3);
    (void)step.advance(fresh, last_cmd, 0.0);
  }
  EXPECT_NE(x_sp_stuck, 0.0);
  EXPECT_GT(safe_frames_closed, 100U) << "the safe state was entered and could not open the bypass";
}



// The detection case end to end: the scenario's stuck body
// accelerometer (a sensor fault in the plant's step) reaches ingest, whose
// stuck check (20 samples, band 0, the channel noisy) flags it 19 frames
// after the fault began, and not before.
TEST(PlantStep, StuckSensorIsDetectedByIngestWithinItsSamples) {
  const std::string file = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
  const config::Scenario sc = config::load_scenario(
      file, {"duration=1.0", "sensors.body_accel.noise_std=0.02", "ingest.checks.body_accel.stuck_samples=20",
             "faults=[{kind: stuck, channel: body_accel, start_s: 0.5, duration_s: 0.2}]"});
  PlantStep step(sc, SafeStateConfig{});
  ingest::Ingest ingest(sc.ingest);
  std::int64_t first = -1;
  std::uint64_t flagged = 0;
  for (std::uint64_t k = 0; k < step.step_count(); ++k) {
    PlantTruth truth;
    SensorFrame frame;
    step.sample(k, static_cast<std::int64_t>(k) * 1'000'000, truth, frame);
    (void)ingest.process(frame);
    if (ingest.last_flags().stuck != 0) {
      if (first < 0) first = static_cast<std::int64_t>(k);
      ++flagged;
    }
    (void)step.advance(true, 0.0);
  }
  EXPECT_EQ(first, 519);
  EXPECT_EQ(flagged, 200U - 19U) << "flagged to the fault's last frame (699), then the noise is back";
  EXPECT_EQ(ingest.plausibility_counters().stuck_onsets[static_cast<std::size_t>(SensorChannel::body_accel)], 1U);
}


// Without a bypass the safe state hands the state to the passive twin and
// back: a stuck spool stays where it stuck through both hand-overs, and so
// does the valve's opening past the play (the play's memory goes along).
TEST(PlantStep, StuckSpoolHoldsItsOpeningThroughThePassiveTwin) {
  const std::string file = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
  const config::Scenario sc = config::load_scenario(
      file, {"duration=1.0", "actuator.bypass.enabled=false", "faults=[{kind: spool_stuck, start_s: 0.2, duration_s: 0.5}]"});
  SafeStateConfig safe;
  safe.max_missed_commands = 3;
  safe.hold_s = 0.02;
  PlantStep step(sc, safe);
  double x_sp = 0.0, x_v = 0.0;
  std::size_t on_twin = 0;
  for (std::uint64_t k = 0; k < step.step_count(); ++k) {
    PlantTruth truth;
    SensorFrame frame;
    step.sample(k, static_cast<std::int64_t>(k) * 1'000'000, truth, frame);
    if (k == 200) {
      x_sp = truth.x_sp_m;
      x_v = truth.x_v_m;
    }
    if (k > 200 && k < 700) {
      ASSERT_EQ(truth.x_sp_m, x_sp) << "frame " << k;
      ASSERT_EQ(truth.x_v_m, x_v) << "frame " << k;
    }
    on_twin += step.mode() == SafeMode::passive ? 1 : 0;
    // A command that turns round (so the play's memory sits off-centre), none from 0.3 s to 0.45 s.
    const double cmd = 0.5 * sc.plant.actuator.spool_stroke_m * std::sin(2 * M_PI * 5.0 * static_cast<double>(k) * 1e-3);
    (void)step.advance(!(k >= 300 && k < 450), cmd);
  }
  EXPECT_GT(on_twin, 100U) << "the safe state handed over to the twin and back";
  EXPECT_NE(x_v, x_sp) << "the play's memory was off-centre when the spool stuck (else the test shows nothing)";
}

}  // namespace
}  // namespace hil::sim
