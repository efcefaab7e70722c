#pragma once
/// @file figures.h
/// The figures of `hil plot`: one PNG per signal, like the paper's figures
/// 6-15 (road, body displacement, velocity, acceleration, control signal),
/// plus actuator force and suspension travel; several runs overlaid.
///
/// Rendering is gnuplot's (pngcairo when the installed gnuplot has it, else
/// its png terminal). The data reach gnuplot through files in a private
/// temporary directory that is removed before write_figures returns, on
/// success and on error alike.
///
/// Tool-side code shared by `hil plot` and `hil report` (figures for
/// docs/results.md); it would move to common/ if a third user appears.

#include <optional>
#include <string>
#include <vector>

#include "hil/run/run_csv.h"
#include "hil/run/run_row.h"

namespace hil::plot {

/// One run to draw.
struct Run {
  std::string label;    ///< legend text (any characters; shown literally)
  std::string source;   ///< where it came from (a file name), used in error messages
  run::CsvTable table;  ///< run CSV columns (see hil/run/run_row.h); `t` is required
};

struct PlotOptions {
  std::string out_dir;                  ///< created if missing
  std::string prefix;                   ///< file names: <out_dir>/<prefix><signal>.png
  std::string title;                    ///< prepended to every figure title ("" = none)
  std::vector<std::string> signals;     ///< empty = standard_signals()
  std::optional<double> t_min_s;        ///< time window [s]; rows outside are not drawn
  std::optional<double> t_max_s;
  int width_px = 800;                   ///< 100..4000
  int height_px = 500;                  ///< 100..4000
  std::string terminal = "auto";        ///< auto (pngcairo if available, else png) | pngcairo | png
  std::string gnuplot = "gnuplot";      ///< program (PATH lookup when it has no '/')
};

/// road, z_s, dz_s, ddz_s, i_sv, force, travel.
const std::vector<std::string>& standard_signals();

/// One line per signal for --help texts.
std::string signals_help();

/// A run table built from rows in memory (the columns of a run CSV).
run::CsvTable table_from_rows(const std::vector<run::RunRow>& rows);

/// Loads a run CSV for plotting. @throws std::invalid_argument naming the
/// file if it is missing, unreadable or malformed.
Run load_run(const std::string& path, const std::string& label);

/// Writes one PNG per signal and returns their paths, in signal order.
/// A signal is a standard one or the name of any column all runs have.
/// @throws std::invalid_argument naming the run and column on bad input
///   (missing column, unknown signal, empty time window, bad options);
/// @throws std::runtime_error if gnuplot is missing or fails (with its message).
std::vector<std::string> write_figures(const std::vector<Run>& runs, const PlotOptions& options);

}  // namespace hil::plot
