#include "figures.h"

#include <spdlog/spdlog.h>
#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "process.h"

namespace hil::plot {
namespace {

namespace fs = std::filesystem;

/// One line of a figure: column `a`, or `a − b` when b is set.
struct Curve {
  std::string a;
  std::string b;
  std::string legend_suffix;  ///< added to the run label ("" = the label alone)
  int dash = 1;               ///< gnuplot dash type
  bool light = false;         ///< a lighter tint of the run's colour (tells f_d from f_a where dashes are not drawn)
};

struct SignalDef {
  std::string name;
  std::string title;   ///< gnuplot enhanced text
  std::string ylabel;  ///< gnuplot enhanced text
  std::vector<Curve> curves;
};

const std::vector<SignalDef>& standard_defs() {
  static const std::vector<SignalDef> defs = {
      {"road", "Road profile z_r", "z_r [m]", {{"z_r", "", "", 1, false}}},
      {"z_s", "Body displacement z_s", "z_s [m]", {{"z_s", "", "", 1, false}}},
      {"dz_s", "Body velocity ż_s", "ż_s [m/s]", {{"dz_s", "", "", 1, false}}},
      {"ddz_s", "Body acceleration z̈_s", "z̈_s [m/s^2]", {{"ddz_s", "", "", 1, false}}},
      {"i_sv", "Control signal i_{sv} (valve command)", "i_{sv} [m of spool]", {{"i_sv", "", "", 1, false}}},
      {"force", "Actuator force f_a and its demand f_d (lighter line)", "force [N]",
       {{"f_a", "", " f_a", 1, false}, {"f_d", "", " f_d", 2, true}}},
      {"travel", "Suspension travel z_s − z_u", "z_s − z_u [m]", {{"z_s", "z_u", "", 1, false}}},
  };
  return defs;
}

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};
constexpr std::size_t kColourCount = sizeof kColours / sizeof kColours[0];

/// "#rrggbb" mixed half-way with white.
std::string lighter(const std::string& hex) {
  char out[8];
  unsigned long v = std::stoul(hex.substr(1), nullptr, 16);
  const auto mix = [](unsigned long c) { return (c + 255UL) / 2UL; };
  std::snprintf(out, sizeof out, "#%02lx%02lx%02lx", mix((v >> 16) & 0xffUL), mix((v >> 8) & 0xffUL), mix(v & 0xffUL));
  return out;
}

/// User text (a label, a column name) escaped so enhanced mode shows it literally.
std::string escape_enhanced(const std::string& text) {
  std::string q;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~' || c == '\\') {
      q += '\\';
      q += c;
    } else if (c == '\n' || c == '\r') {
      q += ' ';
    } else {
      q += c;
    }
  }
  return q;
}

/// A gnuplot single-quoted string kept as enhanced text (our own titles).
std::string gp_enhanced(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// A file name inside a gnuplot single-quoted string.
std::string gp_path(const std::string& path) {
  std::string q = "'";
  for (char c : path) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// A private temporary directory, removed with everything in it on scope exit.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "hil-plot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary directory in " + fs::temp_directory_path().string() +
                               ": " + std::strerror(errno));
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

bool has_column(const run::CsvTable& t, const std::string& name) {
  for (const auto& c : t.columns) {
    if (c == name) return true;
  }
  return false;
}

std::size_t column_of(const run::CsvTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i] == name) return i;
  }
  return t.columns.size();
}

/// The signal definitions asked for; a non-standard name is a plain column.
std::vector<SignalDef> resolve_signals(const std::vector<Run>& runs, const std::vector<std::string>& names) {
  std::vector<SignalDef> out;
  for (const auto& name : names.empty() ? standard_signals() : names) {
    bool found = false;
    for (const auto& d : standard_defs()) {
      if (d.name == name) {
        out.push_back(d);
        found = true;
      }
    }
    if (found) continue;
    bool everywhere = true;
    for (const auto& r : runs) everywhere = everywhere && has_column(r.table, name);
    if (!everywhere || name == "t") {
      throw std::invalid_argument("unknown signal '" + name + "': use one of " + join(standard_signals(), ", ") +
                                  " or a column every run has");
    }
    const std::string literal = escape_enhanced(name);
    out.push_back({name, "Run column " + literal, literal, {{name, "", "", 1, false}}});
  }
  return out;
}

bool same_road(const std::vector<Run>& runs, const std::vector<std::vector<std::size_t>>& kept) {
  if (runs.size() < 2) return false;
  const auto& t0 = runs[0].table;
  const std::size_t c0 = column_of(t0, "z_r");
  const std::size_t ct0 = column_of(t0, "t");
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const auto& t = runs[r].table;
    if (kept[r].size() != kept[0].size()) return false;
    const std::size_t c = column_of(t, "z_r");
    const std::size_t ct = column_of(t, "t");
    for (std::size_t i = 0; i < kept[0].size(); ++i) {
      const auto& a = t0.rows[kept[0][i]];
      const auto& b = t.rows[kept[r][i]];
      if (a[ct0] != b[ct] || a[c0] != b[c]) return false;
    }
  }
  return true;
}

}  // namespace

