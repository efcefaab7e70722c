#include "hil/transport/shm.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string_view>
#include <system_error>

namespace hil::transport {

bool is_fastdds_shm_name(const std::string& n) noexcept {
  const std::string_view v(n);
  return v.starts_with("fastrtps_") || v.starts_with("fast_datasharing_") || v.starts_with("sem.fastrtps_");
}

std::vector<std::string> fastdds_shm_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_fastdds_shm_name(name)) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> fastdds_shm_files_of_this_process() {
  std::set<std::string> names;
  constexpr std::string_view kDir = "/dev/shm/";
  auto consider = [&](std::string_view path) {
    if (!path.starts_with(kDir)) return;
    std::string name(path.substr(kDir.size()));
    if (const auto pos = name.find(" (deleted)"); pos != std::string::npos) return;  // already unlinked
    if (is_fastdds_shm_name(name)) names.insert(std::move(name));
  };
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (const auto pos = line.find(kDir); pos != std::string::npos) consider(std::string_view(line).substr(pos));
  }
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    std::error_code ec2;
    const auto target = std::filesystem::read_symlink(e.path(), ec2);
    if (!ec2) consider(target.string());
  }
  return {names.begin(), names.end()};
}

}  // namespace hil::transport
