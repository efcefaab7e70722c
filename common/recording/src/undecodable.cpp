#include "hil/recording/undecodable.h"

namespace hil::recording {

std::string UndecodableLog::summary() const {
  constexpr std::size_t kShown = 5;
  std::string s;
  for (const auto& [topic, ids] : ids_) {
    if (!s.empty()) s += "; ";
    s += topic + ": " + std::to_string(ids.size()) + " (message id" + (ids.size() > 1 ? "s " : " ");
    std::size_t k = 0;
    for (const auto id : ids) {
      if (k == kShown) {
        s += ", …";
        break;
      }
      s += (k++ == 0 ? "" : ", ") + std::to_string(id);
    }
    s += ")";
  }
  return s;
}

}  // namespace hil::recording
