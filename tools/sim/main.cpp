// hil sim: run scenarios in one process (no DDS) — the golden reference for
// rig runs and the fast path for sweeps.
//
//   hil sim --config configs/scenarios/paper_road1.yaml --out run.csv --metrics m.json
//   hil sim --config a.yaml --config b.yaml --sweep controller.mode=passive,fixed --out-dir out/
//
// A run that diverges (a non-finite plant state: the step, time and state
// component are logged as an error) stops there with its CSV rows and
// metrics so far ("outcome": "diverged" in the metrics); the other runs
// still run. SIGINT/SIGTERM stop the current run before its next control
// step: its CSV is closed with every row complete, its metrics say
// "outcome": "interrupted", and no further run starts.
// Exit codes: 0 every run completed; 1 a run diverged; 2 configuration or
// command-line error; 128 + N stopped by signal N (130 Ctrl-C, 143 SIGTERM),
// as hil launch.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <filesystem>
#include <iostream>

#include "hil/app/app.h"
#include "hil/config/scenario.h"
#include "hil/run/report.h"
#include "hil/run/run_csv.h"
#include "hil/sim/simulator.h"

namespace {

struct Sweep {
  std::string key;
  std::vector<std::string> values;
};

Sweep parse_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size()) {
    throw std::invalid_argument("--sweep " + text + ": expected key=v1,v2,...");
  }
  Sweep s{text.substr(0, eq), {}};
  std::string cur;
  for (char c : text.substr(eq + 1)) {
    if (c == ',') {
      s.values.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  s.values.push_back(cur);
  return s;
}

std::string sanitize(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil sim: run scenarios in one process (no DDS): the golden reference and the fast path for sweeps"};
  cli.footer(
      "Exit codes: 0 completed; 1 a run diverged (non-finite plant state; CSV and metrics up to it); 2 configuration "
      "or command-line error; 128+N stopped by signal N (130: Ctrl-C, 143: SIGTERM; CSV and metrics up to the stop).");
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
  std::vector<std::string> sweeps;
  std::string out_csv;
  std::string out_dir;
  std::string metrics_path;
  std::string log_level = "info";
  cli.add_option("--config,-c", configs, "scenario YAML file(s); several run one after another")->required();
  cli.add_option("--set", overrides, "override a key: --set controller.mode=fixed (repeatable)");
  cli.add_option("--sweep", sweeps,
                 "run once per value: --sweep controller.mode=passive,fixed (repeatable: the cross product)");
  cli.add_option("--out,-o", out_csv, "run CSV (one run only)");
  cli.add_option("--out-dir", out_dir, "directory for one run CSV per run (sweeps)");
  cli.add_option("--metrics,-m", metrics_path, "metrics JSON (an object for one run, an array for several)");
  cli.add_option("--log-level", log_level, hil::app::kLogLevels);
  CLI11_PARSE(cli, argc, argv);

  try {
    hil::app::setup_logging("sim", log_level);
    hil::app::install_stop_handlers();

    // The run list: every config × the cross product of sweeps.
    struct Run {
      std::string config;
      std::vector<std::string> sets;
      std::string label;
    };
    std::vector<Run> runs;
    for (const auto& c : configs) runs.push_back({c, overrides, ""});
    for (const auto& text : sweeps) {
      const Sweep sw = parse_sweep(text);
      std::vector<Run> next;
      for (const auto& r : runs) {
        for (const auto& v : sw.values) {
          Run n = r;
          n.sets.push_back(sw.key + "=" + v);
          n.label += (n.label.empty() ? "" : ",") + sw.key.substr(sw.key.rfind('.') + 1) + "=" + v;
          next.push_back(n);
        }
      }
      runs = std::move(next);
    }
    if (runs.size() > 1 && !out_csv.empty()) {
      throw std::invalid_argument("--out takes one run; " + std::to_string(runs.size()) +
                                  " runs were asked for: use --out-dir");
    }
    // Load every scenario first: a typo in the last one must not cost the first runs.
    std::vector<hil::config::Scenario> scenarios;
    for (const auto& r : runs) scenarios.push_back(hil::config::load_scenario(r.config, r.sets));
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);

    std::vector<hil::run::LabelledSummary> summaries;
    nlohmann::json all = nlohmann::json::array();
    bool diverged = false;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (hil::app::stop_requested()) break;
      const auto& sc = scenarios[i];
      const std::string label = runs[i].label.empty() ? sc.name : sc.name + " " + runs[i].label;
      spdlog::info("run {}/{}: {} ({} s at {} Hz, controller {})", i + 1, runs.size(), label, sc.sim.duration_s,
                   sc.sim.rate_hz, hil::config::to_string(sc.controller.mode));
      spdlog::info("  {}", hil::run::describe_valve(sc.plant));
      std::string csv_path = out_csv;
      if (!out_dir.empty()) csv_path = (std::filesystem::path(out_dir) / (sanitize(label) + ".csv")).string();
      std::unique_ptr<hil::run::RunCsvWriter> csv;
      if (!csv_path.empty()) csv = std::make_unique<hil::run::RunCsvWriter>(csv_path);
      hil::sim::Simulator sim(sc);
      const auto result = sim.run(
          [&](const hil::run::RunRow& row) {
            if (csv) csv->write(row);
          },
          [](double t, double fraction) { spdlog::info("  t = {:.2f} s ({:.0f} %)", t, 100.0 * fraction); },
          &hil::app::stop_requested);
      if (csv) {
        csv->close();
        spdlog::info("  wrote {} ({} rows)", csv_path, result.steps);
      }
      if (result.outcome == hil::sim::SimOutcome::diverged) {
        diverged = true;
        spdlog::error("  {}: {}", label, result.error);
      } else if (result.outcome == hil::sim::SimOutcome::interrupted) {
        spdlog::warn("  {}: interrupted by signal {} after {} of {} steps", label, hil::app::stop_signal(),
                     result.steps, result.steps_expected);
      }
      spdlog::info("  {} steps in {:.3f} s wall ({:.0f}x real time); {} frames rejected, {} gain sets rejected",
                   result.steps, result.wall_time_s, result.real_time_factor(), result.rejected_frames,
                   result.rejected_gains);
      hil::run::LabelledSummary ls{label, result.metrics};
      summaries.push_back(ls);
      auto j = hil::run::metrics_json(ls);
      j["scenario"] = sc.source;
      j["controller_mode"] = hil::config::to_string(sc.controller.mode);
      j["steps"] = result.steps;
      j["steps_expected"] = result.steps_expected;
      j["outcome"] = hil::sim::to_string(result.outcome);
      if (!result.error.empty()) j["error"] = result.error;
      j["real_time_factor"] = result.real_time_factor();
      j["valve"] = hil::run::valve_json(sc.plant);
      if (!csv_path.empty()) j["csv"] = csv_path;
      all.push_back(j);
    }
    std::cout << hil::run::format_metrics_table(summaries);
    if (!metrics_path.empty()) {
      hil::run::write_json_file(metrics_path, all.size() == 1 ? all[0] : all);
      spdlog::info("wrote {}", metrics_path);
    }
    if (hil::app::stop_requested()) return 128 + (hil::app::stop_signal() != 0 ? hil::app::stop_signal() : SIGINT);
    return diverged ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "hil sim: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
}
