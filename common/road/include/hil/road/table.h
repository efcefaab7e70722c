#pragma once
/// @file table.h
/// Measured road: a table of (t, z_r), linearly interpolated.
///
/// CSV format (the only I/O in hil_road, done once at construction):
/// - one row per line: `t,z_r` with t [s] and z_r [m], comma separated,
///   spaces/tabs around fields allowed, `\n` or `\r\n` line ends;
/// - blank lines and lines whose first non-blank character is `#` are ignored;
/// - optional header: the first remaining line is taken as a header if any of
///   its fields is not a number (e.g. `t,z_r`); it must still have 2 fields;
/// - every other line: exactly 2 fields, both finite decimal numbers
///   (std::from_chars syntax, locale independent; "nan"/"inf" are refused);
/// - at least 2 data rows, time strictly increasing.
/// Any violation throws std::invalid_argument "road.file: <path>:<line>: <why>"
/// (line numbers count from 1, comments and blanks included).
///
/// Sampling: for t0 <= t < tN, z_r is interpolated linearly inside the segment
/// [t_i, t_i+1) containing t and ż_r is that segment's slope (at a node, the
/// slope of the segment that starts there). Outside [t0, tN) the end values are
/// held with ż_r = 0 (z_r(t) = z_0 for t < t0, z_N for t >= tN). Binary search,
/// O(log rows), no state: thread-safe.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hil/road/road.h"

namespace hil::road {

class TableRoad final : public Road {
 public:
  /// From rows already in memory; `source` names them in errors and describe().
  /// @throws std::invalid_argument (fewer than 2 rows, sizes differ, non-finite
  ///         values, time not strictly increasing), naming source and row (1-based).
  TableRoad(std::vector<double> t_s, std::vector<double> z_r_m, std::string source);

  RoadPoint sample(double t_s) const override;
  std::string describe() const override;

  std::size_t rows() const { return t_s_.size(); }
  double t_first_s() const { return t_s_.front(); }
  double t_last_s() const { return t_s_.back(); }

 private:
  std::vector<double> t_s_;
  std::vector<double> z_m_;
  std::vector<double> slope_mps_;  ///< per segment, size rows - 1
  std::string source_;
};

/// Parse a CSV road file (format above) and build the road.
/// @throws std::invalid_argument "road.file: <path>[:<line>]: <why>" if the file
///         cannot be read or any check fails.
std::unique_ptr<TableRoad> load_road_table(const std::string& path);

/// The parser on its own: CSV text in, rows out (source names it in errors).
/// @throws std::invalid_argument as load_road_table.
void parse_road_csv(const std::string& text, const std::string& source, std::vector<double>& t_s,
                    std::vector<double>& z_r_m);

}  // namespace hil::road
