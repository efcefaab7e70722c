#include "hil/control/open_loop_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace hil::control {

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
  // i = first index with t_i > t_s (upper_bound), from the last query's interval when it still holds.
  std::size_t i = hint_;
  const auto holds = [&](std::size_t j) { return j < t_.size() && t_[j - 1] <= t_s && t_s < t_[j]; };
  if (!holds(i)) {
    if (holds(i + 1)) {
      ++i;
    } else {
      i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin());
    }
    hint_ = i;
  }
  const double w = (t_s - t_[i - 1]) / (t_[i] - t_[i - 1]);
  return v_[i - 1] + w * (v_[i] - v_[i - 1]);
}

}  // namespace hil::control
