// hil tune: seeded Nelder–Mead over the fixed cascade gains of a road class,
// hil::sim::Simulator in-process on parallel threads; writes a gains preset.
//
//   hil tune --config configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true
//              --name best_iso_f --evals 150 --seed 1 --threads 2
//   hil tune --config configs/scenarios/bump.yaml --report --compare paper,recommended,best_bump
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "hil/app/app.h"
#include "hil/config/scenario.h"
#include "hil/control/gains.h"
#include "hil/tune/tune.h"

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double round6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::stod(buf);
}

hil::Gains round_gains(hil::Gains g) {
  for (double* p : {&g.lambda1, &g.lambda2, &g.lambda3, &g.lambda4, &g.lambda5, &g.eps_force, &g.phi_force,
                    &g.eps_valve, &g.phi_valve}) {
    *p = round6(*p);
  }
  return g;
}

hil::Gains preset_gains(const std::string& name, const std::string& scenario_path) {
  if (name == "paper") return hil::control::paper_initial_gains();
  if (name == "recommended") return hil::control::recommended_fixed_gains();
  const std::string dir = std::filesystem::path(scenario_path).parent_path().string();
  std::string file = hil::config::find_gains_preset(name, dir);
  if (file.empty() && std::filesystem::exists(name)) file = name;
  if (file.empty()) throw std::invalid_argument("no gains preset or file '" + name + "'");
  return hil::config::load_gains_file(file, hil::control::recommended_fixed_gains());
}

