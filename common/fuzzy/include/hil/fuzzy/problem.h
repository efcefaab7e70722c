#pragma once
/// @file problem.h
/// One configuration problem, as every `validate()` of hil_fuzzy reports it.
///
/// Configuration code collects all problems before refusing to start, so the
/// user fixes a file in one pass instead of one error per run.

#include <string>
#include <vector>

namespace hil::fuzzy {

/// A rejected setting: which key, the offending value (as text), and why.
struct Problem {
  std::string key;    ///< dotted path of the setting, e.g. "gain_ranges.lambda1.lo"
  std::string value;  ///< the value found, formatted for a human
  std::string why;    ///< what is wrong and what is expected
};

/// Joins problems into one message ("key = value: why; ...") for an exception.
std::string describe(const std::vector<Problem>& problems);

}  // namespace hil::fuzzy
