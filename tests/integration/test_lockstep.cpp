// A lockstep rig reproduces `hil sim` bit for bit: the five services run as
// separate processes over DDS, a RunCollector in this process joins their
// topics into run rows, and the CSV it writes equals `hil sim --out` on the
// same scenario byte for byte (and every row equals the in-process
// Simulator's in every bit).

#include <gtest/gtest.h>

#include <cstring>
#include <utility>
#include <vector>

#include "hil/control/gains.h"
#include "hil/fuzzy/tuner.h"
#include "hil/rig/rig.h"
#include "hil/sim/simulator.h"
#include "rig_fixture.h"

namespace hil::rig::test {
namespace {

class Lockstep : public RigProcessTest {
 protected:
  /// Runs the default rig with `sets` (plus the domain, one observer, a
  /// short duration) and compares with hil sim given `sim_sets`.
  void run_and_compare(std::uint32_t domain_id, std::vector<std::string> scenario_sets,
                       std::size_t faults = 0) {
    const std::string rig_file = source_path("configs/rigs/default.yaml");
    std::vector<std::string> sets{this->domain(static_cast<int>(domain_id)), "timing.observers=1",
                                  "timing.status_period_s=0.2", "scenario.duration=1.5"};
    std::vector<std::string> sim_sets{"duration=1.5"};
    for (const auto& s : scenario_sets) {
      sets.push_back("scenario." + s);
      sim_sets.push_back(s);
    }
    sets = with(sets, loopback());
    const RigConfig rig = load_rig(rig_file, sets);
    ASSERT_EQ(rig.step_count(), 1500U);
    ASSERT_EQ(rig.scenario.sensor_faults.size() + rig.scenario.actuator_faults.size(), faults);

    const std::string rig_csv = dir_ + "/rig.csv";
    std::vector<run::RunRow> rows;
    RunRecorder recorder(rig.scenario, rig_csv);
    RunCollector collector(rig, [&](const run::RunRow& r) {
      recorder.add(r);
      rows.push_back(r);
    });
    start_services(rig_file, sets);
    const auto t0 = std::chrono::steady_clock::now();
    const bool complete = collector.run(20s, [&] { return std::chrono::steady_clock::now() - t0 < 90s; });
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    recorder.close();
    expect_all_exit_cleanly(20000ms);
    EXPECT_TRUE(complete);
    EXPECT_EQ(collector.counts().rows, rig.step_count());
    EXPECT_EQ(collector.counts().incomplete_rows, 0U);
    EXPECT_EQ(collector.counts().duplicates, 0U);
    EXPECT_EQ(collector.safe_state_entries(), 0U);
    std::cout << "[measured] lockstep rig (" << config::to_string(rig.scenario.controller.mode) << "), "
              << rig.step_count() << " steps over DDS in " << wall_s << " s incl. start-up ("
              << static_cast<double>(rig.step_count()) / wall_s << " steps/s)\n";

    // The hil-sim binary on the same scenario file and overrides.
    const std::string sim_csv = dir_ + "/sim.csv";
    std::vector<std::string> args{"--config", rig.scenario_path, "--out", sim_csv, "--log-level", "warn"};
    for (const auto& s : sim_sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    children_->start("hil-sim", bin("hil-sim"), args);
    ASSERT_TRUE(children_->wait("hil-sim", 60000ms));
    ASSERT_EQ(children_->exit_code("hil-sim"), 0) << children_->log("hil-sim");
    const std::string a = read_file(rig_csv);
    const std::string b = read_file(sim_csv);
    EXPECT_GT(a.size(), 1000U);
    EXPECT_TRUE(a == b) << "rig CSV " << rig_csv << " differs from hil sim's " << sim_csv;

    // In-process Simulator: every value of every row, bit for bit.
    std::vector<run::RunRow> ref;
    sim::Simulator simulator(rig.scenario);
    simulator.run([&](const run::RunRow& r) { ref.push_back(r); });
    if (faults > 0) {
      // ... and the faults acted: without them the run is another one.
      config::Scenario clean = rig.scenario;
      clean.sensor_faults.clear();
      clean.actuator_faults.clear();
      std::vector<run::RunRow> unfaulted;
      sim::Simulator(clean).run([&](const run::RunRow& r) { unfaulted.push_back(r); });
      ASSERT_EQ(unfaulted.size(), ref.size());
      std::size_t differ = 0;
      for (std::size_t k = 0; k < ref.size(); ++k) differ += ref[k].z_s_m != unfaulted[k].z_s_m ? 1 : 0;
      EXPECT_GT(differ, 100U) << "the faults changed nothing";
    }
    if (faults > 0) {
      // The faults column: bit i while item i's window [start, start + duration)
      // holds (the windows as the test wrote them, each item's bit from its place).
      std::vector<std::pair<double, double>> windows(faults);
      for (std::size_t i = 0; i < rig.scenario.sensor_faults.size(); ++i) {
        const auto& f = rig.scenario.sensor_faults[i];
        windows[rig.scenario.sensor_fault_item(i)] = {f.start_s, f.start_s + f.duration_s};
      }
      for (std::size_t i = 0; i < rig.scenario.actuator_faults.size(); ++i) {
        const auto& f = rig.scenario.actuator_faults[i];
        windows[rig.scenario.actuator_fault_item(i)] = {f.start_s, f.start_s + f.duration_s};
      }
      std::size_t with_faults = 0;
      for (const auto& r : rows) {
        std::uint64_t want = 0;
        for (std::size_t i = 0; i < faults; ++i) {
          if (r.t_s >= windows[i].first - 1e-9 && r.t_s < windows[i].second - 1e-9) want |= 1ULL << i;
        }
        ASSERT_EQ(r.faults, static_cast<double>(want)) << "t = " << r.t_s;
        with_faults += want != 0 ? 1 : 0;
      }
      EXPECT_GT(with_faults, 1000U);
    }
    ASSERT_EQ(rows.size(), ref.size());
    std::size_t first_bad = rows.size();
    for (std::size_t k = 0; k < rows.size() && first_bad == rows.size(); ++k) {
      const auto x = run::row_values(rows[k]);
      const auto y = run::row_values(ref[k]);
      if (std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) != 0) first_bad = k;
    }
    if (first_bad < rows.size()) {
      const auto x = run::row_values(rows[first_bad]);
      const auto y = run::row_values(ref[first_bad]);
      for (std::size_t c = 0; c < x.size(); ++c) {
        if (std::memcmp(&x[c], &y[c], sizeof(double)) != 0) {
          ADD_FAILURE() << "row " << first_bad << " column " << run::kRunColumns[c] << ": rig " << x[c] << " sim "
                        << y[c];
          break;
        }
      }
    }
  }
};

TEST_F(Lockstep, FixedEqualsSimBitForBit) { run_and_compare(150, {}); }

TEST_F(Lockstep, PassiveEqualsSimBitForBit) { run_and_compare(151, {"controller.mode=passive"}); }

// A fault campaign (issue 17) of the plant side: the rig and hil sim take the
// same faulted frames, so the runs stay equal bit for bit (noise seeded).
TEST_F(Lockstep, FaultsEqualSimBitForBit) {
  run_and_compare(161, {"faults=[{kind: offset, channel: body_accel, start_s: 0.3, duration_s: 0.4, value: 0.8}, "
                        "{kind: stuck, channel: wheel_disp, start_s: 0.5, duration_s: 0.2}, "
                        "{kind: noise, channel: body_vel, start_s: 0.1, value: 0.01}, "
                        "{kind: spikes, channel: actuator_force, start_s: 0.2, period_s: 0.1, value: 300}, "
                        "{kind: spool_stuck, start_s: 0.25, duration_s: 0.05}, "
                        "{kind: valve_gain, start_s: 0.4, duration_s: 0.3, value: 0.5}, "
                        "{kind: supply_pressure, start_s: 0.9, duration_s: 0.3, value: 6e6}, "
                        "{kind: leakage, start_s: 1.0, value: 20}, "
                        "{kind: bypass_stuck, start_s: 1.2, duration_s: 0.1, value: 0.3}]"},
                  9);
}

// The type-2 tuner in its own process: gains stamped k reach both
// controllers before step k+1, exactly hil sim's order.
TEST_F(Lockstep, Type2EqualsSimBitForBit) {
  fuzzy::TunerConfig cfg;
  cfg.base_gains = control::recommended_fixed_gains();
  const std::string weights = dir_ + "/type2.json";
  fuzzy::GainTuner(cfg).save(weights);
  run_and_compare(152, {"controller.mode=type2", "controller.tuner.weights=" + weights});
}

}  // namespace
}  // namespace hil::rig::test
