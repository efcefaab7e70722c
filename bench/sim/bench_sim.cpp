// Real-time factor of the monolithic simulator on the paper's 7 s road-1
// scenario with 1e-4 s plant steps under a 1 kHz controller: passive, open-loop
// actuator drive (valve + actuator integrated, no controller) and the fixed-gain
// cascade. Counter `rt_factor` = simulated seconds per CPU second of the
// benchmark thread (Counter::kIsRate divides by the CPU time). The "Library
// was built as DEBUG" warning is about Debian's libbenchmark itself, not this
// binary (RelWithDebInfo: -O2 -DNDEBUG); the timed loop is compiled here.
// Also the bare plant step (no sensors, ingest or controllers) as the baseline
// the full pipeline is compared with in the same run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "hil/config/scenario.h"
#include "hil/model/quarter_car_plant.h"
#include "hil/road/road.h"
#include "hil/sim/simulator.h"

namespace {

std::string scenario_path() { return std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml"; }

std::string open_loop_table() {
  static const std::string path = [] {
    const auto p = std::filesystem::temp_directory_path() / "hil_bench_open_loop.csv";
    std::ofstream out(p);
    out << "t,i_sv\n";
    for (int k = 0; k <= 700; ++k) {
      const double t = k * 0.01;
      out << t << "," << 2e-4 * std::sin(2 * std::numbers::pi * 1.5 * t) << "\n";
    }
    return p.string();
  }();
  return path;
}

void run_scenario(benchmark::State& state, const std::vector<std::string>& sets) {
  const auto sc = hil::config::load_scenario(scenario_path(), sets);
  hil::sim::Simulator sim(sc);
  double simulated = 0.0;
  for (auto _ : state) {
    const auto r = sim.run();
    simulated += r.sim_time_s;
    benchmark::DoNotOptimize(r.metrics.rms_body_accel_mps2);
  }
  state.counters["rt_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_Paper7s_Passive(benchmark::State& s) { run_scenario(s, {"controller.mode=passive"}); }
void BM_Paper7s_OpenLoopActuator(benchmark::State& s) {
  run_scenario(s, {"controller.mode=open_loop", "controller.open_loop.file=" + open_loop_table()});
}
void BM_Paper7s_FixedCascade(benchmark::State& s) { run_scenario(s, {"controller.mode=fixed"}); }

/// Baseline: the plant alone, 7000 advances of 1 ms (70 000 RK4 sub-steps),
/// on road 1 and on the step road (no trigonometry: the road's share).
void plant_only(benchmark::State& state, hil::road::RoadType type) {
  hil::road::RoadParams rp;
  rp.type = type;
  const auto road = hil::road::make_road(rp);
  hil::model::PlantParams pp;
  hil::model::QuarterCarPlant plant(pp, *road);
  double simulated = 0.0;
  for (auto _ : state) {
    plant.reset();
    for (int k = 0; k < 7000; ++k) plant.advance(1e-4, 1e-3);
    simulated += 7.0;
    benchmark::DoNotOptimize(plant.state());
  }
  state.counters["rt_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_Paper7s_PlantOnly(benchmark::State& s) { plant_only(s, hil::road::RoadType::paper1); }
void BM_StepRoad7s_PlantOnly(benchmark::State& s) { plant_only(s, hil::road::RoadType::step); }

BENCHMARK(BM_Paper7s_PlantOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepRoad7s_PlantOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper7s_Passive)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper7s_OpenLoopActuator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper7s_FixedCascade)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
