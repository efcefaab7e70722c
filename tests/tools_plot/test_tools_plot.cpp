// hil plot and hil report through their executables: valid PNGs for one and
// several runs, clear errors, and a results page whose numbers are the ones
// `hil sim --metrics` reports for the same cases (an independent path: a
// separate process, its JSON parsed here).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kPlot = HIL_PLOT_EXE;
const std::string kReport = HIL_REPORT_EXE;
const std::string kSim = HIL_SIM_EXE;
const std::string kTable = HIL_TABLE_EXE;
const std::string kSource = HIL_SOURCE_DIR;
const std::string kData = HIL_TOOLS_PLOT_DATA;
const std::string kTinyMatrix = kData + "/tiny_matrix.yaml";

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Proc {
  int code = -1;
  std::string out;
  std::string err;
};

/// A private directory per test, removed afterwards.
class ToolsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hil_tools_plot_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  /// Runs a command line (already quoted) with stdout/stderr captured.
  Proc run(const std::string& command) {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    const int status = std::system((command + " >" + quote(out) + " 2>" + quote(err)).c_str());
    Proc r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  /// A short `hil sim` run CSV (and its metrics JSON when `json` is given).
  std::string sim_csv(const std::string& name, const std::string& mode, const std::string& json = "") {
    const std::string csv = (dir_ / (name + ".csv")).string();
    const Proc r = run(quote(kSim) + " --config " + quote(kSource + "/configs/scenarios/paper_road1.yaml") +
                      " --set controller.mode=" + mode + " --set duration=0.5 --log-level warn --out " +
                      quote(csv) + (json.empty() ? "" : " --metrics " + quote(json)));
    EXPECT_EQ(r.code, 0) << r.err;
    return csv;
  }

  fs::path dir_;
};

/// Width and height from a PNG's IHDR chunk; {0, 0} if it is not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const fs::path& p) {
  const std::string b = slurp(p);
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (b.size() < 24 || b.compare(0, 8, signature) != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

// ---- hil plot ---------------------------------------------------------------

TEST_F(ToolsTest, PlotOneRunWritesEveryStandardFigureAsPngAndLeavesNoTemporaries) {
  const std::string csv = sim_csv("fixed", "fixed");
  const fs::path tmp = dir_ / "tmp";
  fs::create_directories(tmp);
  const fs::path out = dir_ / "figs";
  const Proc r = run("TMPDIR=" + quote(tmp) + " " + quote(kPlot) + " " + quote(csv) + " --out " + quote(out) +
                    " --size 640x400 --title 'paper_road1 {fixed}'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"road", "z_s", "dz_s", "ddz_s", "i_sv", "force", "travel"}) {
    const fs::path png = out / (std::string(s) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_EQ(png_size(png), (std::pair<std::uint32_t, std::uint32_t>{640, 400})) << png;
  }
  EXPECT_TRUE(fs::is_empty(tmp)) << "hil plot left temporaries in " << tmp;
}

TEST_F(ToolsTest, PlotTwoRunsOverlaidWithLabelsPrefixAndWindow) {
  const std::string a = sim_csv("passive", "passive");
  const std::string b = sim_csv("fixed", "fixed");
  const fs::path out = dir_ / "figs";
  const Proc r = run(quote(kPlot) + " " + quote(a) + " " + quote(b) + " --label passive --label \"it's_fixed\"" +
                    " --out " + quote(out) + " --prefix cmp_ --signals z_s,force --signals lambda1" +
                    " --tmin 0.1 --tmax 0.4");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"cmp_z_s", "cmp_force", "cmp_lambda1"}) {
    EXPECT_EQ(png_size(out / (std::string(s) + ".png")), (std::pair<std::uint32_t, std::uint32_t>{800, 500})) << s;
  }
  EXPECT_FALSE(fs::exists(out / "cmp_road.png"));
  // The plain png terminal (the fallback when pngcairo is missing) works too.
  const Proc g = run(quote(kPlot) + " " + quote(a) + " " + quote(b) + " --out " + quote(out / "gd") +
                    " --terminal png --signals ddz_s");
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(png_size(out / "gd" / "ddz_s.png"), (std::pair<std::uint32_t, std::uint32_t>{800, 500}));
}

TEST_F(ToolsTest, PlotMissingFileIsNamed) {
  const std::string a = sim_csv("passive", "passive");
  const std::string missing = (dir_ / "no_such_run.csv").string();
  const Proc r = run(quote(kPlot) + " " + quote(a) + " " + quote(missing) + " --out " + quote(dir_ / "figs"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "figs"));
}

