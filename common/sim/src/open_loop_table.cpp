#include "hil/sim/open_loop_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace hil::sim {

OpenLoopTable::OpenLoopTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open open-loop table");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    char* end = nullptr;
    const double t = std::strtod(line.c_str(), &end);
    if (end == line.c_str()) {
      if (t_.empty() && line_no == 1) continue;  // header row
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": expected t,i_sv");
    }
    if (*end != ',') throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": expected t,i_sv");
    const char* second = end + 1;
    const double v = std::strtod(second, &end);
    if (end == second || !std::isfinite(t) || !std::isfinite(v)) {
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": values must be finite numbers");
    }
    if (!t_.empty() && !(t > t_.back())) {
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": time must increase strictly");
    }
    t_.push_back(t);
    v_.push_back(v);
  }
  if (t_.size() < 2) throw std::invalid_argument(path + ": open-loop table needs at least 2 rows");
}

double OpenLoopTable::i_sv_m(double t_s) const {
  if (t_s <= t_.front()) return v_.front();
  if (t_s >= t_.back()) return v_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t_s);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin());
  const double w = (t_s - t_[i - 1]) / (t_[i] - t_[i - 1]);
  return v_[i - 1] + w * (v_[i] - v_[i - 1]);
}

}  // namespace hil::sim
