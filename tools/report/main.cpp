// hil report: run the results matrix (configs/report/results.yaml) in
// process with hil::sim::Simulator and write docs/results.md; --check proves
// the page is current.
//
//   hil report                                  # regenerate docs/results.md and docs/figures/
//   hil report --check                          # exit 1 if any number on the page is stale
//   hil report --matrix m.yaml --out /tmp/r.md --set duration=0.5 --no-figures
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <cmath>
#include <thread>

#include "figures.h"
#include "sweep_figure.h"
#include "hil/app/app.h"
#include "hil/config/scenario.h"
#include "hil/sim/simulator.h"
#include "matrix.h"
#include "page.h"
#include "process.h"

namespace {

namespace fs = std::filesystem;
using hil::report::Matrix;

/// One simulation: a scenario file plus overrides. Cells of the matrix that
/// ask for the same run share one case.
struct Case {
  std::string label;  ///< "<table> / <road> / <column>" of its first use
  std::string path;
  std::vector<std::string> overrides;
  bool keep_rows = false;  ///< a figure needs the time series
  hil::config::Scenario scenario;
  hil::sim::SimResult result;
  std::vector<hil::run::RunRow> rows;
  std::string error;
};

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string sets_text(const std::vector<std::string>& overrides) {
  std::string out;
  for (const auto& o : overrides) out += " --set " + hil::plot::shell_quote(o);
  return out;
}

/// Whether a figure draws a column.
bool drawn(const hil::report::FigureSpec& f, const hil::report::RoadCase& road, const std::string& column) {
  return road.shows(column) &&
         (f.columns.empty() || std::find(f.columns.begin(), f.columns.end(), column) != f.columns.end());
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

std::string git_commit() {
  const auto r = hil::plot::run_process({"git", "rev-parse", "--short", "HEAD"}, false);
  if (!r.ok()) return "";
  std::string s = r.output;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (generate it first: hil report)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes beside the target, then renames: a failed run never leaves half a page.
void write_file_atomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing: " + std::strerror(errno));
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(tmp + ": write failed (disk full?)");
    }
  }
  fs::rename(tmp, path);
}

/// Runs every case on `jobs` threads; each Simulator is its own instance.
void run_cases(std::vector<Case>& cases, unsigned jobs) {
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  const std::size_t total = cases.size();
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= total || hil::app::stop_requested()) return;
      Case& c = cases[i];
      try {
        hil::sim::Simulator sim(c.scenario);
        if (c.keep_rows) c.rows.reserve(c.scenario.sim.step_count() + 1);
        c.result = sim.run(c.keep_rows ? hil::sim::Simulator::RowSink([&c](const hil::run::RunRow& row) {
          c.rows.push_back(row);
        })
                                       : hil::sim::Simulator::RowSink{});
        const std::size_t n = done.fetch_add(1) + 1;
        spdlog::info("[{}/{}] {}: {:.1f} s simulated in {:.2f} s; RMS z̈_s {:.4g} m/s², peak z_s {:.4g} m", n,
                     total, c.label, c.result.sim_time_s, c.result.wall_time_s,
                     c.result.metrics.rms_body_accel_mps2, c.result.metrics.peak_z_s_m);
      } catch (const std::exception& e) {
        c.error = e.what();
        const std::size_t n = done.fetch_add(1) + 1;
        spdlog::error("[{}/{}] {}: failed: {}", n, total, c.label, c.error);
      }
    }
  };
  std::vector<std::thread> threads;
  const unsigned n = static_cast<unsigned>(std::min<std::size_t>(jobs, total));
  for (unsigned t = 0; t < n; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
}

