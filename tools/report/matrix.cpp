#include "matrix.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <filesystem>
#include <set>

#include "figures.h"
#include "hil/core/problems.h"
#include "hil/metrics/ride_metrics.h"
#include "hil/run/run_row.h"

namespace hil::report {
namespace {

namespace fs = std::filesystem;

/// The metric list of hil_metrics, with time_at_force_limit_s present.
std::vector<metrics::MetricEntry> all_entries() {
  metrics::RideSummary s;
  s.time_at_force_limit_s = 0.0;
  return metrics::metric_entries(s);
}

std::string short_name(const std::string& name) {
  for (const char* suffix : {"_mps2", "_mps", "_m", "_n", "_s"}) {
    const std::string sfx = suffix;
    if (name.size() > sfx.size() && name.ends_with(sfx)) return name.substr(0, name.size() - sfx.size());
  }
  return name;
}

/// Strict reading of one YAML file: every problem is collected with its key.
class Reader {
 public:
  explicit Reader(Problems& problems) : problems_(problems) {}

  void problem(const std::string& key, const std::string& value, const std::string& why) {
    problems_.push_back({key, value, why});
  }

  /// Reports keys of `map` not in `allowed`; false if `map` is not a map.
  bool check_map(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) {
    if (!map.IsMap()) {
      problem(key, text(map), "must be a map");
      return false;
    }
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>("");
      if (!allowed.contains(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        problem(join(key, k), "", "unknown key (allowed: " + list + ")");
      }
    }
    return true;
  }

  std::string string(const YAML::Node& node, const std::string& key, const std::string& fallback) {
    if (!node) return fallback;
    if (!node.IsScalar()) {
      problem(key, text(node), "must be a string");
      return fallback;
    }
    return node.as<std::string>();
  }

  std::vector<std::string> strings(const YAML::Node& node, const std::string& key) {
    std::vector<std::string> out;
    if (!node || node.IsNull()) return out;
    if (!node.IsSequence()) {
      problem(key, text(node), "must be a list of strings");
      return out;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar()) {
        problem(key + "[" + std::to_string(i) + "]", text(node[i]), "must be a string");
      } else {
        out.push_back(node[i].as<std::string>());
      }
    }
    return out;
  }

  std::optional<double> number(const YAML::Node& node, const std::string& key) {
    if (!node) return std::nullopt;
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      problem(key, text(node), "must be a number");
      return std::nullopt;
    }
  }

  /// A label shown in a table cell or heading.
  std::string label(const YAML::Node& node, const std::string& key) {
    const std::string s = string(node, key, "");
    if (!node) {
      problem(key, "", "is required");
    } else if (s.empty()) {
      problem(key, s, "must not be empty");
    } else if (s.find_first_of("|\n\r") != std::string::npos) {
      problem(key, s, "must not contain '|' or a line break (it is a markdown table cell)");
    } else if (s.front() == ' ' || s.back() == ' ') {
      problem(key, s, "must not start or end with a space");
    }
    return s;
  }

  /// Free markdown that must not look like the page's own structure.
  std::string markdown(const YAML::Node& node, const std::string& key) {
    const std::string s = string(node, key, "");
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) {
      const auto b = line.find_first_not_of(" \t");
      const std::string l = b == std::string::npos ? "" : line.substr(b);
      if (l.starts_with("## ") || l.starts_with("<!-- hil-report")) {
        problem(key, line, "must not contain a '## ' heading or a hil-report marker (they delimit the tables)");
      }
    }
    return s;
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  static std::string text(const YAML::Node& node) {
    if (node.IsScalar()) return node.as<std::string>();
    YAML::Emitter e;
    e << YAML::Flow << node;
    return e.c_str();
  }

 private:
  Problems& problems_;
};

