// The cascade closed around the real plant (QuarterCarPlant: valve, play,
// stiff oil column, relief), both loops at 1 kHz, plant RK4 sub-steps, the
// controllers with their own nominal model while the plant is perturbed.
// These are system checks with generous margins (the measured figures are
// recorded as test properties); the laws' own properties are tested against
// derived bounds in test_force_loop.cpp and test_valve_loop.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/control/valve_loop.h"
#include "hil/model/quarter_car_plant.h"
#include "test_support.h"

namespace hil::control {
namespace {

constexpr double kT = 1.0e-3;

using test::state_from_truth;

struct RunResult {
  double rms_accel = 0.0, peak_z_s = 0.0, final_z_s = 0.0, final_f_d = 0.0;
  bool finite = true;
};

RunResult run(const model::PlantParams& plant_params, const road::Road& road, bool active, const Gains& g,
              double duration, ValveLawKind law_kind = ValveLawKind::dynamic) {
  model::PlantParams p = plant_params;
  p.actuator_active = active;
  model::QuarterCarPlant plant(p, road);
  plant.reset(0.0);
  ForceLoop force{ForceLoopParams{}};  // nominal model, defaults
  ValveLoopParams vp;
  vp.law = law_kind;
  const std::unique_ptr<ValveLaw> valve = make_valve_law(vp);
  force.reset(0.0);
  valve->reset(0.0);
  RunResult r;
  double sum = 0.0;
  const int n = static_cast<int>(std::lround(duration / kT));
  for (int k = 0; k < n; ++k) {
    const PlantTruth truth = plant.truth();
    sum += truth.ddz_s_mps2 * truth.ddz_s_mps2;
    r.peak_z_s = std::max(r.peak_z_s, std::abs(truth.z_s_m));
    double i_sv = 0.0;
    if (active) {
      const PlantState st = state_from_truth(truth, static_cast<std::uint64_t>(k));
      const ForceDemand d = force.update(st, g);
      const ValveCommand c = valve->update(st, d, g);
      i_sv = c.i_sv_m;
      r.final_f_d = d.f_d_n;
      r.finite = r.finite && std::isfinite(d.f_d_n) && std::isfinite(d.df_d_nps) && std::isfinite(d.ddf_d_nps2) &&
                 std::isfinite(c.i_sv_m);
    }
    plant.advance(i_sv, kT);
  }
  r.final_z_s = plant.state()[model::kZs];
  r.rms_accel = std::sqrt(sum / n);
  return r;
}

std::string fmt(const RunResult& r) {
  return "rms " + std::to_string(r.rms_accel) + " m/s², peak z_s " + std::to_string(r.peak_z_s) + " m";
}

/// The robustness rows: the plant differs from the controllers' model.
std::vector<std::pair<std::string, model::PlantParams>> robustness_rows() {
  std::vector<std::pair<std::string, model::PlantParams>> rows;
  const model::PlantParams nominal;
  rows.emplace_back("nominal", nominal);
  for (double f : {0.8, 1.2}) {
    model::PlantParams p = nominal;
    p.vehicle.m_s_kg *= f;
    rows.emplace_back("m_s x" + std::to_string(f), p);
    p = nominal;
    p.vehicle.k_s_npm *= f;
    rows.emplace_back("k_s x" + std::to_string(f), p);
  }
  for (double f : {0.5, 1.5}) {
    model::PlantParams p = nominal;
    p.actuator.tau_s *= f;
    rows.emplace_back("tau x" + std::to_string(f), p);
  }
  model::PlantParams all = nominal;
  all.vehicle.m_s_kg *= 1.2;
  all.vehicle.k_s_npm *= 0.8;
  all.actuator.tau_s *= 1.5;
  rows.emplace_back("m_s x1.2 k_s x0.8 tau x1.5", all);
  return rows;
}

// A smooth 5 cm, 0.5 s cosine bump (feasible: the piston speed it needs,
// ≈ 0.31 m/s peak, is just inside the valve's no-load 0.33 m/s). The cascade
// isolates the body: RMS body acceleration below 40 % of the passive one on the
// same plant for every robustness row (measured: 0.14 against 1.27 m/s²
// nominal, worst ratio 0.26 with m_s ×1.2, k_s ×0.8, τ ×1.5 together).
TEST(ClosedLoop, SmoothBumpIsIsolatedOnEveryRobustnessRow) {
  const Gains g = recommended_fixed_gains();
  const test::BumpRoad bump(0.05, 0.5, 0.5);
  for (const auto& [name, plant] : robustness_rows()) {
    const RunResult passive = run(plant, bump, false, g, 3.0);
    const RunResult active = run(plant, bump, true, g, 3.0);
    ::testing::Test::RecordProperty("bump " + name, fmt(active) + " (passive " + fmt(passive) + ")");
    ASSERT_TRUE(active.finite) << name;
    EXPECT_LT(active.rms_accel, 0.4 * passive.rms_accel) << name;
    EXPECT_LT(active.peak_z_s, passive.peak_z_s) << name;
    EXPECT_LT(std::abs(active.final_z_s), 1e-3) << name;
  }
}

TEST(ClosedLoop, OrdinaryValveLawIsFarWorseOnTheSameBump) {
  const Gains g = recommended_fixed_gains();
  const test::BumpRoad bump(0.05, 0.5, 0.5);
  const model::PlantParams plant;
  const RunResult dyn = run(plant, bump, true, g, 3.0);
  const RunResult ord = run(plant, bump, true, g, 3.0, ValveLawKind::ordinary);
  ::testing::Test::RecordProperty("bump ordinary", fmt(ord));
  ASSERT_TRUE(ord.finite);
  EXPECT_GT(ord.rms_accel, 5.0 * dyn.rms_accel);
}

// Road discontinuities are NOT feasible for this valve: after a 10 cm step the
// wheel moves at metres per second, the valve passes at most ≈ 0.33 m/s of
// piston speed and opens within τ, so the oil column locks and f_a runs into
// the relief (±P_s A_p). RMS acceleration is then worse than passive (recorded,
// not asserted). What is asserted: no NaN, no wind-up drift — the body returns
// to z_s = 0 and f_d settles at the spring force k_s·0.1 m the actuator must
// hold — and the peak body displacement stays below the passive one.
TEST(ClosedLoop, StepStaysFiniteAndDoesNotDrift) {
  const Gains g = recommended_fixed_gains();
  const test::StepRoad step(0.10, 1.0);
  const model::PlantParams plant;
  const RunResult passive = run(plant, step, false, g, 4.0);
  const RunResult active = run(plant, step, true, g, 4.0);
  ::testing::Test::RecordProperty("step", fmt(active) + " (passive " + fmt(passive) + ")");
  ASSERT_TRUE(active.finite);
  EXPECT_LT(std::abs(active.final_z_s), 1e-3);
  EXPECT_NEAR(active.final_f_d, -plant.vehicle.k_s_npm * 0.10, 0.02 * plant.vehicle.k_s_npm * 0.10);
  EXPECT_LT(active.peak_z_s, passive.peak_z_s);
}

// Road 1 of the paper (eq. 38) with its three jumps: same story as the step at
// each jump; between them the body is held still. Asserted: finite, no drift.
TEST(ClosedLoop, PaperRoad1StaysFiniteAndDoesNotDrift) {
  const Gains g = recommended_fixed_gains();
  const test::Paper1Road road;
  for (const auto& [name, plant] : robustness_rows()) {
    const RunResult active = run(plant, road, true, g, 7.0);
    ::testing::Test::RecordProperty("road1 " + name, fmt(active));
    ASSERT_TRUE(active.finite) << name;
    EXPECT_LT(std::abs(active.final_z_s), 1e-3) << name;
    EXPECT_LT(active.peak_z_s, 0.10) << name;
  }
}

}  // namespace
}  // namespace hil::control