const std::vector<std::string>& standard_signals() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& d : standard_defs()) n.push_back(d.name);
    return n;
  }();
  return names;
}

std::string signals_help() {
  return "  road    road profile z_r [m]                  (paper figs. 6, 11)\n"
         "  z_s     body displacement z_s [m]             (figs. 7, 12)\n"
         "  dz_s    body velocity [m/s]                   (figs. 8, 13)\n"
         "  ddz_s   body acceleration [m/s^2]             (figs. 9, 14)\n"
         "  i_sv    control signal i_sv, valve command    (figs. 10, 15)\n"
         "  force   actuator force f_a and demand f_d [N]\n"
         "  travel  suspension travel z_s - z_u [m]\n"
         "  or the name of any run CSV column (e.g. lambda1, tyre_load)\n";
}

run::CsvTable table_from_rows(const std::vector<run::RunRow>& rows) {
  run::CsvTable t;
  for (const auto& c : run::kRunColumns) t.columns.emplace_back(c);
  t.rows.reserve(rows.size());
  for (const auto& r : rows) {
    const auto v = run::row_values(r);
    t.rows.emplace_back(v.begin(), v.end());
  }
  return t;
}

Run load_run(const std::string& path, const std::string& label) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::invalid_argument(path + ": no such file");
  if (fs::is_directory(path, ec)) throw std::invalid_argument(path + ": is a directory, not a run CSV");
  try {
    return {label, path, run::read_csv(path)};
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
}

