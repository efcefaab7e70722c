#include "train.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <random>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hil/control/gains.h"
#include "hil/fuzzy/training.h"
#include "hil/model/plant_params.h"
#include "hil/sim/simulator.h"

namespace hil::train {
namespace {

Condition bump(std::string name, double h) {
  Condition c;
  c.name = std::move(name);
  c.road_type = "bump";
  c.height_m = h;
  return c;
}
Condition sine(std::string name, double a, double f) {
  Condition c;
  c.name = std::move(name);
  c.road_type = "sine";
  c.amplitude_m = a;
  c.frequency_hz = f;
  return c;
}
Condition iso(std::string name, std::string cls, double v, std::uint64_t seed, double dur) {
  Condition c;
  c.name = std::move(name);
  c.road_type = "iso8608";
  c.iso_class = std::move(cls);
  c.speed_kmh = v;
  c.seed = seed;
  c.duration_s = dur;
  return c;
}
Condition step(std::string name, double h) {
  Condition c;
  c.name = std::move(name);
  c.road_type = "step";
  c.height_m = h;
  return c;
}
Condition with_plant(Condition c, double m_s, double k_s, double tau) {
  c.m_s = m_s;
  c.k_s = k_s;
  c.tau = tau;
  return c;
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

std::vector<Condition> training_conditions() {
  // Seeds 11.. for the ISO roads: the evaluation uses seed 1 (other realisations).
  return {
      bump("bump5", 0.05),
      with_plant(bump("bump8_ms1.1_tau0.8", 0.08), 1.1, 1.0, 0.8),
      with_plant(bump("bump3_ks0.9", 0.03), 1.0, 0.9, 1.0),
      sine("sine2cm_1.5Hz", 0.02, 1.5),
      with_plant(sine("sine1cm_4Hz_ms0.9", 0.01, 4.0), 0.9, 1.0, 1.0),
      iso("isoB_72", "B", 72.0, 11, 4.0),
      iso("isoC_36", "C", 36.0, 12, 4.0),
      with_plant(iso("isoC_90_ks1.1", "C", 90.0, 13, 4.0), 1.0, 1.1, 1.0),
      with_plant(iso("isoD_36_tau1.3", "D", 36.0, 14, 4.0), 1.0, 1.0, 1.3),
      with_plant(step("step5_filtered_ms1.1", 0.05), 1.1, 1.0, 1.0),
      with_plant(step("step3_filtered_ks0.9", 0.03), 1.0, 0.9, 1.2),
  };
}

std::vector<EvalCase> evaluation_cases() {
  Condition b = bump("bump", 0.05);
  b.duration_s = 5.0;
  b.start_s = 1.0;
  Condition c72 = iso("iso_C_72", "C", 72.0, 1, 10.0);
  Condition p1;
  p1.name = "paper_road1_printed";
  p1.road_type = "paper1";
  p1.duration_s = 7.0;
  p1.filter = false;
  Condition p1f = p1;
  p1f.name = "paper_road1_filtered";
  p1f.filter = true;
  Condition p2 = step("paper_road2_step_filtered", 0.10);
  p2.start_s = 1.0;
  p2.duration_s = 5.0;
  return {
      {b, false},
      {c72, false},
      {p1, false},
      {p1f, false},
      {p2, false},
      {with_plant(b, 1.25, 1.0, 1.0), true},
      {with_plant(b, 0.75, 1.0, 1.0), true},
      {with_plant(c72, 1.25, 1.0, 1.0), true},
      {with_plant(c72, 0.75, 1.0, 1.0), true},
      {with_plant(c72, 1.0, 1.2, 1.0), true},
      {with_plant(c72, 1.0, 0.8, 1.0), true},
      {iso("iso_D_72", "D", 72.0, 1, 10.0), true},
      {iso("iso_C_54", "C", 54.0, 1, 10.0), true},
  };
}

config::Scenario make_scenario(const Condition& c, const Controller& ctl) {
  const model::VehicleParams v0;
  const model::ActuatorParams a0;
  YAML::Node root;
  std::string name = c.name;
  if (c.m_s != 1.0) name += "_ms" + num(c.m_s);
  if (c.k_s != 1.0) name += "_ks" + num(c.k_s);
  if (c.tau != 1.0) name += "_tau" + num(c.tau);
  root["name"] = name;
  root["duration"] = c.duration_s;
  root["sim"]["progress_interval_s"] = 0.0;
  YAML::Node r = root["road"];
  r["type"] = c.road_type;
  if (c.road_type == "bump") {
    r["height_m"] = c.height_m;
    r["length_s"] = c.length_s;
    r["start_s"] = c.start_s;
  } else if (c.road_type == "step") {
    r["height_m"] = c.height_m;
    r["start_s"] = c.start_s;
  } else if (c.road_type == "sine") {
    r["amplitude_m"] = c.amplitude_m;
    r["frequency_hz"] = c.frequency_hz;
    r["start_s"] = c.start_s;
  } else if (c.road_type == "iso8608") {
    r["iso_class"] = c.iso_class;
    r["speed_kmh"] = c.speed_kmh;
    r["seed"] = c.seed;
    r["duration_s"] = c.duration_s;
  }
  r["filter"]["enabled"] = c.filter;
  root["vehicle"]["m_s"] = v0.m_s_kg * c.m_s;
  root["vehicle"]["k_s"] = v0.k_s_npm * c.k_s;
  root["actuator"]["tau"] = a0.tau_s * c.tau;
  YAML::Node k = root["controller"];
  k["mode"] = config::to_string(ctl.mode);
  k["gains_preset"] = ctl.mode == config::ControllerMode::fixed ? ctl.preset : std::string("recommended");
  if (ctl.custom_gains) {
    for (std::size_t i = 0; i < fuzzy::kLambdaCount; ++i)
      k["gains"][fuzzy::gain_name(i)] = fuzzy::gain_value(ctl.gains, i);
  }
  // The controller keeps the nominal model: the plant perturbation is unknown to it.
  k["model_error"]["m_s"] = 1.0 / c.m_s;
  k["model_error"]["k_s"] = 1.0 / c.k_s;
  k["model_error"]["tau"] = 1.0 / c.tau;
  if (ctl.mode == config::ControllerMode::type1 || ctl.mode == config::ControllerMode::type2) {
    k["tuner"]["weights"] = ctl.weights;
    k["tuner"]["online"] = ctl.online;
    k["tuner"]["learning_rate"] = ctl.learning_rate;
    k["tuner"]["max_step"] = ctl.max_step;
  }
  return config::parse_scenario(root, "train/" + name, "");
}

double cost(const metrics::RideSummary& m, double rms_z_s) {
  const double limit = m.time_at_force_limit_s.value_or(0.0);
  const double frac = m.duration_s > 0 ? limit / m.duration_s : 0.0;
  return m.rms_wk_body_accel_mps2 + 20.0 * rms_z_s + 50.0 * std::max(0.0, m.max_susp_travel_m - 0.08) +
         2.0 * frac;
}

RunFigures run(const config::Scenario& sc, const RowCallback& rows) {
  sim::Simulator sim(sc);
  double sz = 0, sv = 0, sa = 0;
  std::size_t n = 0;
  const auto res = sim.run([&](const run::RunRow& row) {
    sz += row.z_s_m * row.z_s_m;
    sv += row.dz_s_mps * row.dz_s_mps;
    sa += row.ddz_s_mps2 * row.ddz_s_mps2;
    ++n;
    if (rows) rows(row);
  });
  RunFigures f;
  const double dn = n > 0 ? static_cast<double>(n) : 1.0;
  f.rms_z_s = std::sqrt(sz / dn);
  f.rms_dz_s = std::sqrt(sv / dn);
  f.rms_ddz_s = std::sqrt(sa / dn);
  f.rms_wk = res.metrics.rms_wk_body_accel_mps2;
  f.max_travel = res.metrics.max_susp_travel_m;
  f.limit_fraction = res.metrics.duration_s > 0
                         ? res.metrics.time_at_force_limit_s.value_or(0.0) / res.metrics.duration_s
                         : 0.0;
  f.cost = cost(res.metrics, f.rms_z_s);
  if (!std::isfinite(f.cost)) f.cost = 1e9;
  f.rejected_gains = res.rejected_gains;
  return f;
}

fuzzy::GainRanges tuner_ranges() {
  fuzzy::GainRanges r;
  // λ1..λ3 bracket the recommended (25, 10, 1) by a decade and more each way.
  r.range[0] = {0.5, 500.0, fuzzy::GainScale::log};
  r.range[1] = {0.2, 200.0, fuzzy::GainScale::log};
  r.range[2] = {0.02, 20.0, fuzzy::GainScale::log};
  r.range[3] = {0.05, 20.0, fuzzy::GainScale::log};
  r.range[4] = {0.5, 200.0, fuzzy::GainScale::log};
  return r;
}

Gains tuner_base_gains() { return control::recommended_fixed_gains(); }

SearchResult search_gains(const Condition& c, const fuzzy::GainRanges& ranges, int levels) {
  Controller ctl;
  ctl.custom_gains = true;
  ctl.gains = tuner_base_gains();
  SearchResult out;
  auto eval = [&](const Gains& g) {
    Controller k = ctl;
    k.gains = g;
    ++out.evaluations;
    return run(make_scenario(c, k)).cost;
  };
  Gains best = ctl.gains;
  double best_cost = eval(best);
  out.start_cost = best_cost;
  double factor = 2.0;
  for (int level = 0; level < levels; ++level, factor = std::sqrt(factor)) {
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& rg = ranges.range[i];
      for (const double dir : {factor, 1.0 / factor}) {
        bool moved = false;
        for (int rep = 0; rep < 4; ++rep) {
          Gains trial = best;
          const double v = fuzzy::gain_value(best, i) * dir;
          if (v <= rg.lo || v >= rg.hi) break;
          fuzzy::set_gain_value(trial, i, v);
          const double j = eval(trial);
          if (j < best_cost) {
            best = trial;
            best_cost = j;
            moved = true;
          } else {
            break;
          }
        }
        if (moved) break;  // no need to try the other direction
      }
    }
  }
  out.gains = best;
  out.cost = best_cost;
  return out;
}

fuzzy::Dataset build_dataset(const std::vector<Condition>& conds, const std::vector<Gains>& targets,
                             const fuzzy::GainRanges& ranges, int sample_every, double recurrent_noise,
                             std::uint64_t seed) {
  if (conds.size() != targets.size()) throw std::invalid_argument("build_dataset: size mismatch");
  constexpr std::size_t K = fuzzy::kLambdaCount;
  std::vector<std::array<double, 3>> ext;
  std::vector<std::array<double, K>> tgt;
  for (std::size_t c = 0; c < conds.size(); ++c) {
    Controller ctl;
    ctl.custom_gains = true;
    ctl.gains = targets[c];
    std::array<double, K> y{};
    for (std::size_t k = 0; k < K; ++k) y[k] = fuzzy::gain_to_output(ranges.range[k], fuzzy::gain_value(targets[c], k));
    std::size_t i = 0;
    run(make_scenario(conds[c], ctl), [&](const run::RunRow& row) {
      if (i++ % static_cast<std::size_t>(sample_every) != 0) return;
      ext.push_back({row.s, row.f_a_n - row.f_d_n, row.ddz_s_mps2});
      tgt.push_back(y);
    });
  }
  const auto S = static_cast<Eigen::Index>(ext.size());
  fuzzy::Dataset d;
  d.inputs.resize(3 + static_cast<Eigen::Index>(K), S);
  d.targets.resize(static_cast<Eigen::Index>(K), S);
  std::mt19937_64 rng(seed);
  auto gauss = [&]() {  // Box–Muller on the portable uniform01
    const double u1 = std::max(fuzzy::uniform01(rng), 1e-300);
    const double u2 = fuzzy::uniform01(rng);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.141592653589793 * u2);
  };
  for (Eigen::Index s = 0; s < S; ++s) {
    const auto su = static_cast<std::size_t>(s);
    for (Eigen::Index j = 0; j < 3; ++j) d.inputs(j, s) = ext[su][static_cast<std::size_t>(j)];
    for (std::size_t k = 0; k < K; ++k) {
      d.targets(static_cast<Eigen::Index>(k), s) = tgt[su][k];
      d.inputs(3 + static_cast<Eigen::Index>(k), s) = tgt[su][k] + recurrent_noise * gauss();
    }
  }
  return d;
}

fuzzy::GainTuner train_network(const fuzzy::Dataset& data, fuzzy::FuzzyType type, const NetOptions& opt,
                               std::vector<double>* loss) {
  fuzzy::TunerConfig cfg;
  cfg.shape = fuzzy::NetworkShape{3, 5, opt.rules, {0, 1, 2, 3, 4}, type};
  const Eigen::Index n = data.inputs.rows();
  cfg.normalisation.offset = data.inputs.rowwise().mean();
  cfg.normalisation.scale.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double var = (data.inputs.row(j).array() - cfg.normalisation.offset(j)).square().mean();
    cfg.normalisation.scale(j) = std::max(2.0 * std::sqrt(var), 1e-6);
  }
  cfg.gain_ranges = tuner_ranges();
  cfg.base_gains = tuner_base_gains();
  cfg.init.seed = opt.seed;
  fuzzy::GainTuner tuner(cfg);
  fuzzy::OfflineOptions o;
  o.epochs = opt.epochs;
  o.batch_size = opt.batch;
  o.learning_rate = opt.learning_rate;
  o.seed = opt.seed;
  auto hist = fuzzy::train_offline(tuner.network(), data, o);
  tuner.reset();
  if (loss) *loss = std::move(hist);
  return tuner;
}

}  // namespace hil::train
