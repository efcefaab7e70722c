#include "shm_sweep.h"

#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "hil/transport/shm.h"

namespace hil::launch {
namespace fs = std::filesystem;

namespace {

void scan_process(const std::string& proc_dir, const std::string& prefix, std::set<std::string>& out) {
  auto consider = [&](const std::string& path) {
    if (path.rfind(prefix, 0) != 0) return;
    std::string name = path.substr(prefix.size());
    if (name.find('/') != std::string::npos) return;
    if (name.ends_with(" (deleted)")) return;  // already unlinked
    if (transport::is_fastdds_shm_name(name)) out.insert(std::move(name));
  };
  std::ifstream maps(proc_dir + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto pos = line.find(prefix);
    if (pos != std::string::npos) consider(line.substr(pos));
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(proc_dir + "/fd", ec)) {
    std::error_code ec2;
    const auto target = fs::read_symlink(e.path(), ec2);
    if (!ec2) consider(target.string());
  }
}

}  // namespace

ShmSweep::ShmSweep(std::string dir) : dir_(std::move(dir)) {
  for (auto& n : transport::fastdds_shm_files(dir_)) snapshot_.insert(std::move(n));
}

std::set<std::string> ShmSweep::used_by(pid_t pid, const std::string& dir) {
  std::set<std::string> out;
  scan_process("/proc/" + std::to_string(pid), dir + "/", out);
  return out;
}

std::set<std::string> ShmSweep::in_use(const std::string& dir) {
  std::set<std::string> out;
  std::error_code ec;
  const std::string self = std::to_string(::getpid());
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || !std::isdigit(static_cast<unsigned char>(n[0]))) continue;
    // Not this process: its participants are deleted by now, but Fast DDS
    // keeps other processes' segments mapped until exit, which is no use.
    if (n == self) continue;
    scan_process(e.path().string(), dir + "/", out);
  }
  return out;
}

void ShmSweep::note_process(pid_t pid) {
  for (auto& n : used_by(pid, dir_)) noted_.insert(std::move(n));
}

std::vector<std::string> ShmSweep::current() const { return transport::fastdds_shm_files(dir_); }

std::vector<std::string> ShmSweep::new_since_snapshot() const {
  std::vector<std::string> out;
  for (auto& n : current()) {
    if (snapshot_.count(n) == 0) out.push_back(n);
  }
  return out;
}

std::vector<std::string> ShmSweep::sweep() {
  // List first, then look for users: a file created after the listing is
  // not a candidate; one listed is held open by its creator from birth.
  std::set<std::string> candidates;
  for (auto& n : current()) {
    if (snapshot_.count(n) == 0 || noted_.count(n) != 0) candidates.insert(n);
  }
  if (candidates.empty()) return {};
  const std::set<std::string> busy = in_use(dir_);
  std::vector<std::string> removed;
  for (const auto& n : candidates) {
    if (busy.count(n) != 0) continue;
    std::error_code ec;
    if (fs::remove(fs::path(dir_) / n, ec)) removed.push_back(n);
  }
  return removed;
}

}  // namespace hil::launch