void print_row(const std::string& label, const hil::tune::RunFigures& f, const hil::tune::RunFigures& p) {
  const auto& s = f.summary;
  if (!f.ok) {
    std::printf("  %-22s FAILED: %s\n", label.c_str(), f.error.c_str());
    return;
  }
  std::printf("  %-22s %7.3f %6.0f%% %7.3f %6.0f%% %7.1f %7.1f %7.0f %7.3f %6.1f%% %6.1f%% %6.3f %6.1f%%\n", label.c_str(),
              s.rms_body_accel_mps2, 100.0 * s.rms_body_accel_mps2 / p.summary.rms_body_accel_mps2,
              s.rms_wk_body_accel_mps2, 100.0 * s.rms_wk_body_accel_mps2 / p.summary.rms_wk_body_accel_mps2,
              100.0 * s.peak_z_s_m, 100.0 * s.max_susp_travel_m, s.peak_f_a_n, s.time_at_force_limit_s.value_or(0.0),
              100.0 * f.frac_isv_limited, 100.0 * f.frac_fd_saturated, f.rms_susp_vel_mps, 100.0 * f.frac_over_flow);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil tune: seeded Nelder-Mead over the fixed cascade gains (log-space), in-process simulator"};
  std::vector<std::string> configs, overrides;
  std::string name = "best", out, start = "recommended", fields_text, compare = "paper,recommended";
  std::uint64_t seed = 1;
  int evals = 120, restarts = 0, threads = 2;
  double duration = 0.0, step = 0.5;
  bool report = false;
  hil::tune::CostWeights w;
  std::string log_level = "warn";
  cli.add_option("--config,-c", configs, "scenario YAML(s): the road class; the cost is their mean")->required();
  cli.add_option("--set", overrides, "override a key in every scenario (repeatable)");
  cli.add_option("--name", name, "preset name (file configs/gains/<name>.yaml)");
  cli.add_option("--out,-o", out, "preset file (default configs/gains/<name>.yaml)");
  cli.add_option("--start", start, "starting gains: paper | recommended | a preset name or file");
  cli.add_option("--fields", fields_text, "comma list of tuned fields (default all nine)");
  cli.add_option("--seed", seed, "optimiser seed (simplex jitter, restarts)");
  cli.add_option("--evals", evals, "evaluation budget (gain sets)");
  cli.add_option("--restarts", restarts, "random restarts around the best point");
  cli.add_option("--step", step, "initial simplex edge in ln(gain)");
  cli.add_option("--threads,-j", threads, "parallel simulator threads");
  cli.add_option("--duration", duration, "override every scenario's duration [s] while tuning (0 = as given)");
  cli.add_option("--w-limit", w.limit, "weight on the fraction of time at the force limit");
  cli.add_option("--w-travel", w.travel, "weight on travel beyond --travel-max");
  cli.add_option("--travel-max", w.travel_max_m, "suspension travel allowed without penalty [m]");
  cli.add_option("--zs-max", w.zs_max_m, "peak |z_s| allowed without penalty [m]");
  cli.add_flag("--report", report, "no tuning: print passive, the --compare presets and the ideal-actuator bound");
  cli.add_option("--compare", compare, "presets for --report (comma list)");
  cli.add_option("--log-level", log_level, hil::app::kLogLevels);
  CLI11_PARSE(cli, argc, argv);

  try {
    hil::app::setup_logging("tune", log_level);
    hil::app::install_stop_handlers();
    std::vector<hil::config::Scenario> scenarios, passive_sc;
    std::vector<std::string> sets = overrides;
    if (duration > 0) sets.push_back("duration=" + std::to_string(duration));
    for (const auto& c : configs) {
      auto sc = hil::config::load_scenario(c, sets);
      sc.controller.mode = hil::config::ControllerMode::fixed;
      sc.plant.actuator_active = true;
      auto p = hil::config::load_scenario(c, sets);
      p.controller.mode = hil::config::ControllerMode::passive;
      p.plant.actuator_active = false;
      scenarios.push_back(sc);
      passive_sc.push_back(p);
    }
    std::vector<hil::tune::RunFigures> passive;
    for (const auto& p : passive_sc) passive.push_back(hil::tune::run_figures(p));

    if (report) {
      std::printf("valve flow limit at full stroke: %.3f m/s piston speed\n",
                  hil::tune::valve_flow_speed_limit(scenarios[0].plant.actuator));
      for (std::size_t i = 0; i < scenarios.size(); ++i) {
        std::printf("%s (%s)\n  %-22s %7s %7s %7s %7s %7s %7s %7s %7s %7s %7s %6s %7s\n", configs[i].c_str(),
                    scenarios[i].description.c_str(), "run", "rms_a", "/pas", "Wk", "/pas", "zs_cm", "trav_cm", "peakFa",
                    "t_lim_s", "isv_cl", "fd_sat", "v_rms", ">vflow");
        print_row("passive", passive[i], passive[i]);
        for (const auto& pr : split(compare)) {
          auto sc = scenarios[i];
          sc.controller.gains = preset_gains(pr, configs[i]);
          print_row(pr, hil::tune::run_figures(sc), passive[i]);
          print_row("ideal " + pr, hil::tune::ideal_actuator_figures(sc), passive[i]);
        }
      }
      return 0;
    }

    const std::vector<std::string> fields = fields_text.empty() ? hil::tune::all_gain_names() : split(fields_text);
    const hil::Gains base = preset_gains(start, configs[0]);
    hil::tune::NelderMeadOptions o;
    o.seed = seed;
    o.max_evaluations = evals;
    o.restarts = restarts;
    o.initial_step = step;
    // Box in ln(gain): four decades either side of the start keeps the sims sane.
    const hil::tune::Point x0 = hil::tune::to_point(base, fields);
    for (double v : x0) {
      o.lower.push_back(v - 4.0 * std::log(10.0));
      o.upper.push_back(v + 4.0 * std::log(10.0));
    }
    int batch_no = 0;
    const hil::tune::BatchCost cost = [&](const std::vector<hil::tune::Point>& pts) {
      if (hil::app::stop_requested()) return std::vector<double>(pts.size(), w.failure_cost);
      auto c = hil::tune::batch_cost(pts, fields, base, scenarios, passive, w, threads);
      ++batch_no;
      double best = c.empty() ? 0.0 : *std::min_element(c.begin(), c.end());
      spdlog::info("batch {} ({} points): best {:.4f}", batch_no, pts.size(), best);
      return c;
    };
    const double j0 = cost({x0})[0];
    const auto res = hil::tune::nelder_mead(cost, x0, o);
    const hil::Gains best = round_gains(hil::tune::from_point(res.x, fields, base));
    std::fprintf(stderr, "start cost %.4f, best %.4f after %d evaluations\n", j0, res.f, res.evaluations);

    // Final figures on the FULL scenarios (no --duration), with the rounded gains.
    std::ostringstream mb, cmd, desc;
    std::vector<std::string> tuned_on;
    for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];
    desc << "fixed cascade gains tuned by hil tune (seed " << seed << ", " << res.evaluations
         << " evaluations, cost " << res.f << ")";
    mb.precision(5);
    for (std::size_t i = 0; i < configs.size(); ++i) {
      std::string label = configs[i];
      for (const auto& s : overrides) label += " --set " + s;
      tuned_on.push_back(label);
      auto sc = hil::config::load_scenario(configs[i], overrides);
      sc.controller.mode = hil::config::ControllerMode::fixed;
      sc.plant.actuator_active = true;
      sc.controller.gains = best;
      auto p = hil::config::load_scenario(configs[i], overrides);
      p.controller.mode = hil::config::ControllerMode::passive;
      p.plant.actuator_active = false;
      const auto fp = hil::tune::run_figures(p), fb = hil::tune::run_figures(sc);
      mb << "  - scenario: \"" << label << "\"\n"
         << "    passive_rms_body_accel_mps2: " << fp.summary.rms_body_accel_mps2 << "\n"
         << "    passive_rms_wk_body_accel_mps2: " << fp.summary.rms_wk_body_accel_mps2 << "\n"
         << "    rms_body_accel_mps2: " << fb.summary.rms_body_accel_mps2 << "\n"
         << "    rms_wk_body_accel_mps2: " << fb.summary.rms_wk_body_accel_mps2 << "\n"
         << "    peak_z_s_m: " << fb.summary.peak_z_s_m << "\n"
         << "    max_susp_travel_m: " << fb.summary.max_susp_travel_m << "\n"
         << "    peak_f_a_n: " << fb.summary.peak_f_a_n << "\n"
         << "    time_at_force_limit_s: " << fb.summary.time_at_force_limit_s.value_or(0.0) << "\n"
         << "    fraction_i_sv_clipped: " << fb.frac_isv_limited << "\n";
      std::printf("%s: passive %.4f (Wk %.4f) -> best %.4f (Wk %.4f)\n", label.c_str(),
                  fp.summary.rms_body_accel_mps2, fp.summary.rms_wk_body_accel_mps2, fb.summary.rms_body_accel_mps2,
                  fb.summary.rms_wk_body_accel_mps2);
    }
    if (out.empty()) out = "configs/gains/" + name + ".yaml";
    if (!std::filesystem::path(out).parent_path().empty()) {
      std::filesystem::create_directories(std::filesystem::path(out).parent_path());
    }
    std::ofstream f(out);
    if (!f) throw std::runtime_error("cannot write " + out);
    f << hil::tune::gains_yaml(name, desc.str(), tuned_on, cmd.str(), best, mb.str());
    std::printf("wrote %s\n", out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hil tune: error:\n" << e.what() << "\n";
    return 2;
  }
}
