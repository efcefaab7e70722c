// hil plot: PNG figures from run CSVs, like the paper's figures 6-15 (road,
// body displacement, velocity, acceleration, control signal), several runs
// overlaid with a legend.
//
//   hil plot passive.csv fixed.csv --label passive --label "fixed DSMC" --out figs/
//   hil plot run.csv --out figs/ --signals z_s,ddz_s --tmin 1 --tmax 3
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "figures.h"
#include "hil/app/app.h"

namespace {

/// "800x500" -> {800, 500}.
std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t n1 = 0;
    std::size_t n2 = 0;
    const int w = std::stoi(text.substr(0, x), &n1);
    const int h = std::stoi(text.substr(x + 1), &n2);
    if (n1 != x || n2 != text.size() - x - 1) throw std::invalid_argument("trailing");
    return {w, h};
  } catch (const std::exception&) {
    throw std::invalid_argument("--size " + text + ": expected WIDTHxHEIGHT in pixels, e.g. 800x500");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil plot: PNG figures from run CSVs (hil sim --out, hil launch --out, hil bag export), like the "
               "paper's figures 6-15; several runs are overlaid with a legend"};
  std::vector<std::string> files;
  std::vector<std::string> labels;
  std::vector<std::string> signals;
  std::string out_dir;
  std::string prefix;
  std::string title;
  std::string size = "800x500";
  std::string terminal = "auto";
  std::string gnuplot = "gnuplot";
  std::string log_level = "info";
  double t_min = 0.0;
  double t_max = 0.0;
  cli.add_option("runs", files, "run CSV file(s), overlaid in this order")->required();
  cli.add_option("--label,-l", labels, "legend label per run, in order (default: the file's stem)");
  cli.add_option("--out,-o", out_dir, "directory for the PNG files (created if missing)")->required();
  auto* tmin_opt = cli.add_option("--tmin", t_min, "start of the time window [s]");
  auto* tmax_opt = cli.add_option("--tmax", t_max, "end of the time window [s]");
  cli.add_option("--signals,-s", signals,
                 "figures to write, comma-separated or repeated (default: all standard ones):\n" +
                     hil::plot::signals_help())
      ->delimiter(',');
  cli.add_option("--prefix", prefix, "file name prefix: <out>/<prefix><signal>.png");
  cli.add_option("--title", title, "text put before every figure title, e.g. the scenario name");
  cli.add_option("--size", size, "figure size WIDTHxHEIGHT in pixels")->capture_default_str();
  cli.add_option("--terminal", terminal, "gnuplot terminal: auto (pngcairo if available, else png) | pngcairo | png")
      ->capture_default_str();
  cli.add_option("--gnuplot", gnuplot, "gnuplot program (looked up in PATH)")->capture_default_str();
  cli.add_option("--log-level", log_level, hil::app::kLogLevels);
  cli.footer("Output: one PNG per signal, <out>/<prefix><signal>.png. Exit status 0 on success, 2 on any error.");
  CLI11_PARSE(cli, argc, argv);

  try {
    hil::app::setup_logging("plot", log_level);
    if (!labels.empty() && labels.size() != files.size()) {
      throw std::invalid_argument(std::to_string(files.size()) + " run(s) but " + std::to_string(labels.size()) +
                                  " --label(s): give one label per run or none");
    }
    std::vector<hil::plot::Run> runs;
    std::string missing;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::string label = labels.empty() ? std::filesystem::path(files[i]).stem().string() : labels[i];
      try {
        runs.push_back(hil::plot::load_run(files[i], label));
      } catch (const std::invalid_argument& e) {
        missing += e.what() + std::string("\n");
      }
    }
    if (!missing.empty()) throw std::invalid_argument(missing);

    hil::plot::PlotOptions o;
    o.out_dir = out_dir;
    o.prefix = prefix;
    o.title = title;
    o.signals = signals;
    if (*tmin_opt) o.t_min_s = t_min;
    if (*tmax_opt) o.t_max_s = t_max;
    std::tie(o.width_px, o.height_px) = parse_size(size);
    o.terminal = terminal;
    o.gnuplot = gnuplot;
    for (const auto& path : hil::plot::write_figures(runs, o)) spdlog::info("wrote {}", path);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hil plot: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
}
