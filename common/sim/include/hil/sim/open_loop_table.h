#pragma once
/// @file open_loop_table.h
/// Open-loop valve drive: i_sv(t) from a CSV of `t,i_sv` (spool metres),
/// linearly interpolated, held at the ends. Checks the valve and actuator
/// model on its own, without any controller.

#include <string>
#include <vector>

namespace hil::sim {

class OpenLoopTable {
 public:
  /// @throws std::invalid_argument naming file:line on a malformed file
  /// (fewer than 2 rows, non-increasing time, non-finite values).
  explicit OpenLoopTable(const std::string& path);
  double i_sv_m(double t_s) const;

 private:
  std::vector<double> t_;
  std::vector<double> v_;
};

}  // namespace hil::sim
