#pragma once
/// @file matrix.h
/// The report matrix (configs/report/results.yaml): tables of road cases ×
/// controller columns, each cell one `hil sim` run, and the metrics shown.
/// The file format is documented at the top of configs/report/results.yaml.
///
/// A case's scenario is the road's scenario file with, in this order, the
/// matrix-wide overrides, the road's, the column's and the command line's
/// `--set` applied: exactly `hil sim --config <scenario> --set ...` with the
/// same list, which is how every row of the page can be reproduced.

#include <optional>
#include <utility>
#include <string>
#include <vector>

namespace hil::report {

struct RoadCase {
  std::string label;
  std::string scenario;   ///< as written in the matrix file
  std::string path;       ///< resolved against the matrix file's directory
  std::vector<std::string> overrides;
  std::vector<std::string> omit;  ///< column labels not shown for this road (the reference still runs for ratios)
  bool shows(const std::string& column) const;
};

struct Column {
  std::string label;
  std::vector<std::string> overrides;
};

struct FigureSpec {
  std::string road;                  ///< a road label of the table
  std::string name;                  ///< file prefix: <figures dir>/<name>_<signal>.png
  std::vector<std::string> columns;  ///< column labels drawn (empty = all)
  std::vector<std::string> signals;  ///< hil plot signals (empty = its standard set)
  std::optional<double> t_min_s;
  std::optional<double> t_max_s;
};

/// One metric's ratio to the reference column against a number given per
/// column (e.g. the valve's rated flow), one line per road; vertical marks
/// name chosen points (e.g. the default and the small valve).
struct SweepFigure {
  std::string name;     ///< <figures dir>/<name>.png
  std::string title;
  std::string metric;   ///< canonical metric name
  std::string x_label;
  std::vector<double> x;  ///< one per column other than the reference, in column order
  bool log_x = false;
  std::vector<std::pair<std::string, double>> marks;  ///< label, x
};

struct Table {
  std::string title;        ///< unique in the page; the `## ` heading
  std::string description;  ///< markdown under the heading (may be empty)
  std::vector<RoadCase> roads;
  std::vector<Column> columns;
  std::vector<std::string> metrics;  ///< canonical metric names (e.g. rms_body_accel_mps2)
  std::vector<std::string> ratios;   ///< metrics also shown divided by the reference column's value
  std::string reference;             ///< column label the ratios divide by ("" = no ratios)
  std::vector<FigureSpec> figures;
  std::optional<SweepFigure> sweep_figure;
};

struct Matrix {
  std::string source;  ///< the file
  std::string title = "Results";
  std::string intro;   ///< markdown under the page header
  int figure_width_px = 800;
  int figure_height_px = 500;
  std::string figure_terminal = "auto";  ///< gnuplot terminal of the figures: auto | pngcairo | png
  std::vector<std::string> overrides;  ///< applied to every case
  std::vector<Table> tables;
};

/// The metrics a table shows when the matrix does not say.
const std::vector<std::string>& default_metrics();

/// Canonical metric name for a short or full name ("rms_body_accel" or
/// "rms_body_accel_mps2"); "" if unknown.
std::string canonical_metric(const std::string& name);

/// Every canonical metric name (for messages).
std::vector<std::string> known_metrics();

/// Loads and checks a matrix file: unknown keys, wrong types, duplicate or
/// unknown labels, unknown metrics, '|' in labels are errors.
/// @throws hil::ConfigError listing every problem with its key and the file.
Matrix load_matrix(const std::string& path);

}  // namespace hil::report
