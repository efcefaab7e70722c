// Road parameters: validation, the key table, text setters and the factory.
#include "hil/road/road.h"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "hil/road/iso8608.h"
#include "hil/road/profiles.h"
#include "hil/road/table.h"

namespace hil::road {

void Road::sample_substeps(const SubstepGrid& grid, int k_first, int count, RoadPoint* mid, RoadPoint* end) const {
  for (int j = 0; j < count; ++j) {
    mid[j] = sample(grid.mid_s(k_first + j));
    end[j] = sample(grid.end_s(k_first + j));
  }
}

namespace {

constexpr std::array<std::string_view, 6> kTypeNames = {"paper1", "step", "bump",
                                                        "sine",   "iso8608", "table"};

void check_finite(std::vector<Problem>& out, std::string_view key, double v) {
  if (!std::isfinite(v)) out.push_back({std::string(key), format_value(v), "must be finite"});
}

void check_range(std::vector<Problem>& out, std::string_view key, double v, double lo,
                 double hi, bool lo_open, std::string_view why) {
  if (!std::isfinite(v)) {
    out.push_back({std::string(key), format_value(v), "must be finite"});
    return;
  }
  const bool below = lo_open ? !(v > lo) : !(v >= lo);
  if (below || v > hi) out.push_back({std::string(key), format_value(v), std::string(why)});
}

double parse_double(std::string_view key, std::string_view text) {
  // Trim surrounding blanks; refuse anything but a complete number.
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) {
    throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                                "' is not a number");
  }
  return v;
}

std::uint64_t parse_u64(std::string_view key, std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) {
    throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                                "' is not an unsigned 64-bit integer");
  }
  return v;
}

std::string join_keys(const std::vector<std::string>& keys) {
  if (keys.empty()) return "none";
  std::string s;
  for (const auto& k : keys) {
    if (!s.empty()) s += ", ";
    s += k;
  }
  return s;
}

}  // namespace

std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

void throw_if_problems(const std::vector<Problem>& problems, std::string_view what) {
  if (problems.empty()) return;
  std::string msg(what);
  msg += ": ";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i > 0) msg += "; ";
    msg += problems[i].key + " = " + problems[i].value + ": " + problems[i].why;
  }
  throw std::invalid_argument(msg);
}

std::string_view to_string(RoadType type) { return kTypeNames.at(static_cast<std::size_t>(type)); }

RoadType parse_road_type(std::string_view name) {
  for (std::size_t i = 0; i < kTypeNames.size(); ++i) {
    if (kTypeNames[i] == name) return static_cast<RoadType>(i);
  }
  throw std::invalid_argument("road.type: unknown road type '" + std::string(name) +
                              "' (expected paper1, step, bump, sine, iso8608 or table)");
}

std::vector<Problem> StepParams::validate() const {
  std::vector<Problem> out;
  check_range(out, "road.height_m", height_m, -1.0, 1.0, false, "must be within [-1, 1] m");
  check_range(out, "road.start_s", start_s, 0.0, 1e9, false, "must be >= 0 s");
  return out;
}

std::vector<Problem> BumpParams::validate() const {
  std::vector<Problem> out;
  check_range(out, "road.height_m", height_m, -1.0, 1.0, false, "must be within [-1, 1] m");
  check_range(out, "road.length_s", length_s, 0.0, 1e9, true, "must be > 0 s");
  check_range(out, "road.start_s", start_s, 0.0, 1e9, false, "must be >= 0 s");
  return out;
}

std::vector<Problem> SineParams::validate() const {
  std::vector<Problem> out;
  check_range(out, "road.amplitude_m", amplitude_m, -1.0, 1.0, false,
              "must be within [-1, 1] m");
  check_range(out, "road.frequency_hz", frequency_hz, 0.0, 1000.0, true,
              "must be within (0, 1000] Hz");
  check_finite(out, "road.phase_rad", phase_rad);
  check_range(out, "road.start_s", start_s, 0.0, 1e9, false, "must be >= 0 s");
  return out;
}

std::vector<Problem> Iso8608Params::validate() const {
  std::vector<Problem> out;
  if (iso_class < 'A' || iso_class > 'H') {
    out.push_back({"road.iso_class", std::string(1, iso_class), "must be one of A..H"});
  }
  check_range(out, "road.speed_mps", speed_mps, 0.0, 100.0, true,
              "must be within (0, 100] m/s");
  check_range(out, "road.duration_s", duration_s, 0.0, 1e9, true, "must be > 0 s");
  if (std::isfinite(speed_mps) && std::isfinite(duration_s) && speed_mps > 0.0 &&
      duration_s > 0.0 && speed_mps * duration_s > kIsoMaxPeriodM) {
    out.push_back({"road.duration_s", format_value(duration_s),
                   "speed_mps * duration_s must be <= 100 km (the profile is tabulated)"});
  }
  check_range(out, "road.fade_in_s", fade_in_s, 0.0, std::isfinite(duration_s) ? duration_s : 0.0,
              false, "must be within [0, duration_s] s");
  return out;
}

