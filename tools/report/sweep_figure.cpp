#include "sweep_figure.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "process.h"

namespace hil::report {
namespace {

namespace fs = std::filesystem;

/// A gnuplot single-quoted string ('' is a quote inside it).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string write_sweep_figure(const SweepFigure& f, const std::string& reference, const std::vector<std::string>& roads,
                               const std::vector<std::vector<double>>& y, const std::string& out_dir, int width_px,
                               int height_px, const std::string& terminal) {
  fs::create_directories(out_dir);
  const fs::path png = fs::path(out_dir) / (f.name + ".png");
  const fs::path data = fs::path(out_dir) / (f.name + ".dat.tmp");
  const fs::path script = fs::path(out_dir) / (f.name + ".gp.tmp");
  {
    // One gnuplot data block per road (blank-line separated: `index i`).
    std::ofstream d(data);
    d.precision(17);
    for (std::size_t r = 0; r < roads.size(); ++r) {
      for (std::size_t i = 0; i < f.x.size() && i < y[r].size(); ++i) d << f.x[i] << " " << y[r][i] << "\n";
      d << "\n\n";
    }
  }
  const std::string size = std::to_string(width_px) + "," + std::to_string(height_px);
  std::string s;
  const std::string cairo = "set terminal pngcairo size " + size + " enhanced font 'DejaVu Sans,10'\n";
  const std::string gd = "set terminal png size " + size + " enhanced\n";
  if (terminal == "pngcairo") {
    s += cairo;
  } else if (terminal == "png") {
    s += gd;
  } else {
    s += "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  " + cairo + "} else {\n  " + gd + "}\n";
  }
  s += "set output " + quoted(png.string()) + "\n";
  s += "set title " + quoted(f.title) + " noenhanced\n";
  s += "set xlabel " + quoted(f.x_label) + " noenhanced\nset ylabel " + quoted(f.metric + " / " + reference) +
       " noenhanced\n";
  s += "set grid\nset key below maxrows 3\nset offsets graph 0.05, graph 0.05, graph 0.05, 0\n";
  if (f.log_x) s += "set logscale x\n";
  for (std::size_t i = 0; i < f.marks.size(); ++i) {
    const std::string x = std::to_string(f.marks[i].second);
    s += "set arrow " + std::to_string(i + 1) + " from " + x + ", graph 0 to " + x +
         ", graph 1 nohead dashtype 2 lc rgb 'gray40'\n";
    s += "set label " + std::to_string(i + 1) + " " + quoted(f.marks[i].first) + " at " + x +
         ", graph 0.97 rotate by 90 right offset -0.8,0 tc rgb 'gray30'\n";
  }
  // The reference itself (ratio 1): above the line is worse than it.
  s += "set arrow " + std::to_string(f.marks.size() + 1) +
       " from graph 0, first 1 to graph 1, first 1 nohead lc rgb 'black' lw 1\n";
  s += "plot ";
  for (std::size_t r = 0; r < roads.size(); ++r) {
    if (r > 0) s += ", \\\n     ";
    s += quoted(data.string()) + " index " + std::to_string(r) + " using 1:2 with linespoints lw 2 title " +
         quoted(roads[r]) + " noenhanced";
  }
  s += "\n";
  std::ofstream(script) << s;
  const plot::ProcessResult pr = plot::run_process({"gnuplot", script.string()}, true);
  fs::remove(data);
  fs::remove(script);
  if (!pr.started) throw std::runtime_error("gnuplot not found: install gnuplot-nox (tools/install-deps.sh)");
  if (!pr.ok()) throw std::runtime_error("gnuplot failed on " + png.string() + ": " + pr.output);
  return png.string();
}

}  // namespace hil::report