TEST_F(ToolsTest, PlotMissingColumnNamesFileAndColumn) {
  const fs::path csv = dir_ / "short.csv";
  std::ofstream(csv) << "t,z_r,dz_s\n0,0,0\n0.001,0.01,0.1\n0.002,0.02,0.2\n";
  const Proc r = run(quote(kPlot) + " " + quote(csv) + " --out " + quote(dir_ / "figs") + " --signals road,z_s,force");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(csv.string() + ": no column 'z_s'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no column 'f_a'"), std::string::npos) << r.err;
  // Signals the file can draw still work.
  const Proc ok = run(quote(kPlot) + " " + quote(csv) + " --out " + quote(dir_ / "figs") + " --signals road,dz_s");
  EXPECT_EQ(ok.code, 0) << ok.err;
  const Proc unknown = run(quote(kPlot) + " " + quote(csv) + " --out " + quote(dir_ / "figs") + " --signals nope");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown signal 'nope'"), std::string::npos) << unknown.err;
}

TEST_F(ToolsTest, PlotWithoutGnuplotSaysSo) {
  const std::string a = sim_csv("passive", "passive");
  const Proc r = run("PATH=/nonexistent " + quote(kPlot) + " " + quote(a) + " --out " + quote(dir_ / "figs"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("gnuplot not found"), std::string::npos) << r.err;
}

TEST_F(ToolsTest, PlotLabelCountMustMatchRuns) {
  const std::string a = sim_csv("passive", "passive");
  const Proc r = run(quote(kPlot) + " " + quote(a) + " --label x --label y --out " + quote(dir_ / "figs"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--label"), std::string::npos) << r.err;
}

// ---- hil report -------------------------------------------------------------

/// The generated tables of a page, read independently of hil report's own parser.
struct PageRow {
  std::string table;
  std::map<std::string, std::string> cells;  ///< by the marker's column key
};

std::vector<PageRow> read_page(const std::string& text) {
  std::vector<PageRow> rows;
  std::istringstream in(text);
  std::string line;
  std::string table;
  std::vector<std::string> keys;
  int skip = 0;
  auto cells_of = [](const std::string& l) {
    std::vector<std::string> c;
    std::string cur;
    for (std::size_t i = 1; i < l.size(); ++i) {
      if (l[i] == '|') {
        const auto b = cur.find_first_not_of(' ');
        const auto e = cur.find_last_not_of(' ');
        c.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
        cur.clear();
      } else {
        cur += l[i];
      }
    }
    return c;
  };
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      table = line.substr(3);
      keys.clear();
    } else if (line.rfind("<!-- hil-report columns:", 0) == 0) {
      std::istringstream ks(line.substr(24, line.size() - 24 - 3));
      keys.clear();
      for (std::string k; ks >> k;) keys.push_back(k);
      skip = 2;  // header and separator
    } else if (!keys.empty() && line.rfind("|", 0) == 0) {
      if (skip > 0) {
        --skip;
        continue;
      }
      const auto c = cells_of(line);
      EXPECT_EQ(c.size(), keys.size()) << line;
      PageRow r{table, {}};
      for (std::size_t i = 0; i < c.size() && i < keys.size(); ++i) r.cells[keys[i]] = c[i];
      rows.push_back(r);
    } else if (!keys.empty()) {
      keys.clear();
    }
  }
  return rows;
}

/// The tiny matrix's cases, as `hil sim` arguments (scenario, then --set list).
struct Expected {
  std::string scenario;
  std::vector<std::string> sets;
  bool shown = true;  ///< false: omitted from the table, runs only as the ratios' reference
};

std::map<std::string, Expected> tiny_cases() {
  const std::string sc = kSource + "/configs/scenarios/";
  const std::vector<std::string> passive = {"controller.mode=passive"};
  const std::vector<std::string> paper = {"controller.mode=fixed", "controller.gains_preset=paper"};
  const std::vector<std::string> ordinary = {"controller.mode=fixed", "controller.valve_law=ordinary"};
  auto cat = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    a.push_back("duration=0.5");
    return a;
  };
  return {
      {"Tiny table|bump|passive", {sc + "bump.yaml", cat({"road.start_s=0.1"}, passive)}},
      {"Tiny table|bump|DSMC paper", {sc + "bump.yaml", cat({"road.start_s=0.1"}, paper)}},
      {"Tiny table|road 1, tyre filter|passive", {sc + "paper_road1.yaml", cat({"road.filter.enabled=true"}, passive)}},
      {"Tiny table|road 1, tyre filter|DSMC paper",
       {sc + "paper_road1.yaml", cat({"road.filter.enabled=true"}, paper)}},
      {"Second table|step|passive", {sc + "paper_road2_step.yaml", cat({"road.start_s=0.1"}, passive)}},
      {"Second table|step|ordinary SMC", {sc + "paper_road2_step.yaml", cat({"road.start_s=0.1"}, ordinary)}},
      {"Second table|step, tau +50 %|ordinary SMC",
       {sc + "paper_road2_step.yaml", cat({"road.start_s=0.1", "controller.model_error.tau=1.5"}, ordinary)}},
      {"Second table|step, tau +50 %|passive",
       {sc + "paper_road2_step.yaml", cat({"road.start_s=0.1", "controller.model_error.tau=1.5"}, passive), false}},
  };
}