std::vector<Problem> TableParams::validate() const {
  std::vector<Problem> out;
  if (file.empty()) out.push_back({"road.file", "", "a CSV file of t,z_r is required"});
  return out;
}

std::vector<Problem> RoadParams::validate() const {
  switch (type) {
    case RoadType::paper1: return paper1.validate();
    case RoadType::step: return step.validate();
    case RoadType::bump: return bump.validate();
    case RoadType::sine: return sine.validate();
    case RoadType::iso8608: return iso8608.validate();
    case RoadType::table: return table.validate();
  }
  return {{"road.type", std::to_string(static_cast<int>(type)), "unknown road type"}};
}

std::vector<std::string> road_param_keys(RoadType type) {
  switch (type) {
    case RoadType::paper1: return {};
    case RoadType::step: return {"road.height_m", "road.start_s"};
    case RoadType::bump: return {"road.height_m", "road.length_s", "road.start_s"};
    case RoadType::sine:
      return {"road.amplitude_m", "road.frequency_hz", "road.phase_rad", "road.start_s"};
    case RoadType::iso8608:
      return {"road.iso_class", "road.speed_mps", "road.speed_kmh", "road.seed",
              "road.duration_s", "road.fade_in_s"};
    case RoadType::table: return {"road.file"};
  }
  return {};
}

void set_road_param(RoadParams& params, std::string_view key, std::string_view value) {
  if (key == "road.type") {
    params.type = parse_road_type(value);
    return;
  }
  auto unknown = [&]() {
    return std::invalid_argument(std::string(key) + ": not a parameter of road type '" +
                                 std::string(to_string(params.type)) +
                                 "' (its keys: " + join_keys(road_param_keys(params.type)) + ")");
  };
  switch (params.type) {
    case RoadType::paper1: throw unknown();
    case RoadType::step:
      if (key == "road.height_m") {
        params.step.height_m = parse_double(key, value);
      } else if (key == "road.start_s") {
        params.step.start_s = parse_double(key, value);
      } else {
        throw unknown();
      }
      return;
    case RoadType::bump:
      if (key == "road.height_m") {
        params.bump.height_m = parse_double(key, value);
      } else if (key == "road.length_s") {
        params.bump.length_s = parse_double(key, value);
      } else if (key == "road.start_s") {
        params.bump.start_s = parse_double(key, value);
      } else {
        throw unknown();
      }
      return;
    case RoadType::sine:
      if (key == "road.amplitude_m") {
        params.sine.amplitude_m = parse_double(key, value);
      } else if (key == "road.frequency_hz") {
        params.sine.frequency_hz = parse_double(key, value);
      } else if (key == "road.phase_rad") {
        params.sine.phase_rad = parse_double(key, value);
      } else if (key == "road.start_s") {
        params.sine.start_s = parse_double(key, value);
      } else {
        throw unknown();
      }
      return;
    case RoadType::iso8608:
      if (key == "road.iso_class") {
        std::string_view v = value;
        while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
        while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
        if (v.size() != 1 || v[0] < 'A' || v[0] > 'H') {
          throw std::invalid_argument(std::string(key) + ": '" + std::string(value) +
                                      "' is not an ISO 8608 class A..H");
        }
        params.iso8608.iso_class = v[0];
      } else if (key == "road.speed_mps") {
        params.iso8608.speed_mps = parse_double(key, value);
      } else if (key == "road.speed_kmh") {
        params.iso8608.speed_mps = parse_double(key, value) / 3.6;
      } else if (key == "road.seed") {
        params.iso8608.seed = parse_u64(key, value);
      } else if (key == "road.duration_s") {
        params.iso8608.duration_s = parse_double(key, value);
      } else if (key == "road.fade_in_s") {
        params.iso8608.fade_in_s = parse_double(key, value);
      } else {
        throw unknown();
      }
      return;
    case RoadType::table:
      if (key == "road.file") {
        params.table.file = std::string(value);
      } else {
        throw unknown();
      }
      return;
  }
  throw unknown();
}

std::unique_ptr<Road> make_road(const RoadParams& params) {
  throw_if_problems(params.validate(), "invalid road parameters");
  switch (params.type) {
    case RoadType::paper1: return std::make_unique<Paper1Road>();
    case RoadType::step: return std::make_unique<StepRoad>(params.step);
    case RoadType::bump: return std::make_unique<BumpRoad>(params.bump);
    case RoadType::sine: return std::make_unique<SineRoad>(params.sine);
    case RoadType::iso8608: return std::make_unique<Iso8608Road>(params.iso8608);
    case RoadType::table: return load_road_table(params.table.file);
  }
  throw std::invalid_argument("road.type: unknown road type");
}

}  // namespace hil::road
