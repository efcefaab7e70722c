#include "hil/rig/rig_identity.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <random>

#include "hil/core/problems.h"

namespace hil::rig {

std::uint64_t new_rig_id() {
  std::random_device rd;
  std::uint64_t id = (std::uint64_t{rd()} << 32) ^ rd();
  id ^= static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  id ^= static_cast<std::uint64_t>(::getpid()) << 17;
  return id == 0 ? 1 : id;
}

std::string rig_id_text(std::uint64_t id) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, id >>= 4) s[static_cast<std::size_t>(i)] = kHex[id & 15];
  return s;
}

std::uint64_t rig_id_from_environment() {
  const char* v = std::getenv(kRigIdEnvironment);
  if (v == nullptr || *v == '\0') return 0;
  std::uint64_t id = 0;
  const char* end = v + std::strlen(v);
  const auto r = std::from_chars(v, end, id, 16);
  if (r.ec != std::errc{} || r.ptr != end || end - v > 16) {
    throw ConfigError(std::string(kRigIdEnvironment) + " = '" + v + "': not a rig id (1 to 16 hex digits)");
  }
  return id;
}

}  // namespace hil::rig
