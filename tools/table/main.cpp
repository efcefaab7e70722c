// hil table: metrics JSON files (hil sim / hil launch --metrics) side by side,
// each metric with its ratio to the reference run (the last file by default).
//
//   hil table out/active_metrics.json out/passive_metrics.json
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

struct Run {
  std::string label;
  nlohmann::json metrics;  ///< {name: {value, unit}}
};

Run load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  if (j.is_array()) {
    if (j.size() != 1) throw std::runtime_error(path + ": holds " + std::to_string(j.size()) + " runs; give one run per file");
    j = j[0];
  }
  if (!j.contains("metrics") || !j["metrics"].is_object()) throw std::runtime_error(path + ": no `metrics` object");
  return {j.value("label", path), j["metrics"]};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil table: metrics JSON files side by side, with each metric's ratio to a reference run"};
  std::vector<std::string> files;
  std::vector<std::string> labels;
  int reference = -1;
  cli.add_option("files", files, "metrics JSON files (one run each)")->required()->check(CLI::ExistingFile);
  cli.add_option("--label", labels, "column labels, in file order (default: each run's label)");
  cli.add_option("--reference", reference, "1-based index of the run the ratios are taken to (default: the last)");
  CLI11_PARSE(cli, argc, argv);
  try {
    std::vector<Run> runs;
    for (const auto& f : files) runs.push_back(load(f));
    for (std::size_t i = 0; i < labels.size() && i < runs.size(); ++i) runs[i].label = labels[i];
    const std::size_t ref = reference < 0 ? runs.size() - 1 : static_cast<std::size_t>(reference - 1);
    if (ref >= runs.size()) throw std::runtime_error("--reference " + std::to_string(reference) + ": no such run");
    std::size_t col = 12;
    for (const auto& r : runs) col = std::max(col, r.label.size() + 2);
    std::printf("%-34s", "metric");
    for (const auto& r : runs) std::printf("%*s", static_cast<int>(col), r.label.c_str());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i != ref) std::printf("%*s", static_cast<int>(col), ("/ " + runs[ref].label).c_str());
    }
    std::printf("\n");
    // The ride figures first, in the order a reader looks for them; then the rest.
    std::vector<std::string> names;
    for (const char* first : {"rms_body_accel_mps2", "rms_wk_body_accel_mps2", "peak_body_accel_mps2", "rms_z_s_m",
                              "peak_z_s_m", "max_susp_travel_m", "peak_tyre_load_ratio", "peak_f_a_n",
                              "time_at_force_limit_s"}) {
      if (runs[ref].metrics.contains(first)) names.emplace_back(first);
    }
    for (const auto& [name, entry] : runs[ref].metrics.items()) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    for (const auto& name : names) {
      const nlohmann::json& entry = runs[ref].metrics[name];
      const std::string unit = entry.value("unit", "");
      std::printf("%-34s", (name + " [" + unit + "]").c_str());
      std::vector<double> v;
      for (const auto& r : runs) {
        const double x = r.metrics.contains(name) ? r.metrics[name].value("value", std::nan("")) : std::nan("");
        v.push_back(x);
        std::printf("%*.4g", static_cast<int>(col), x);
      }
      const double base = v[ref];
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i == ref) continue;
        if (std::isfinite(v[i]) && std::isfinite(base) && base != 0.0) {
          std::printf("%*.3f", static_cast<int>(col), v[i] / base);
        } else {
          std::printf("%*s", static_cast<int>(col), "-");
        }
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil table: %s\n", e.what());
    return 1;
  }
  return 0;
}
