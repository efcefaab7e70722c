#include "hil/transport/shm_sweep.h"

#include <unistd.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "hil/transport/shm.h"

namespace hil::transport {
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

/// Every other process's open files can be read here (/proc/<pid>/fd): not so
/// for another user's processes unless root, nor under hidepid. A sweep of
/// the whole domain that cannot see every process does not run.
bool every_process_visible() {
  std::error_code ec;
  const std::string self = std::to_string(::getpid());
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || !std::isdigit(static_cast<unsigned char>(n[0])) || n == self) continue;
    std::error_code fd_ec;
    fs::directory_iterator fds(e.path() / "fd", fd_ec);
    if (fd_ec && fd_ec != std::errc::no_such_file_or_directory) return false;  // ENOENT: it just exited
  }
  return !ec;
}

/// A file written or created in the last `age` (a process joining the domain
/// right now): not a dead one.
bool recent(const fs::path& p, std::chrono::seconds age) {
  std::error_code ec;
  const auto t = fs::last_write_time(p, ec);
  return ec || fs::file_time_type::clock::now() - t < age;
}

}  // namespace

std::string ShmSweep::family_of(const std::string& name) {
  std::string f = name;
  if (f.rfind("sem.", 0) == 0) f = f.substr(4);
  for (const char* suffix : {"_mutex", "_el", "_sl"}) {
    const std::string s(suffix);
    if (f.size() > s.size() && f.compare(f.size() - s.size(), s.size(), s) == 0) {
      f.resize(f.size() - s.size());
      break;
    }
  }
  return f;
}

long ShmSweep::port_of_family(const std::string& family) {
  static const std::string kPrefix = "fastrtps_port";
  if (family.rfind(kPrefix, 0) != 0 || family.size() == kPrefix.size()) return -1;
  long port = 0;
  for (std::size_t i = kPrefix.size(); i < family.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(family[i]))) return -1;
    port = port * 10 + (family[i] - '0');
  }
  return port;
}

bool ShmSweep::in_domain(const std::string& family) const {
  const long port = port_of_family(family);
  const long base = 7400 + 250L * static_cast<long>(domain_);
  return port >= base && port < base + 250;
}

ShmSweep::ShmSweep(std::uint32_t domain, std::string dir) : domain_(domain), dir_(std::move(dir)) {
  for (auto& n : transport::fastdds_shm_files(dir_)) snapshot_.insert(std::move(n));
}

std::set<std::string> ShmSweep::used_by(pid_t pid, const std::string& dir) {
  std::set<std::string> out;
  scan_process("/proc/" + std::to_string(pid), dir + "/", out);
  return out;
}

std::set<std::string> ShmSweep::in_use(const std::string& dir, bool include_self) {
  std::set<std::string> out;
  std::error_code ec;
  const std::string self = std::to_string(::getpid());
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || !std::isdigit(static_cast<unsigned char>(n[0]))) continue;
    // Not this process: its participants are deleted by now, but Fast DDS
    // keeps other processes' segments mapped until exit, which is no use.
    if (n == self && !include_self) continue;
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

std::vector<std::string> ShmSweep::left_by_children() const {
  std::set<std::string> families;
  for (const auto& n : noted_) families.insert(family_of(n));
  std::vector<std::string> out;
  for (auto& n : current()) {
    if (families.count(family_of(n)) != 0) out.push_back(n);
  }
  return out;
}

std::vector<std::string> ShmSweep::sweep() {
  // List first, then look for users: a file created after the listing is
  // not a candidate; one listed is held open or mapped by its creator from
  // birth (a family's segment or _el lock).
  const std::vector<std::string> now = current();
  std::set<std::string> noted_families;
  for (const auto& n : noted_) noted_families.insert(family_of(n));
  std::set<std::string> candidates;  // families
  for (const auto& n : now) {
    const std::string f = family_of(n);
    const bool is_port = port_of_family(f) >= 0;
    const bool fresh = snapshot_.count(n) == 0;
    if (noted_families.count(f) != 0 || (fresh && (is_port ? in_domain(f) : true))) candidates.insert(f);
  }
  if (candidates.empty()) return {};
  std::set<std::string> busy;
  for (const auto& n : in_use(dir_, own_process_counts_)) busy.insert(family_of(n));
  std::vector<std::string> removed;
  for (const auto& n : now) {
    const std::string f = family_of(n);
    if (candidates.count(f) == 0 || busy.count(f) != 0) continue;
    std::error_code ec;
    if (fs::remove(fs::path(dir_) / n, ec)) removed.push_back(n);
  }
  return removed;
}

std::vector<std::string> ShmSweep::remove_dead_ports() const {
  if (!every_process_visible()) return {};
  const std::vector<std::string> now = current();  // listed before the users are looked for (sweep())
  std::set<std::string> busy;
  for (const auto& n : in_use(dir_, false)) busy.insert(family_of(n));
  for (const auto& n : now) {
    if (recent(fs::path(dir_) / n, std::chrono::seconds(2))) busy.insert(family_of(n));
  }
  std::vector<std::string> removed;
  for (const auto& n : now) {
    const std::string f = family_of(n);
    if (port_of_family(f) < 0 || !in_domain(f) || busy.count(f) != 0) continue;
    std::error_code ec;
    if (fs::remove(fs::path(dir_) / n, ec)) removed.push_back(n);
  }
  return removed;
}

std::vector<std::string> ShmSweep::remove_own_families(const std::string& dir) {
  std::set<std::string> owned;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    std::error_code rec;
    const std::filesystem::path target = std::filesystem::read_symlink(e.path(), rec);
    if (rec || target.parent_path() != std::filesystem::path(dir)) continue;
    const std::string name = target.filename().string();
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "_el") == 0) owned.insert(family_of(name));
  }
  std::vector<std::string> removed;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (owned.count(family_of(name)) == 0) continue;
    std::error_code rec;
    if (std::filesystem::remove(e.path(), rec)) removed.push_back(name);
  }
  return removed;
}

}  // namespace hil::transport