std::vector<std::string> read_metrics(Reader& r, const YAML::Node& node, const std::string& key) {
  std::vector<std::string> out;
  const auto names = r.strings(node, key);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string c = canonical_metric(names[i]);
    if (c.empty()) {
      std::string list;
      for (const auto& k : known_metrics()) list += (list.empty() ? "" : ", ") + short_name(k);
      r.problem(key + "[" + std::to_string(i) + "]", names[i], "unknown metric (known: " + list + ")");
    } else if (std::find(out.begin(), out.end(), c) != out.end()) {
      r.problem(key + "[" + std::to_string(i) + "]", names[i], "listed twice");
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::vector<Column> read_columns(Reader& r, const YAML::Node& node, const std::string& key) {
  std::vector<Column> out;
  if (!node.IsSequence()) {
    r.problem(key, Reader::text(node), "must be a list of {label, overrides}");
    return out;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!r.check_map(node[i], k, {"label", "overrides"})) continue;
    Column c;
    c.label = r.label(node[i]["label"], k + ".label");
    c.overrides = r.strings(node[i]["overrides"], k + ".overrides");
    for (const auto& o : out) {
      if (o.label == c.label) r.problem(k + ".label", c.label, "a column with this label exists already");
    }
    out.push_back(c);
  }
  return out;
}

bool valid_file_stem(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

}  // namespace

bool RoadCase::shows(const std::string& column) const {
  return std::find(omit.begin(), omit.end(), column) == omit.end();
}

const std::vector<std::string>& default_metrics() {
  static const std::vector<std::string> m = {
      "rms_body_accel_mps2", "rms_wk_body_accel_mps2", "peak_body_accel_mps2", "peak_z_s_m",
      "max_susp_travel_m",   "peak_tyre_load_ratio",   "peak_f_a_n",           "chattering_index",
      "time_at_force_limit_s"};
  return m;
}

std::vector<std::string> known_metrics() {
  std::vector<std::string> out;
  for (const auto& e : all_entries()) out.push_back(e.name);
  return out;
}

std::string canonical_metric(const std::string& name) {
  for (const auto& e : all_entries()) {
    if (e.name == name || short_name(e.name) == name) return e.name;
  }
  return "";
}

Matrix load_matrix(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": " + e.what());
  }
  Problems problems;
  Reader r(problems);
  Matrix m;
  m.source = path;
  const fs::path base = fs::path(path).parent_path();
  if (!r.check_map(root, "", {"title", "intro", "figure_size", "figure_terminal", "overrides", "metrics", "ratios",
                              "reference", "columns", "tables"})) {
    throw_if_any(problems, path);
  }
  m.title = r.string(root["title"], "title", m.title);
  m.intro = r.markdown(root["intro"], "intro");
  if (root["figure_size"]) {
    const YAML::Node fsz = root["figure_size"];
    if (!fsz.IsSequence() || fsz.size() != 2) {
      r.problem("figure_size", Reader::text(fsz), "must be [width, height] in pixels");
    } else {
      const auto w = r.number(fsz[0], "figure_size[0]");
      const auto h = r.number(fsz[1], "figure_size[1]");
      if (w && h) {
        if (*w < 100 || *w > 4000 || *h < 100 || *h > 4000) {
          r.problem("figure_size", Reader::text(fsz), "each side must be 100..4000 px");
        }
        m.figure_width_px = static_cast<int>(*w);
        m.figure_height_px = static_cast<int>(*h);
      }
    }
  }
  m.figure_terminal = r.string(root["figure_terminal"], "figure_terminal", m.figure_terminal);
  if (m.figure_terminal != "auto" && m.figure_terminal != "pngcairo" && m.figure_terminal != "png") {
    r.problem("figure_terminal", m.figure_terminal, "must be auto, pngcairo or png");
  }
  m.overrides = r.strings(root["overrides"], "overrides");
  const std::vector<std::string> metrics_default =
      root["metrics"] ? read_metrics(r, root["metrics"], "metrics") : default_metrics();
  const std::vector<std::string> ratios_default = read_metrics(r, root["ratios"], "ratios");
  const std::string reference_default = r.string(root["reference"], "reference", "");
  std::vector<Column> columns_default;
  if (root["columns"]) columns_default = read_columns(r, root["columns"], "columns");

  const YAML::Node tables = root["tables"];
  if (!tables || !tables.IsSequence() || tables.size() == 0) {
    r.problem("tables", tables ? Reader::text(tables) : "", "must be a non-empty list of tables");
  } else {
    std::set<std::string> figure_names;
    for (std::size_t ti = 0; ti < tables.size(); ++ti) {
      const YAML::Node tn = tables[ti];
      const std::string tk = "tables[" + std::to_string(ti) + "]";
      if (!r.check_map(tn, tk, {"title", "description", "roads", "columns", "metrics", "ratios", "reference",
                                "figures", "sweep_figure"})) {
        continue;
      }
      Table t;
      t.title = r.label(tn["title"], tk + ".title");
      for (const auto& other : m.tables) {
        if (other.title == t.title) r.problem(tk + ".title", t.title, "a table with this title exists already");
      }
      t.description = r.markdown(tn["description"], tk + ".description");
      t.metrics = tn["metrics"] ? read_metrics(r, tn["metrics"], tk + ".metrics") : metrics_default;
      t.ratios = tn["ratios"] ? read_metrics(r, tn["ratios"], tk + ".ratios") : ratios_default;
      t.reference = r.string(tn["reference"], tk + ".reference", reference_default);
      t.columns = tn["columns"] ? read_columns(r, tn["columns"], tk + ".columns") : columns_default;
      if (t.columns.empty()) r.problem(tk + ".columns", "", "no controller columns (here or at the top level)");
      if (t.metrics.empty() && t.ratios.empty()) r.problem(tk + ".metrics", "", "no metrics to show");

      const YAML::Node roads = tn["roads"];
      if (!roads || !roads.IsSequence() || roads.size() == 0) {
        r.problem(tk + ".roads", roads ? Reader::text(roads) : "", "must be a non-empty list of road cases");
      } else {
        for (std::size_t i = 0; i < roads.size(); ++i) {
          const std::string k = tk + ".roads[" + std::to_string(i) + "]";
          if (!r.check_map(roads[i], k, {"label", "scenario", "overrides", "omit"})) continue;
          RoadCase rc;
          rc.label = r.label(roads[i]["label"], k + ".label");
          rc.scenario = r.string(roads[i]["scenario"], k + ".scenario", "");
          if (rc.scenario.empty()) {
            r.problem(k + ".scenario", "", "is required (a scenario file, relative to this file's directory)");
          } else {
            const fs::path p = fs::path(rc.scenario).is_absolute() ? fs::path(rc.scenario) : base / rc.scenario;
            rc.path = p.lexically_normal().string();
            if (!fs::exists(rc.path, ec)) r.problem(k + ".scenario", rc.scenario, "no such file: " + rc.path);
          }
          rc.overrides = r.strings(roads[i]["overrides"], k + ".overrides");
          rc.omit = r.strings(roads[i]["omit"], k + ".omit");
          for (const auto& o : t.roads) {
            if (o.label == rc.label) r.problem(k + ".label", rc.label, "a road with this label exists already");
          }
          t.roads.push_back(rc);
        }
      }
      auto has_column = [&](const std::string& label) {
        return std::any_of(t.columns.begin(), t.columns.end(), [&](const Column& c) { return c.label == label; });
      };
      for (std::size_t i = 0; i < t.roads.size(); ++i) {
        for (const auto& o : t.roads[i].omit) {
          if (!has_column(o)) {
            r.problem(tk + ".roads[" + std::to_string(i) + "].omit", o, "not a column label of this table");
          }
        }
        if (t.roads[i].omit.size() >= t.columns.size() && !t.columns.empty()) {
          r.problem(tk + ".roads[" + std::to_string(i) + "].omit", "", "omits every column");
        }
      }
      if (!t.ratios.empty() && t.reference.empty()) {
        r.problem(tk + ".reference", "", "ratios need a reference column (e.g. reference: passive)");
      } else if (!t.reference.empty() && !has_column(t.reference)) {
        r.problem(tk + ".reference", t.reference, "not a column label of this table");
      }

      if (tn["figures"]) {
        const YAML::Node figs = tn["figures"];
        if (!figs.IsSequence()) r.problem(tk + ".figures", Reader::text(figs), "must be a list");
        for (std::size_t i = 0; figs.IsSequence() && i < figs.size(); ++i) {
          const std::string k = tk + ".figures[" + std::to_string(i) + "]";
          if (!r.check_map(figs[i], k, {"road", "name", "columns", "signals", "tmin", "tmax"})) continue;
          FigureSpec f;
          f.road = r.string(figs[i]["road"], k + ".road", "");
          if (std::none_of(t.roads.begin(), t.roads.end(), [&](const RoadCase& rc) { return rc.label == f.road; })) {
            r.problem(k + ".road", f.road, "not a road label of this table");
          }
          f.name = r.string(figs[i]["name"], k + ".name", "");
          if (!valid_file_stem(f.name)) {
            r.problem(k + ".name", f.name, "must be a file name stem of letters, digits, '_', '-', '.'");
          } else if (!figure_names.insert(f.name).second) {
            r.problem(k + ".name", f.name, "another figure has this name");
          }
          f.columns = r.strings(figs[i]["columns"], k + ".columns");
          for (const auto& c : f.columns) {
            if (!has_column(c)) r.problem(k + ".columns", c, "not a column label of this table");
            for (const auto& rc : t.roads) {
              if (rc.label == f.road && !rc.shows(c)) r.problem(k + ".columns", c, "omitted for this road");
            }
          }
          f.signals = r.strings(figs[i]["signals"], k + ".signals");
          for (const auto& s : f.signals) {
            const auto& std_sig = plot::standard_signals();
            const bool known = std::find(std_sig.begin(), std_sig.end(), s) != std_sig.end() ||
                               std::find(run::kRunColumns.begin(), run::kRunColumns.end(), s) != run::kRunColumns.end();
            if (!known) r.problem(k + ".signals", s, "not a hil plot signal or run column");
          }
          f.t_min_s = r.number(figs[i]["tmin"], k + ".tmin");
          f.t_max_s = r.number(figs[i]["tmax"], k + ".tmax");
          if (f.t_min_s && f.t_max_s && !(*f.t_min_s < *f.t_max_s)) {
            r.problem(k + ".tmin", std::to_string(*f.t_min_s), "must be < tmax");
          }
          t.figures.push_back(f);
        }
      }
      if (tn["sweep_figure"]) {
        const YAML::Node sf = tn["sweep_figure"];
        const std::string k = tk + ".sweep_figure";
        if (r.check_map(sf, k, {"name", "title", "metric", "x_label", "x", "log_x", "marks"})) {
          SweepFigure f;
          f.name = r.string(sf["name"], k + ".name", "");
          if (!valid_file_stem(f.name)) {
            r.problem(k + ".name", f.name, "must be a file name stem of letters, digits, '_', '-', '.'");
          } else if (!figure_names.insert(f.name).second) {
            r.problem(k + ".name", f.name, "another figure has this name");
          }
          f.title = r.string(sf["title"], k + ".title", "");
          f.x_label = r.string(sf["x_label"], k + ".x_label", "");
          const std::string metric = r.string(sf["metric"], k + ".metric", "");
          f.metric = canonical_metric(metric);
          if (f.metric.empty()) r.problem(k + ".metric", metric, "unknown metric");
          f.log_x = sf["log_x"] && sf["log_x"].IsScalar() && sf["log_x"].as<std::string>() == "true";
          const YAML::Node xs = sf["x"];
          const std::size_t points = t.columns.size() - (t.reference.empty() ? 0 : 1);
          if (!xs || !xs.IsSequence() || xs.size() != points) {
            r.problem(k + ".x", xs ? Reader::text(xs) : "",
                      "must list one number per column other than the reference (" + std::to_string(points) + ")");
          } else {
            for (std::size_t i = 0; i < xs.size(); ++i) {
              const auto v = r.number(xs[i], k + ".x[" + std::to_string(i) + "]");
              if (v && (!f.log_x || *v > 0.0)) {
                f.x.push_back(*v);
              } else {
                r.problem(k + ".x[" + std::to_string(i) + "]", Reader::text(xs[i]), "must be a number (> 0 with log_x)");
              }
            }
          }
          const YAML::Node ms = sf["marks"];
          for (std::size_t i = 0; ms && ms.IsSequence() && i < ms.size(); ++i) {
            const std::string mk = k + ".marks[" + std::to_string(i) + "]";
            if (!r.check_map(ms[i], mk, {"label", "x"})) continue;
            const auto v = r.number(ms[i]["x"], mk + ".x");
            if (v) f.marks.emplace_back(r.string(ms[i]["label"], mk + ".label", ""), *v);
          }
          if (t.reference.empty()) r.problem(k, "", "needs the table's `reference` column (the ratios' divisor)");
          t.sweep_figure = f;
        }
      }
      m.tables.push_back(t);
    }
  }
  throw_if_any(problems, path);
  return m;
}

}  // namespace hil::report