std::string page_header(const Matrix& m, const std::string& command, const std::vector<std::string>& metric_order) {
  std::string h = "# " + m.title + "\n\n";
  h += "<!-- Generated by hil report from " + m.source +
       ". Do not edit by hand: change the matrix and regenerate; `hil report --check` tells whether this page is "
       "current. -->\n\n";
  const std::string commit = git_commit();
  h += "Generated by `" + command + "` on " + utc_now() + (commit.empty() ? "" : ", commit `" + commit + "`") +
       ", from the matrix `" + m.source + "`.\n";
  h += "Every cell is one run of `hil sim`'s simulator (hil::sim::Simulator, no DDS); each table lists how to "
       "reproduce its rows with `hil sim`.";
  if (!m.overrides.empty()) h += " Every case also has `" + sets_text(m.overrides).substr(1) + "`.";
  h += "\n";
  if (!m.intro.empty()) h += "\n" + m.intro + (m.intro.ends_with("\n") ? "" : "\n");
  h += "\nMetrics (computed by hil_metrics over the whole run, lower is better unless stated):\n\n";
  for (const auto& metric : metric_order) {
    h += "- **" + hil::report::metric_header(metric) + "** (`" + metric + "`): " +
         hil::report::metric_explanation(metric) + ".\n";
  }
  h += "- **… / <column>**: the metric divided by the same road's value in that column (below 1: better than it).\n";
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil report: run the results matrix in process (hil::sim::Simulator, in parallel) and write the "
               "markdown results page, or check that the page is current"};
  std::string matrix_path = "configs/report/results.yaml";
  std::string out_path = "docs/results.md";
  std::string figures_dir;
  std::vector<std::string> overrides;
  bool no_figures = false;
  bool check = false;
  double rtol = 1e-3;
  int digits = 4;
  unsigned jobs = 0;
  std::string log_level = "info";
  cli.add_option("--matrix,-c", matrix_path, "matrix YAML: tables of road cases x controller columns")
      ->capture_default_str();
  cli.add_option("--out,-o", out_path, "the markdown page to write (or to check)")->capture_default_str();
  cli.add_option("--figures-dir", figures_dir, "where figures go (default: <dir of --out>/figures)");
  cli.add_flag("--no-figures", no_figures, "write no figures (and link none)");
  cli.add_option("--set", overrides, "override a key in every case, applied last: --set duration=0.5 (repeatable)");
  cli.add_option("--jobs,-j", jobs, "parallel simulations (default: hardware concurrency)");
  cli.add_option("--digits", digits, "significant digits of the metric values on the page")
      ->capture_default_str()
      ->check(CLI::Range(2, 15));
  cli.add_flag("--check", check,
               "write nothing: run the matrix and compare with the numbers on the page; exit 1 on any difference");
  cli.add_option("--rtol", rtol,
                 "--check: allowed relative difference beyond the rounding of the page's digits")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--log-level", log_level, hil::app::kLogLevels);
  cli.footer("Scenario paths in the matrix are relative to the matrix file. Exit status: 0 done (or page current), "
             "1 --check found differences, 2 error.");
  CLI11_PARSE(cli, argc, argv);

  try {
    hil::app::setup_logging("report", log_level);
    hil::app::install_stop_handlers();
    // The command for the page's header, without options that do not change the numbers.
    std::string command = "hil report";
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--log-level" || a == "--jobs" || a == "-j") {
        ++i;
        continue;
      }
      if (a.starts_with("--log-level=") || a.starts_with("--jobs=")) continue;
      command += " " + hil::plot::shell_quote(a);
    }

    if (!fs::exists(matrix_path) && !cli.get_option("--matrix")->count()) {
      throw std::invalid_argument(matrix_path + ": no such file (run from the repository root, or pass --matrix)");
    }
    const Matrix m = hil::report::load_matrix(matrix_path);
    const bool figures = !no_figures && !check;
    if (figures_dir.empty()) figures_dir = (fs::path(out_path).parent_path() / "figures").string();

    // Cases, shared between cells that ask for the same run.
    std::vector<Case> cases;
    std::map<std::string, std::size_t> by_key;
    constexpr std::size_t kNotRun = static_cast<std::size_t>(-1);
    std::vector<std::vector<std::vector<std::size_t>>> cell;  // [table][road][column] -> case or kNotRun
    for (const auto& t : m.tables) {
      auto& tc = cell.emplace_back();
      for (std::size_t r = 0; r < t.roads.size(); ++r) {
        auto& rc = tc.emplace_back();
        for (std::size_t c = 0; c < t.columns.size(); ++c) {
          const bool needed = t.roads[r].shows(t.columns[c].label) ||
                              (!t.ratios.empty() && t.columns[c].label == t.reference);
          if (!needed) {
            rc.push_back(kNotRun);
            continue;
          }
          std::vector<std::string> sets = m.overrides;
          for (const auto& o : t.roads[r].overrides) sets.push_back(o);
          for (const auto& o : t.columns[c].overrides) sets.push_back(o);
          for (const auto& o : overrides) sets.push_back(o);
          const std::string key = t.roads[r].path + "\n" + join(sets, "\n");
          auto it = by_key.find(key);
          if (it == by_key.end()) {
            Case k;
            k.label = t.title + " / " + t.roads[r].label + " / " + t.columns[c].label;
            k.path = t.roads[r].path;
            k.overrides = sets;
            it = by_key.emplace(key, cases.size()).first;
            cases.push_back(std::move(k));
          }
          rc.push_back(it->second);
        }
      }
    }
    if (figures) {
      for (std::size_t ti = 0; ti < m.tables.size(); ++ti) {
        const auto& t = m.tables[ti];
        for (const auto& f : t.figures) {
          for (std::size_t r = 0; r < t.roads.size(); ++r) {
            if (t.roads[r].label != f.road) continue;
            for (std::size_t c = 0; c < t.columns.size(); ++c) {
              if (drawn(f, t.roads[r], t.columns[c].label)) cases[cell[ti][r][c]].keep_rows = true;
            }
          }
        }
      }
    }

    // Load every scenario before running anything: a typo in the last case
    // must not cost the first runs.
    std::string problems;
    for (auto& c : cases) {
      try {
        c.scenario = hil::config::load_scenario(c.path, c.overrides);
      } catch (const std::exception& e) {
        problems += c.label + " (" + c.path + sets_text(c.overrides) + "):\n" + e.what() +
                    (std::string(e.what()).ends_with("\n") ? "" : "\n");
      }
    }
    if (!problems.empty()) throw std::invalid_argument(problems);

    if (jobs == 0) jobs = std::max(1U, std::thread::hardware_concurrency());
    spdlog::info("{}: {} table(s), {} run(s) on {} thread(s)", m.source, m.tables.size(), cases.size(),
                 std::min<std::size_t>(jobs, cases.size()));
    run_cases(cases, jobs);
    if (hil::app::stop_requested()) {
      std::cerr << "hil report: stopped; nothing written\n";
      return 130;
    }
    std::string failed;
    for (const auto& c : cases) {
      if (!c.error.empty()) failed += c.label + ": " + c.error + "\n";
    }
    if (!failed.empty()) throw std::runtime_error("runs failed:\n" + failed);

    // Tables, cases and figures.
    std::vector<hil::report::PageTable> tables;
    std::vector<std::string> metric_order;
    for (std::size_t ti = 0; ti < m.tables.size(); ++ti) {
      const auto& t = m.tables[ti];
      for (const auto& list : {t.metrics, t.ratios}) {
        for (const auto& x : list) {
          if (std::find(metric_order.begin(), metric_order.end(), x) == metric_order.end()) metric_order.push_back(x);
        }
      }
      auto pt = hil::report::build_table(
          t, [&](std::size_t r, std::size_t c) -> const hil::metrics::RideSummary& {
            return cases[cell[ti][r][c]].result.metrics;
          },
          digits);
      pt.before = t.description;
      std::string after =
          "Cases (reproduce a row with `hil sim --config <road> <road's --set> <controller's --set>`):\n\n";
      for (const auto& r : t.roads) {
        after += "- road *" + r.label + "*: `" + r.path + sets_text(r.overrides) + "`";
        if (!r.omit.empty()) after += " (not shown: " + join(r.omit, ", ") + ")";
        after += "\n";
      }
      for (const auto& c : t.columns) {
        const std::string sets = c.overrides.empty() ? "(scenario as is)" : sets_text(c.overrides).substr(1);
        after += "- controller *" + c.label + "*: `" + sets + "`\n";
      }
      if (figures) {
        for (const auto& f : t.figures) {
          std::size_t r = 0;
          while (t.roads[r].label != f.road) ++r;
          std::vector<hil::plot::Run> runs;
          for (std::size_t c = 0; c < t.columns.size(); ++c) {
            if (!drawn(f, t.roads[r], t.columns[c].label)) continue;
            const Case& k = cases[cell[ti][r][c]];
            runs.push_back({t.columns[c].label, k.label, hil::plot::table_from_rows(k.rows)});
          }
          hil::plot::PlotOptions o;
          o.out_dir = figures_dir;
          o.prefix = f.name + "_";
          o.title = f.road;
          o.signals = f.signals;
          o.t_min_s = f.t_min_s;
          o.t_max_s = f.t_max_s;
          o.width_px = m.figure_width_px;
          o.height_px = m.figure_height_px;
          o.terminal = m.figure_terminal;
          const auto paths = hil::plot::write_figures(runs, o);
          after += "\nFigures, road *" + f.road + "*:\n\n";
          const fs::path page_dir = fs::absolute(out_path).parent_path();
          for (const auto& p : paths) {
            spdlog::info("wrote {}", p);
            const std::string rel = fs::relative(fs::absolute(p), page_dir).generic_string();
            const std::string signal = fs::path(p).stem().string().substr(o.prefix.size());
            after += "![" + f.road + ": " + signal + "](" + rel + ")\n";
          }
        }
      }
      if (figures && t.sweep_figure) {
        const auto& f = *t.sweep_figure;
        std::size_t ref = 0;
        while (t.columns[ref].label != t.reference) ++ref;
        const auto value = [&](std::size_t r, std::size_t c) {
          for (const auto& e : hil::metrics::metric_entries(cases[cell[ti][r][c]].result.metrics)) {
            if (e.name == f.metric) return e.value;
          }
          return std::nan("");
        };
        std::vector<std::string> roads;
        std::vector<std::vector<double>> y;
        for (std::size_t r = 0; r < t.roads.size(); ++r) {
          roads.push_back(t.roads[r].label);
          y.emplace_back();
          for (std::size_t c = 0; c < t.columns.size(); ++c) {
            if (c != ref) y.back().push_back(value(r, c) / value(r, ref));
          }
        }
        const std::string p = hil::report::write_sweep_figure(f, t.reference, roads, y, figures_dir, m.figure_width_px,
                                                              m.figure_height_px, m.figure_terminal);
        spdlog::info("wrote {}", p);
        const fs::path page_dir = fs::absolute(out_path).parent_path();
        after += "\n![" + f.title + "](" + fs::relative(fs::absolute(p), page_dir).generic_string() + ")\n";
      }
      pt.after = after;
      tables.push_back(std::move(pt));
    }

    if (check) {
      const auto parsed = hil::report::parse_page(read_file(out_path), out_path);
      const auto result = hil::report::compare(tables, parsed, rtol);
      for (const auto& d : result.differences) std::cerr << out_path << ": " << d << "\n";
      if (!result.differences.empty()) {
        std::cerr << "hil report: " << out_path << " is not current (" << result.differences.size()
                  << " difference(s)); regenerate it with: hil report"
                  << (matrix_path == "configs/report/results.yaml" ? "" : " --matrix " + matrix_path)
                  << (out_path == "docs/results.md" ? "" : " --out " + out_path) << sets_text(overrides) << "\n";
        return 1;
      }
      std::cout << out_path << " is current: " << result.numbers << " numbers in " << tables.size()
                << " table(s) agree (rtol " << rtol << ")\n";
      return 0;
    }
    write_file_atomically(out_path, hil::report::render_page(page_header(m, command, metric_order), tables));
    spdlog::info("wrote {}", out_path);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hil report: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
}
