// A run that cannot complete says so: a diverging plant stops the simulator
// at the first non-finite state with the step, time and state component; a
// stop request ends it before the next control step. Either way the rows
// handed on are every row up to there, and all finite.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/config/scenario.h"
#include "hil/run/run_row.h"
#include "hil/sim/simulator.h"

namespace hil::sim {
namespace {

std::string scenario(const char* name) { return std::string(HIL_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml"; }

bool all_finite(const run::RunRow& r) {
  for (double v : run::row_values(r)) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Within every documented range, but explicit RK4 at 1e-4 s cannot hold a
// 1 g wheel on a 1e9 N/m tyre (ω h = 100, the stability limit is 2.8);
// passive: the valve loop would refuse such a wheel itself.
const std::vector<std::string> kDiverging{"vehicle.k_t=1e9", "vehicle.m_u=1e-3", "controller.mode=passive",
                                          "duration=2"};

TEST(SimOutcome, DivergenceStopsAtTheFirstNonFiniteStateNamingStepTimeAndComponent) {
  const auto sc = config::load_scenario(scenario("paper_road1"), kDiverging);
  Simulator sim(sc);
  std::vector<run::RunRow> rows;
  const SimResult r = sim.run([&](const run::RunRow& row) { rows.push_back(row); });
  ASSERT_EQ(r.outcome, SimOutcome::diverged) << r.error;
  EXPECT_EQ(r.steps, rows.size());
  EXPECT_EQ(r.steps_expected, 2000U);
  ASSERT_LT(rows.size(), 2000U);
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_TRUE(all_finite(rows[k])) << "row " << k;
  // The message names the step after the last row, its time and a state component.
  const std::string step = "step " + std::to_string(rows.size()) + " ";
  EXPECT_NE(r.error.find("plant state diverged at " + step), std::string::npos) << r.error;
  std::ostringstream t;
  t.precision(9);
  t << "(t = " << static_cast<double>(rows.size()) * 1e-3 << " s)";
  EXPECT_NE(r.error.find(t.str()), std::string::npos) << r.error;
  bool names_component = false;
  for (Eigen::Index i = 0; i < 8; ++i) {
    names_component |= r.error.find(std::string(model::plant_state_name(i)) + " = ") != std::string::npos;
  }
  EXPECT_TRUE(names_component) << r.error;
  // The same scenario with the default tyre completes.
  const auto ok = config::load_scenario(scenario("paper_road1"), {"duration=2"});
  EXPECT_EQ(Simulator(ok).run().outcome, SimOutcome::completed);
}

std::size_t g_polls = 0;
bool stop_after_100_polls() { return ++g_polls > 100; }

TEST(SimOutcome, AStopRequestEndsTheRunBeforeTheNextControlStep) {
  const auto sc = config::load_scenario(scenario("paper_road1"), {"duration=10"});
  Simulator sim(sc);
  std::vector<run::RunRow> rows;
  g_polls = 0;
  const SimResult r = sim.run([&](const run::RunRow& row) { rows.push_back(row); }, {}, &stop_after_100_polls);
  EXPECT_EQ(r.outcome, SimOutcome::interrupted);
  EXPECT_EQ(rows.size(), 100U) << "polled before every step: the 101st poll stops before step 100";
  EXPECT_EQ(r.steps, 100U);
  EXPECT_EQ(r.steps_expected, 10000U);
  EXPECT_DOUBLE_EQ(r.sim_time_s, 0.1);
  EXPECT_EQ(r.metrics.samples, 100U);
}

}  // namespace
}  // namespace hil::sim
