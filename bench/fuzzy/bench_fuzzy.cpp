// bench_fuzzy: cost of one GainTuner update (9, 25, 49 rules) and of the
// type reducers (KM, EKM, EIASC) on the same inputs in the same run.
//
// Tuner: 3 external inputs + all 5 outputs fed back (8 network inputs),
// 5 outputs (λ1..λ5), type 2 unless named type1. Inputs cycle through 64
// pre-drawn random vectors so branch predictors see realistic variety.
//
// Reducers: firing intervals and consequents harvested from a trained-looking
// random network (so N, spreads and switch positions are those the tuner
// really sees), 256 cases per N; each iteration reduces one case (left and
// right endpoint). EKM/EIASC rows carry `speedup_vs_km` = t_KM / t_this,
// measured back to back on the same cases inside the same benchmark run.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "hil/fuzzy/tuner.h"
#include "hil/fuzzy/type_reduction.h"

namespace {

using hil::fuzzy::Reducer;

std::vector<Eigen::VectorXd> random_inputs(Eigen::Index n, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  std::vector<Eigen::VectorXd> xs;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd x(n);
    for (Eigen::Index j = 0; j < n; ++j) x(j) = U(rng);
    xs.push_back(x);
  }
  return xs;
}

void tuner_update(benchmark::State& state, std::size_t rules, Reducer reducer, hil::fuzzy::FuzzyType type) {
  hil::fuzzy::TunerConfig cfg;
  cfg.shape.n_rules = rules;
  cfg.shape.type = type;
  cfg.reducer = reducer;
  hil::fuzzy::GainTuner tuner(cfg);
  const auto xs = random_inputs(3, 64, 7);
  std::size_t i = 0;
  for (auto _ : state) {
    hil::Gains g = tuner.update(xs[i].data());
    benchmark::DoNotOptimize(g);
    i = (i + 1) & 63;
  }
  state.counters["rules"] = static_cast<double>(rules);
}

void tuner_update_and_learn(benchmark::State& state, std::size_t rules) {
  hil::fuzzy::TunerConfig cfg;
  cfg.shape.n_rules = rules;
  cfg.online.enabled = true;
  hil::fuzzy::GainTuner tuner(cfg);
  const auto xs = random_inputs(3, 64, 8);
  const double dJ[5] = {1e-3, -2e-3, 1e-3, 0.0, 5e-4};
  std::size_t i = 0;
  for (auto _ : state) {
    hil::Gains g = tuner.update(xs[i].data());
    benchmark::DoNotOptimize(g);
    auto r = tuner.learn(dJ);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & 63;
  }
}

// One reducer input: sorted y with interval weights.
struct Case {
  std::vector<double> y, wl, wu;
};

std::vector<Case> harvest_cases(std::size_t n_rules) {
  hil::fuzzy::TunerConfig cfg;
  cfg.shape.n_rules = n_rules;
  cfg.init.consequent_jitter = 1.0;  // spread consequents like a trained network
  cfg.init.consequent_half_width = 0.3;
  hil::fuzzy::GainTuner tuner(cfg);
  const hil::fuzzy::Network& net = tuner.network();
  const auto xs = random_inputs(3, 64, 9);
  std::vector<Case> cases;
  const auto m = static_cast<Eigen::Index>(n_rules);
  for (int round = 0; cases.size() < 256; ++round) {
    tuner.update(xs[static_cast<std::size_t>(round) & 63].data());
    for (Eigen::Index k = 0; k < net.n_outputs() && cases.size() < 256; ++k) {
      Case c;
      for (Eigen::Index p = 0; p < m; ++p) {
        const Eigen::Index r = net.left_rule_order(p, k);
        const double sw = net.block(hil::fuzzy::ParamKind::sigma_w)(r, k);
        c.y.push_back(net.block(hil::fuzzy::ParamKind::cw1)(r, k));
        c.wl.push_back(net.lower_firing()(r) * sw);
        c.wu.push_back(net.upper_firing()(r) * sw);
      }
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

double reduce_all(const std::vector<Case>& cases, Reducer r, std::size_t& iterations) {
  double sink = 0.0;
  for (const Case& c : cases) {
    const auto L = hil::fuzzy::reduce_left(r, c.y, c.wl, c.wu);
    const auto R = hil::fuzzy::reduce_right(r, c.y, c.wl, c.wu);
    sink += L.value + R.value;
    iterations += L.iterations + R.iterations;
  }
  return sink;
}

// Seconds per case, best of a few repetitions (robust to a busy shared machine).
double time_per_case(const std::vector<Case>& cases, Reducer r) {
  double best = 1e9;
  std::size_t it = 0;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 40; ++k) benchmark::DoNotOptimize(reduce_all(cases, r, it));
    const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
    best = std::min(best, dt.count() / (40.0 * static_cast<double>(cases.size())));
  }
  return best;
}

void reducer_bench(benchmark::State& state, std::size_t n_rules, Reducer r) {
  const auto cases = harvest_cases(n_rules);
  std::size_t i = 0;
  std::size_t iterations = 0;
  std::size_t calls = 0;
  for (auto _ : state) {
    const Case& c = cases[i];
    const auto L = hil::fuzzy::reduce_left(r, c.y, c.wl, c.wu);
    const auto R = hil::fuzzy::reduce_right(r, c.y, c.wl, c.wu);
    benchmark::DoNotOptimize(L);
    benchmark::DoNotOptimize(R);
    iterations += L.iterations + R.iterations;
    ++calls;
    i = (i + 1) & 255;
  }
  state.counters["iters_per_endpoint"] = static_cast<double>(iterations) / (2.0 * static_cast<double>(calls));
  if (r != Reducer::km) {
    const double t_km = time_per_case(cases, Reducer::km);
    const double t_me = time_per_case(cases, r);
    state.counters["speedup_vs_km"] = t_km / t_me;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using hil::fuzzy::FuzzyType;
  for (std::size_t m : {9u, 25u, 49u}) {
    for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
      const std::string name = "TunerUpdate/" + std::string(hil::fuzzy::to_string(r)) + "/rules:" + std::to_string(m);
      benchmark::RegisterBenchmark(name.c_str(), tuner_update, m, r, FuzzyType::type2)->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("TunerUpdate/type1/rules:" + std::to_string(m)).c_str(), tuner_update, m,
                                 Reducer::eiasc, FuzzyType::type1)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("TunerUpdateAndLearn/eiasc/rules:" + std::to_string(m)).c_str(),
                                 tuner_update_and_learn, m)
        ->Unit(benchmark::kMicrosecond);
  }
  for (std::size_t m : {9u, 25u, 49u})
    for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
      const std::string name = "Reducer/" + std::string(hil::fuzzy::to_string(r)) + "/N:" + std::to_string(m);
      benchmark::RegisterBenchmark(name.c_str(), reducer_bench, m, r)->Unit(benchmark::kNanosecond);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