TEST_F(ToolsTest, ReportNumbersEqualHilSimMetrics) {
  const fs::path page = dir_ / "results.md";
  const Proc r = run(quote(kReport) + " --matrix " + quote(kTinyMatrix) + " --out " + quote(page) +
                    " --set duration=0.5 --digits 12 --no-figures --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(page);
  EXPECT_NE(text.find("Generated by `hil report --matrix"), std::string::npos);
  const auto rows = read_page(text);
  const auto cases = tiny_cases();
  std::size_t shown_rows = 0;
  for (const auto& [key, c] : cases) shown_rows += c.shown ? 1 : 0;
  ASSERT_EQ(rows.size(), shown_rows) << text;  // the omitted passive row is not shown

  std::map<std::string, nlohmann::json> metrics;  // by case key
  for (const auto& [key, c] : cases) {
    const fs::path json = dir_ / ("m" + std::to_string(metrics.size()) + ".json");
    std::string cmd = quote(kSim) + " --config " + quote(c.scenario) + " --log-level warn --metrics " + quote(json);
    for (const auto& s : c.sets) cmd += " --set " + quote(s);
    const Proc s = run(cmd);
    ASSERT_EQ(s.code, 0) << cmd << "\n" << s.err;
    metrics[key] = nlohmann::json::parse(slurp(json))["metrics"];
  }
  const std::vector<std::string> names = {"rms_body_accel_mps2", "rms_wk_body_accel_mps2", "peak_body_accel_mps2",
                                          "peak_z_s_m", "max_susp_travel_m", "peak_tyre_load_ratio",
                                          "peak_f_a_n", "chattering_index", "time_at_force_limit_s"};
  std::size_t compared = 0;
  for (const auto& row : rows) {
    const std::string key = row.table + "|" + row.cells.at("road") + "|" + row.cells.at("controller");
    ASSERT_TRUE(metrics.contains(key)) << key;
    const auto& m = metrics[key];
    for (const auto& n : names) {
      ASSERT_TRUE(row.cells.contains(n)) << key << " " << n;
      const double expected = m.at(n).at("value").get<double>();
      const double shown = std::stod(row.cells.at(n));
      EXPECT_NEAR(shown, expected, 1e-10 * std::fabs(expected) + 1e-14) << key << " " << n;
      ++compared;
    }
    // Ratios to the same road's passive run (shown with 3 significant digits).
    const std::string road_key = row.table + "|" + row.cells.at("road") + "|passive";
    for (const std::string n : {"rms_body_accel_mps2", "peak_z_s_m"}) {
      const std::string shown_ratio = row.cells.at("ratio:" + n);
      ASSERT_TRUE(metrics.contains(road_key)) << road_key;
      const double ref = metrics[road_key].at(n).at("value").get<double>();
      if (ref == 0.0) {
        EXPECT_EQ(shown_ratio, "–") << key << " " << n;
        continue;
      }
      const double exact = m.at(n).at("value").get<double>() / ref;
      EXPECT_NEAR(std::stod(shown_ratio), exact, 5e-3 * std::fabs(exact)) << key << " " << n;
    }
  }
  EXPECT_EQ(compared, shown_rows * names.size());
}

TEST_F(ToolsTest, ReportCheckPassesOnFreshPageAndFailsAfterANumberChanges) {
  const fs::path page = dir_ / "docs" / "results.md";
  const std::string base = quote(kReport) + " --matrix " + quote(kTinyMatrix) + " --out " + quote(page) +
                           " --set duration=0.5 --log-level warn";
  const Proc gen = run(base);
  ASSERT_EQ(gen.code, 0) << gen.err;
  // The figures asked for, linked from the page.
  for (const char* f : {"tiny_bump_z_s.png", "tiny_bump_i_sv.png"}) {
    EXPECT_EQ(png_size(dir_ / "docs" / "figures" / f), (std::pair<std::uint32_t, std::uint32_t>{800, 500})) << f;
    EXPECT_NE(slurp(page).find(std::string("(figures/") + f + ")"), std::string::npos) << f;
  }

  // Fresh: current, whatever the thread count (each Simulator is independent).
  const Proc check = run(base + " --check --jobs 3 --rtol 0");
  EXPECT_EQ(check.code, 0) << check.err;
  EXPECT_NE(check.out.find("is current"), std::string::npos) << check.out;

  // Alter one number: RMS acceleration of the first DSMC row, by 1 %.
  std::string text = slurp(page);
  const auto rows = read_page(text);
  const PageRow* target = nullptr;
  for (const auto& r : rows) {
    if (r.cells.at("controller") == "DSMC paper") {
      target = &r;
      break;
    }
  }
  ASSERT_NE(target, nullptr);
  const std::string old_cell = "| " + target->cells.at("road") + " | DSMC paper | " +
                               target->cells.at("rms_body_accel_mps2") + " |";
  const auto at = text.find(old_cell);
  ASSERT_NE(at, std::string::npos);
  char changed[64];
  std::snprintf(changed, sizeof changed, "%.4g", std::stod(target->cells.at("rms_body_accel_mps2")) * 1.01);
  text.replace(at, old_cell.size(), "| " + target->cells.at("road") + " | DSMC paper | " + changed + " |");
  std::ofstream(page, std::ios::binary) << text;

  const Proc stale = run(base + " --check");
  EXPECT_EQ(stale.code, 1) << stale.out << stale.err;
  EXPECT_NE(stale.err.find("rms_body_accel_mps2"), std::string::npos) << stale.err;
  EXPECT_NE(stale.err.find("DSMC paper"), std::string::npos) << stale.err;
  EXPECT_NE(stale.err.find("is not current"), std::string::npos) << stale.err;
  // --check writes nothing.
  EXPECT_EQ(slurp(page), text);

  // A removed row is a difference too.
  const auto row_start = text.find("| " + target->cells.at("road") + " | DSMC paper |");
  text.erase(row_start, text.find('\n', row_start) - row_start + 1);
  std::ofstream(page, std::ios::binary) << text;
  const Proc missing = run(base + " --check");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("not in the page"), std::string::npos) << missing.err;
}

