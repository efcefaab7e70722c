#pragma once
/// @file problems.h
/// Validation results shared by every parameter struct: each `validate()`
/// returns every problem it finds (not just the first), so a user fixing a
/// config sees the whole list at once.

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hil {

/// One thing wrong with a parameter: which key, what value, and why.
struct Problem {
  std::string key;    ///< dotted config key, e.g. "vehicle.m_s"
  std::string value;  ///< the offending value as text
  std::string why;    ///< what is wrong, e.g. "must be > 0"
};

using Problems = std::vector<Problem>;

/// Appends a problem when `ok` is false.
inline void require(Problems& out, bool ok, std::string key, double value, std::string why) {
  if (!ok) {
    std::ostringstream v;
    v.precision(17);
    v << value;
    out.push_back({std::move(key), v.str(), std::move(why)});
  }
}

/// Formats problems one per line, prefixed by `where` (a file name, a topic).
inline std::string format_problems(const Problems& problems, const std::string& where) {
  std::ostringstream os;
  for (const auto& p : problems) {
    os << where << ": " << p.key << " = " << p.value << ": " << p.why << "\n";
  }
  return os.str();
}

/// Thrown when configuration or user input is invalid; carries every problem.
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(const Problems& problems, const std::string& where)
      : std::invalid_argument(format_problems(problems, where)), problems_(problems) {}
  explicit ConfigError(const std::string& message) : std::invalid_argument(message) {}
  const Problems& problems() const { return problems_; }

 private:
  Problems problems_;
};

/// Throws ConfigError if there is any problem.
inline void throw_if_any(const Problems& problems, const std::string& where) {
  if (!problems.empty()) throw ConfigError(problems, where);
}

}  // namespace hil
