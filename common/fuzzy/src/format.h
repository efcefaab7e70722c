#pragma once
// Private helpers shared by the library's .cpp files (not installed).

#include <cstdio>
#include <string>

namespace hil::fuzzy::detail {

/// A double as round-trip text ("%.17g"), for problem reports.
inline std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline std::string fmt(std::size_t v) { return std::to_string(v); }

/// "name[a][b]"
inline std::string indexed(const std::string& name, long a, long b) {
  return name + "[" + std::to_string(a) + "][" + std::to_string(b) + "]";
}

}  // namespace hil::fuzzy::detail
