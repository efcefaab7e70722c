#pragma once
/// @file sweep_figure.h
/// Draws a SweepFigure (matrix.h): y[road][point] against x[point], one line
/// per road, the marks as labelled vertical lines, one PNG through gnuplot.

#include <string>
#include <vector>

#include "matrix.h"

namespace hil::report {

/// Writes <out_dir>/<figure.name>.png and returns its path.
/// @throws std::runtime_error naming gnuplot's complaint (or its absence).
/// `reference`: the label of the column the ratios divide by (the y axis says so).
std::string write_sweep_figure(const SweepFigure& figure, const std::string& reference,
                               const std::vector<std::string>& roads,
                               const std::vector<std::vector<double>>& y, const std::string& out_dir, int width_px,
                               int height_px, const std::string& terminal);

}  // namespace hil::report
