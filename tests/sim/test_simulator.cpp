// The simulator pipeline against a second method: driving the plant library
// directly with the same inputs must give the same numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "hil/config/scenario.h"
#include "hil/model/quarter_car_plant.h"
#include "hil/run/run_csv.h"
#include "hil/sim/simulator.h"

namespace hil::sim {
namespace {

namespace fs = std::filesystem;

std::string scenario(const char* name) { return std::string(HIL_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml"; }

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("hil_sim_" + std::to_string(::getpid()) + "_" + name);
}

TEST(Simulator, PassiveRunEqualsDrivingThePlantDirectly) {
  const auto sc = config::load_scenario(scenario("paper_road1"), {"controller.mode=passive", "duration=2"});
  Simulator sim(sc);
  std::vector<run::RunRow> rows;
  sim.run([&](const run::RunRow& r) { rows.push_back(r); });
  ASSERT_EQ(rows.size(), 2000u);

  const auto road = road::make_road(sc.road);
  model::QuarterCarPlant plant(sc.plant, *road);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const PlantTruth t = plant.truth();
    ASSERT_EQ(rows[k].z_s_m, t.z_s_m) << k;
    ASSERT_EQ(rows[k].ddz_s_mps2, t.ddz_s_mps2) << k;
    ASSERT_EQ(rows[k].f_a_n, 0.0) << k;
    ASSERT_EQ(rows[k].t_s, static_cast<double>(k) * 1e-3) << k;
    plant.advance_to(0.0, static_cast<double>(k + 1) * 1e-3);
  }
}

TEST(Simulator, OpenLoopDrivesTheValveFromTheTable) {
  const auto table = temp("ol.csv");
  {
    std::ofstream out(table);
    out << "t,i_sv\n0,0\n0.5,2e-4\n1.0,-1e-4\n2,0\n";
  }
  const auto sc = config::load_scenario(
      scenario("bump"), {"controller.mode=open_loop", "controller.open_loop.file=" + table.string(), "duration=2"});
  Simulator sim(sc);
  std::vector<run::RunRow> rows;
  sim.run([&](const run::RunRow& r) { rows.push_back(r); });
  fs::remove(table);
  // The command column is the table, linearly interpolated (second method: by hand).
  EXPECT_NEAR(rows[250].i_sv_m, 1e-4, 1e-18);
  EXPECT_NEAR(rows[750].i_sv_m, 0.5e-4, 1e-18);
  // And the plant integrates exactly that command.
  const auto road = road::make_road(sc.road);
  model::QuarterCarPlant plant(sc.plant, *road);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].f_a_n, plant.truth().f_a_n) << k;
    plant.advance_to(rows[k].i_sv_m, static_cast<double>(k + 1) * 1e-3);
  }
  double peak = 0;
  for (const auto& r : rows) peak = std::max(peak, std::abs(r.f_a_n));
  EXPECT_GT(peak, 100.0);  // the valve really moved the actuator
}

TEST(Simulator, RunCsvHasTheDesignHeaderAndRoundTripsExactly) {
  const auto sc = config::load_scenario(scenario("paper_road1"), {"duration=0.5"});
  const auto path = temp("run.csv");
  std::vector<run::RunRow> rows;
  {
    run::RunCsvWriter w(path.string());
    Simulator sim(sc);
    sim.run([&](const run::RunRow& r) {
      rows.push_back(r);
      w.write(r);
    });
    w.close();
  }
  const run::CsvTable t = run::read_csv(path.string());
  fs::remove(path);
  const std::vector<std::string> design = {"t", "z_r", "z_s", "dz_s", "ddz_s", "z_u", "dz_u", "ddz_u",
                                           "f_a", "f_d", "x_sp", "i_sv", "s", "s_f", "lambda1", "lambda2",
                                           "lambda3", "lambda4", "lambda5"};
  for (std::size_t i = 0; i < design.size(); ++i) EXPECT_EQ(t.columns[i], design[i]);
  ASSERT_EQ(t.rows.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto v = run::row_values(rows[k]);
    for (std::size_t c = 0; c < run::kRunColumnCount; ++c) ASSERT_EQ(t.rows[k][c], v[c]) << k << "," << c;
  }
}

TEST(Simulator, CommandDelayShiftsTheAppliedCommandByWholePeriods) {
  const auto table = temp("ol2.csv");
  std::ofstream(table) << "0,1e-4\n10,1e-4\n";
  const std::vector<std::string> base = {"controller.mode=open_loop",
                                         "controller.open_loop.file=" + table.string(), "duration=0.2"};
  auto with_delay = base;
  with_delay.push_back("sim.command_delay_steps=3");
  std::vector<run::RunRow> a, b;
  Simulator(config::load_scenario(scenario("bump"), base)).run([&](const run::RunRow& r) { a.push_back(r); });
  Simulator(config::load_scenario(scenario("bump"), with_delay)).run([&](const run::RunRow& r) { b.push_back(r); });
  fs::remove(table);
  // With a constant command from t = 0, a 3-step delay is a 3-step time shift
  // of the spool (to rounding: sub-steps come from absolute times, whose last
  // bits differ between the shifted grids).
  for (std::size_t k = 3; k < a.size(); ++k) ASSERT_NEAR(b[k].x_sp_m, a[k - 3].x_sp_m, 1e-12 * 1e-4) << k;
  EXPECT_EQ(b[2].x_sp_m, 0.0);
}

TEST(Simulator, FixedCascadeRunsEveryRoadWithoutNanAndWithinTheForceLimit) {
  for (const char* name : {"paper_road1", "paper_road2_step", "bump", "iso8608_c"}) {
    const auto sc = config::load_scenario(scenario(name), {"duration=3"});
    Simulator sim(sc);
    const double limit = sc.plant.actuator.force_limit_n();
    sim.run([&](const run::RunRow& r) {
      for (double v : run::row_values(r)) ASSERT_TRUE(std::isfinite(v)) << name << " t=" << r.t_s;
      ASSERT_LE(std::abs(r.f_a_n), limit) << name;
    });
  }
}

}  // namespace
}  // namespace hil::sim
