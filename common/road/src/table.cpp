// Measured road table: CSV parser, checks and linear interpolation (see table.h).
#include "hil/road/table.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace hil::road {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

/// Parses a complete decimal number; false if the text is anything else.
bool to_double(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size();
}

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw std::invalid_argument("road.file: " + where + ": " + why);
}

}  // namespace

void parse_road_csv(const std::string& text, const std::string& source, std::vector<double>& t_s,
                    std::vector<double>& z_r_m) {
  t_s.clear();
  z_r_m.clear();
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool first_content = true;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, end - pos));
    ++line_no;
    pos = end + 1;
    if (line.empty() || line.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    const std::string where = source + ":" + std::to_string(line_no);
    const std::size_t comma = line.find(',');
    if (comma == std::string_view::npos) {
      fail(where, "expected 2 comma-separated fields t,z_r, found 1");
    }
    if (line.find(',', comma + 1) != std::string_view::npos) {
      const auto fields = 1 + static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
      fail(where, "expected 2 comma-separated fields t,z_r, found " + std::to_string(fields));
    }
    const std::string_view f_t = trim(line.substr(0, comma));
    const std::string_view f_z = trim(line.substr(comma + 1));
    double t = 0.0;
    double z = 0.0;
    const bool ok_t = to_double(f_t, t);
    const bool ok_z = to_double(f_z, z);
    if (first_content) {
      first_content = false;
      if (!ok_t || !ok_z) {  // header line
        if (end == text.size()) break;
        continue;
      }
    }
    if (!ok_t) fail(where, "time '" + std::string(f_t) + "' is not a number");
    if (!ok_z) fail(where, "z_r '" + std::string(f_z) + "' is not a number");
    if (!std::isfinite(t)) fail(where, "time '" + std::string(f_t) + "' is not finite");
    if (!std::isfinite(z)) fail(where, "z_r '" + std::string(f_z) + "' is not finite");
    if (!t_s.empty() && !(t > t_s.back())) {
      fail(where, "time " + format_value(t) + " s is not greater than the previous row's " +
                      format_value(t_s.back()) + " s (time must be strictly increasing)");
    }
    t_s.push_back(t);
    z_r_m.push_back(z);
    if (end == text.size()) break;
  }
  if (t_s.size() < 2) {
    fail(source, "needs at least 2 data rows t,z_r, found " + std::to_string(t_s.size()));
  }
}

TableRoad::TableRoad(std::vector<double> t_s, std::vector<double> z_r_m, std::string source)
    : t_s_(std::move(t_s)), z_m_(std::move(z_r_m)), source_(std::move(source)) {
  if (t_s_.size() != z_m_.size()) {
    fail(source_, "t and z_r have different lengths (" + std::to_string(t_s_.size()) + " and " +
                      std::to_string(z_m_.size()) + ")");
  }
  if (t_s_.size() < 2) {
    fail(source_, "needs at least 2 data rows t,z_r, found " + std::to_string(t_s_.size()));
  }
  for (std::size_t i = 0; i < t_s_.size(); ++i) {
    const std::string where = source_ + ": row " + std::to_string(i + 1);
    if (!std::isfinite(t_s_[i])) fail(where, "time " + format_value(t_s_[i]) + " is not finite");
    if (!std::isfinite(z_m_[i])) fail(where, "z_r " + format_value(z_m_[i]) + " is not finite");
    if (i > 0 && !(t_s_[i] > t_s_[i - 1])) {
      fail(where, "time " + format_value(t_s_[i]) + " s is not greater than the previous row's " +
                      format_value(t_s_[i - 1]) + " s (time must be strictly increasing)");
    }
  }
  slope_mps_.resize(t_s_.size() - 1);
  for (std::size_t i = 0; i + 1 < t_s_.size(); ++i) {
    slope_mps_[i] = (z_m_[i + 1] - z_m_[i]) / (t_s_[i + 1] - t_s_[i]);
  }
}

RoadPoint TableRoad::sample(double t_s) const {
  if (!(t_s >= t_s_.front())) return {z_m_.front(), 0.0};  // before the table (or NaN)
  if (t_s >= t_s_.back()) return {z_m_.back(), 0.0};
  // Segment i with t_i <= t < t_{i+1}.
  const auto it = std::upper_bound(t_s_.begin(), t_s_.end(), t_s);
  const auto i = static_cast<std::size_t>(it - t_s_.begin()) - 1;
  return {z_m_[i] + slope_mps_[i] * (t_s - t_s_[i]), slope_mps_[i]};
}

std::string TableRoad::describe() const {
  return "table " + source_ + " (" + std::to_string(t_s_.size()) + " rows, t = " +
         format_value(t_s_.front()) + " to " + format_value(t_s_.back()) + " s)";
}

std::unique_ptr<TableRoad> load_road_table(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a road table (a CSV file t,z_r)");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) fail(path, "read error");
  std::vector<double> t;
  std::vector<double> z;
  parse_road_csv(buf.str(), path, t, z);
  return std::make_unique<TableRoad>(std::move(t), std::move(z), path);
}

}  // namespace hil::road