TEST_F(ToolsTest, ReportRejectsABadMatrixNamingKeyAndFile) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "columns:\n  - {label: passive, overrides: [controller.mode=passive]}\n"
                        "tables:\n  - title: T\n    metrics: [rms_body_accel, no_such_metric]\n"
                        "    rows: []\n    roads:\n      - {label: a|b, scenario: missing.yaml}\n";
  const Proc r = run(quote(kReport) + " --matrix " + quote(bad) + " --out " + quote(dir_ / "r.md"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad.string() + ": tables[0].rows"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_such_metric"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tables[0].roads[0].label"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tables[0].roads[0].scenario"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r.md"));

  // A bad override fails before any run, naming the case.
  const Proc o = run(quote(kReport) + " --matrix " + quote(kTinyMatrix) + " --out " + quote(dir_ / "r.md") +
                    " --set vehicle.no_such_key=1");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("no_such_key"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "r.md"));
}

TEST_F(ToolsTest, ReportCheckWithoutPageFails) {
  const Proc r = run(quote(kReport) + " --matrix " + quote(kTinyMatrix) + " --out " + quote(dir_ / "none.md") +
                    " --set duration=0.5 --check --log-level warn");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("none.md"), std::string::npos) << r.err;
}

}  // namespace

// ---- hil table --------------------------------------------------------------

namespace hil_table {

/// The value printed in `row` (the line starting with the metric's name) at column `col` (0 = first run).
double cell(const std::string& text, const std::string& metric, int col) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(metric + " ", 0) != 0) continue;
    std::istringstream f(line.substr(line.find(']') + 1));
    double v = 0.0;
    for (int i = 0; i <= col; ++i) f >> v;
    return v;
  }
  return std::nan("");
}

}  // namespace hil_table

