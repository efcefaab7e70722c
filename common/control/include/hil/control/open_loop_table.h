#pragma once
/// @file open_loop_table.h
/// Open-loop valve drive: i_sv(t) from a CSV of `t,i_sv` (spool metres),
/// linearly interpolated, held at the ends. Checks the valve and actuator
/// model on its own, without any controller.

#include <string>
#include <vector>

namespace hil::control {

class OpenLoopTable {
 public:
  /// @throws std::invalid_argument naming file:line on a malformed file
  /// (fewer than 2 rows, non-increasing time, non-finite values).
  explicit OpenLoopTable(const std::string& path);
  /// Linear interpolation at t_s. Runs query it at increasing times: the
  /// interval of the previous query is tried first (same result as a search).
  double i_sv_m(double t_s) const;

 private:
  std::vector<double> t_;
  std::vector<double> v_;
  mutable std::size_t hint_ = 1;  ///< index i of the last interval [t_{i−1}, t_i)
};

}  // namespace hil::control
