#include "hil/fuzzy/problem.h"

namespace hil::fuzzy {

std::string describe(const std::vector<Problem>& problems) {
  // A broken weights file can produce thousands of entries; the first few are
  // what a human needs, the count says how bad it is.
  constexpr std::size_t kShown = 20;
  std::string out;
  for (std::size_t i = 0; i < problems.size() && i < kShown; ++i) {
    if (i > 0) out += "; ";
    out += problems[i].key;
    out += " = ";
    out += problems[i].value;
    out += ": ";
    out += problems[i].why;
  }
  if (problems.size() > kShown) {
    out += "; ... and " + std::to_string(problems.size() - kShown) + " more";
  }
  return out;
}

}  // namespace hil::fuzzy