std::vector<std::string> write_figures(const std::vector<Run>& runs, const PlotOptions& o) {
  if (runs.empty()) throw std::invalid_argument("no runs to plot");
  if (o.out_dir.empty()) throw std::invalid_argument("no output directory given");
  if (o.width_px < 100 || o.width_px > 4000 || o.height_px < 100 || o.height_px > 4000) {
    throw std::invalid_argument("figure size " + std::to_string(o.width_px) + "x" + std::to_string(o.height_px) +
                                ": each side must be 100..4000 px");
  }
  if (o.terminal != "auto" && o.terminal != "pngcairo" && o.terminal != "png") {
    throw std::invalid_argument("terminal '" + o.terminal + "': use auto, pngcairo or png");
  }
  if (o.t_min_s && o.t_max_s && !(*o.t_min_s < *o.t_max_s)) {
    throw std::invalid_argument("time window: --tmin must be < --tmax");
  }
  const std::vector<SignalDef> defs = resolve_signals(runs, o.signals);

  // Every column each run must have, and where it is.
  std::vector<std::pair<std::string, std::string>> exprs;  // (a, b), unique
  for (const auto& d : defs) {
    for (const auto& c : d.curves) {
      const std::pair<std::string, std::string> e{c.a, c.b};
      bool seen = false;
      for (const auto& x : exprs) seen = seen || x == e;
      if (!seen) exprs.push_back(e);
    }
  }
  auto expr_index = [&](const Curve& c) {
    for (std::size_t i = 0; i < exprs.size(); ++i) {
      if (exprs[i] == std::pair{c.a, c.b}) return i;
    }
    return exprs.size();
  };
  std::string problems;
  for (const auto& r : runs) {
    for (const auto& d : defs) {
      for (const auto& c : d.curves) {
        for (const auto& col : {c.a, c.b}) {
          if (!col.empty() && !has_column(r.table, col)) {
            problems += r.source + ": no column '" + col + "' (needed by signal " + d.name + ")\n";
          }
        }
      }
    }
    if (!has_column(r.table, "t")) problems += r.source + ": no column 't' (time)\n";
  }
  if (!problems.empty()) throw std::invalid_argument(problems);

  // Rows inside the time window.
  std::vector<std::vector<std::size_t>> kept(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::size_t ct = column_of(runs[r].table, "t");
    for (std::size_t i = 0; i < runs[r].table.rows.size(); ++i) {
      const double t = runs[r].table.rows[i][ct];
      if ((o.t_min_s && t < *o.t_min_s) || (o.t_max_s && t > *o.t_max_s)) continue;
      kept[r].push_back(i);
    }
    if (kept[r].size() < 2) {
      throw std::invalid_argument(runs[r].source + ": fewer than 2 rows in the time window (" +
                                  std::to_string(kept[r].size()) + " rows)");
    }
  }

  TempDir tmp;
  // One data file per run: t, then one column per expression.
  std::vector<std::string> data_files;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const auto& table = runs[r].table;
    const std::size_t ct = column_of(table, "t");
    std::vector<std::pair<std::size_t, std::size_t>> idx;
    for (const auto& [a, b] : exprs) {
      idx.emplace_back(column_of(table, a), b.empty() ? table.columns.size() : column_of(table, b));
    }
    const fs::path path = tmp.path() / ("run" + std::to_string(r) + ".dat");
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error(path.string() + ": cannot open for writing: " + std::strerror(errno));
    for (const std::size_t i : kept[r]) {
      const auto& row = table.rows[i];
      std::fprintf(f, "%.10g", row[ct]);
      for (const auto& [a, b] : idx) {
        const double v = b < table.columns.size() ? row[a] - row[b] : row[a];
        std::fprintf(f, " %.10g", v);
      }
      std::fputc('\n', f);
    }
    const bool bad = std::ferror(f) != 0;
    if (std::fclose(f) != 0 || bad) throw std::runtime_error(path.string() + ": write failed (disk full?)");
    data_files.push_back(path.string());
  }
  // Runs on one road draw it once (z_r exists: checked above when "road" is asked for).
  const bool road_shared =
      std::any_of(defs.begin(), defs.end(), [](const SignalDef& d) { return d.name == "road"; }) &&
      same_road(runs, kept);

  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error(o.out_dir + ": cannot create directory: " + ec.message());

  // The script: every figure in one gnuplot run.
  const std::string size = std::to_string(o.width_px) + "," + std::to_string(o.height_px);
  std::string s;
  s += "set encoding utf8\n";
  const std::string cairo = "set terminal pngcairo size " + size + " enhanced font 'DejaVu Sans,10' linewidth 1\n";
  const std::string gd = "set terminal png size " + size + " enhanced\n";
  if (o.terminal == "pngcairo") {
    s += cairo;
  } else if (o.terminal == "png") {
    s += gd;
  } else {
    s += "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  " + cairo + "} else {\n  " + gd + "}\n";
  }
  s += "set grid\nset key below maxrows 2 width 1\nset xlabel 't [s]'\n";
  s += "set format y '%g'\nset mxtics\n";
  if (o.t_min_s || o.t_max_s) {
    s += "set xrange [" + (o.t_min_s ? std::to_string(*o.t_min_s) : std::string("*")) + ":" +
         (o.t_max_s ? std::to_string(*o.t_max_s) : std::string("*")) + "]\n";
  }
  std::vector<std::string> outputs;
  for (const auto& d : defs) {
    const std::string out = (fs::path(o.out_dir) / (o.prefix + d.name + ".png")).string();
    outputs.push_back(out);
    std::string title = d.title;
    if (!o.title.empty()) {
      title = escape_enhanced(o.title) + ": " + title;
    }
    s += "set output " + gp_path(out) + "\n";
    s += "set title " + gp_enhanced(title) + "\n";
    s += "set ylabel " + gp_enhanced(d.ylabel) + "\n";
    std::vector<std::string> plots;
    const bool one_road = d.name == "road" && road_shared;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      if (one_road && r > 0) break;
      for (const auto& c : d.curves) {
        const std::size_t col = expr_index(c) + 2;  // gnuplot counts from 1, t is column 1
        const std::string legend = one_road ? "z_r (all runs)" : escape_enhanced(runs[r].label) + c.legend_suffix;
        const std::string colour = kColours[r % kColourCount];
        plots.push_back(gp_path(data_files[r]) + " using 1:" + std::to_string(col) + " with lines lc rgb '" +
                        (c.light ? lighter(colour) : colour) + "' lw 1.5 dt " + std::to_string(c.dash) + " title " +
                        gp_enhanced(legend));
      }
    }
    s += "plot " + join(plots, ", \\\n     ") + "\n";
  }
  s += "unset output\n";
  const fs::path script = tmp.path() / "figures.gp";
  {
    std::ofstream f(script);
    f << s;
    f.close();
    if (!f) throw std::runtime_error(script.string() + ": write failed");
  }

  const ProcessResult pr = run_process({o.gnuplot, script.string()}, true);
  if (!pr.started) {
    if (pr.spawn_errno == ENOENT) {
      throw std::runtime_error("gnuplot not found ('" + o.gnuplot +
                               "' is not in PATH): install gnuplot-nox (tools/install-deps.sh) or pass --gnuplot");
    }
    throw std::runtime_error("cannot run " + o.gnuplot + ": " + std::strerror(pr.spawn_errno));
  }
  if (pr.exit_code != 0) {
    throw std::runtime_error(o.gnuplot + " failed (exit " + std::to_string(pr.exit_code) + "):\n" + pr.output);
  }
  if (!pr.output.empty()) spdlog::warn("gnuplot: {}", pr.output);
  for (const auto& out : outputs) {
    if (!fs::exists(out, ec) || fs::file_size(out, ec) == 0) {
      throw std::runtime_error(out + ": gnuplot reported success but wrote no image");
    }
  }
  return outputs;
}

}  // namespace hil::plot