TEST_F(ToolsTest, TableShowsEachRunAndItsRatioToTheReference) {
  // Two real runs' metrics; the ratio column must equal the quotient of the
  // values hil sim wrote (read back from the JSON here, a second path).
  const std::string a = (dir_ / "a.json").string(), p = (dir_ / "p.json").string();
  sim_csv("a", "fixed", a);
  sim_csv("p", "passive", p);
  const Proc r = run(quote(kTable) + " " + quote(a) + " " + quote(p) + " --label active --label passive");
  ASSERT_EQ(r.code, 0) << r.err;
  auto value = [&](const std::string& file, const std::string& metric) {
    return nlohmann::json::parse(slurp(file))["metrics"][metric]["value"].get<double>();
  };
  for (const char* m : {"rms_body_accel_mps2", "rms_wk_body_accel_mps2", "max_susp_travel_m"}) {
    const double va = value(a, m), vp = value(p, m);
    EXPECT_NEAR(hil_table::cell(r.out, m, 0), va, 1e-3 * std::abs(va)) << m << "\n" << r.out;
    EXPECT_NEAR(hil_table::cell(r.out, m, 1), vp, 1e-3 * std::abs(vp)) << m;
    EXPECT_NEAR(hil_table::cell(r.out, m, 2), va / vp, 1e-3) << m;
  }
  EXPECT_NE(r.out.find("/ passive"), std::string::npos) << r.out;
  // A missing file and a file without metrics are named.
  const Proc missing = run(quote(kTable) + " " + quote(a) + " " + quote((dir_ / "nope.json").string()));
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
  std::ofstream(dir_ / "bad.json") << "{\"label\": 1}";
  const Proc bad = run(quote(kTable) + " " + quote(a) + " " + quote((dir_ / "bad.json").string()));
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
}

TEST_F(ToolsTest, ReportDrawsASweepFigureAndChecksItsSpecification) {
  // A table of two valve sizes against passive on one short road, with the
  // ratio-against-rating figure: the PNG exists at the matrix's size and the
  // page links it; a wrong number of x values and an unknown metric are named.
  const std::string road = kSource + "/configs/scenarios/bump.yaml";
  auto matrix = [&](const std::string& sweep) {
    return "title: Sweep\nreference: passive\nfigure_size: [640, 400]\nfigure_terminal: png\n"
           "columns:\n  - {label: passive, overrides: [controller.mode=passive]}\n"
           "  - {label: small, overrides: [controller.mode=fixed, actuator.spool_stroke=1e-3]}\n"
           "  - {label: default, overrides: [controller.mode=fixed]}\n"
           "tables:\n  - title: Valves\n    ratios: [rms_body_accel]\n    roads:\n"
           "      - {label: bump, scenario: " + road + ", overrides: [road.start_s=0.1]}\n" + sweep;
  };
  const fs::path good = dir_ / "good.yaml";
  std::ofstream(good) << matrix(
      "    sweep_figure: {name: sizes, title: Sizes, metric: rms_body_accel, x_label: L/min, x: [5.4, 38],\n"
      "                   log_x: true, marks: [{label: default, x: 38}]}\n");
  const fs::path page = dir_ / "page.md";
  const Proc r = run(quote(kReport) + " --matrix " + quote(good) + " --out " + quote(page) +
                     " --set duration=0.5 --log-level warn");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path png = dir_ / "figures" / "sizes.png";
  EXPECT_EQ(png_size(png), std::make_pair(std::uint32_t{640}, std::uint32_t{400})) << png;
  EXPECT_NE(slurp(page).find("(figures/sizes.png)"), std::string::npos) << slurp(page);
  EXPECT_FALSE(fs::exists(dir_ / "figures" / "sizes.dat.tmp"));

  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << matrix("    sweep_figure: {name: sizes, metric: no_such_metric, x: [5.4]}\n");
  const Proc b = run(quote(kReport) + " --matrix " + quote(bad) + " --out " + quote(dir_ / "b.md"));
  EXPECT_EQ(b.code, 2) << b.err;
  EXPECT_NE(b.err.find("tables[0].sweep_figure.x"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("tables[0].sweep_figure.metric"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(dir_ / "b.md"));
}
