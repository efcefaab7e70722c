#pragma once
// Helpers of the multi-process rig tests: start the service binaries as
// child processes (each in its own process group, killed on any failure),
// and check that nothing is left in /dev/shm.
//
// DDS domain ids: every TEST has its own (ctest runs them in parallel):
//   150 Lockstep.FixedEqualsSimBitForBit     151 Lockstep.PassiveEqualsSimBitForBit
//   152 Lockstep.Type2EqualsSimBitForBit     153 Qos.EveryTopicFlowsWithConfiguredQos
//   154 Realtime.InjectedDelayCountsDeadlineMissesAndSafeState
//   155 Realtime.KilledControllerSafeStateThenRestartResumes
//   156 BadSamples.IngestRejectsWithReason   157 BadSamples.ControllersHoldWithReason

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <cstdlib>
#include <dirent.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil/transport/shm.h"

namespace hil::rig::test {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

inline const std::string kBinDir = HIL_BIN_DIR;
inline const std::string kSourceDir = HIL_SOURCE_DIR;
inline std::string source_path(const std::string& rel) { return kSourceDir + "/" + rel; }
inline std::string bin(const std::string& name) { return kBinDir + "/" + name; }

/// A fresh directory for one test's logs and outputs.
inline std::string test_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hil_rig_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Names of the /dev/shm files process `pid` has mapped or open now.
inline std::set<std::string> shm_files_of(pid_t pid) {
  std::set<std::string> out;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto p = line.find("/dev/shm/");
    if (p == std::string::npos) continue;
    std::string name = line.substr(p + 9);
    if (const auto sp = name.find(' '); sp != std::string::npos) name = name.substr(0, sp);
    out.insert(name);
  }
  const std::string fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fd_dir, ec)) {
    std::error_code ec2;
    const fs::path target = fs::read_symlink(e.path(), ec2);
    if (ec2) continue;
    const std::string t = target.string();
    if (t.rfind("/dev/shm/", 0) == 0) out.insert(t.substr(9));
  }
  return out;
}

/// /dev/shm files some live process has mapped or open.
inline std::set<std::string> shm_files_in_use() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    for (auto& f : shm_files_of(static_cast<pid_t>(std::stol(n)))) out.insert(f);
  }
  return out;
}

/// Remembers the Fast DDS files in /dev/shm at construction; leaked() lists
/// those that appeared since and that no live process uses (what a killed
/// process leaves behind). Other engineers' live tests may create files
/// meanwhile: those are in use and not counted.
class ShmWatch {
 public:
  ShmWatch() {
    for (auto& f : transport::fastdds_shm_files()) before_.insert(f);
  }
  std::vector<std::string> leaked() const {
    std::vector<std::string> out;
    const auto files = transport::fastdds_shm_files();
    if (files.empty()) return out;
    const auto used = shm_files_in_use();
    for (const auto& f : files) {
      if (!before_.count(f) && !used.count(f)) out.push_back(f);
    }
    return out;
  }
  /// Removes `files` (the leftovers of a process the test killed on purpose:
  /// what hil launch does after a crash).
  static std::size_t remove(const std::set<std::string>& files) {
    std::size_t n = 0;
    for (const auto& f : files) {
      if (transport::is_fastdds_shm_name(f) && ::unlink(("/dev/shm/" + f).c_str()) == 0) ++n;
    }
    return n;
  }

 private:
  std::set<std::string> before_;
};

/// Child processes of one test. Each child is the leader of its own process
/// group; the destructor SIGKILLs every group still alive, so a failing test
/// never leaves a process behind.
class Children {
 public:
  /// Also samples, every 100 ms, the /dev/shm files the children and this
  /// process use (what they must not leave behind).
  explicit Children(std::string log_dir) : log_dir_(std::move(log_dir)) {
    sampler_ = std::thread([this] {
      while (!stop_sampler_.load()) {
        sample();
        std::this_thread::sleep_for(100ms);
      }
    });
  }
  ~Children() {
    stop_sampler_ = true;
    if (sampler_.joinable()) sampler_.join();
    kill_all();
  }
  /// The /dev/shm files seen in use by a child or this process so far.
  std::set<std::string> used_files() {
    sample();
    std::lock_guard<std::mutex> lock(mutex_);
    return used_;
  }
  /// Every pid started so far (also of children forgotten after a restart).
  std::set<pid_t> pids() {
    std::lock_guard<std::mutex> lock(mutex_);
    return pids_;
  }
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;

  /// fork + exec `exe args...` with stdout+stderr into <log_dir>/<name>.log.
  pid_t start(const std::string& name, const std::string& exe, const std::vector<std::string>& args) {
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string log = log_dir_ + "/" + name + ".log";
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    if (pid > 0) {
      ::setpgid(pid, pid);  // also from the parent: no race with kill_all()
      std::lock_guard<std::mutex> lock(mutex_);
      procs_[name] = {pid, log, false, 0};
      pids_.insert(pid);
    }
    return pid;
  }

  /// Waits for child `name` to exit. @return false on timeout
  bool wait(const std::string& name, std::chrono::milliseconds timeout) {
    Proc& p = proc(name);
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!p.exited) {
      int status = 0;
      const pid_t r = ::waitpid(p.pid, &status, WNOHANG);
      if (r == p.pid) {
        p.exited = true;
        p.status = status;
        break;
      }
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(10ms);
    }
    return true;
  }
  bool wait_all(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    bool ok = true;
    for (auto& [name, p] : procs_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      ok = wait(name, std::max(left, std::chrono::milliseconds(0))) && ok;
    }
    return ok;
  }
  bool exited(const std::string& name) { return proc(name).exited; }
  /// Exit code (or 128 + signal).
  int exit_code(const std::string& name) {
    const Proc& p = proc(name);
    if (WIFEXITED(p.status)) return WEXITSTATUS(p.status);
    if (WIFSIGNALED(p.status)) return 128 + WTERMSIG(p.status);
    return -1;
  }
  pid_t pid(const std::string& name) { return proc(name).pid; }
  void signal(const std::string& name, int sig) { ::kill(proc(name).pid, sig); }
  std::string log(const std::string& name) { return read_file(proc(name).log); }
  /// Forgets an exited child so its name can be started again (a restart).
  void forget(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    procs_.erase(name);
  }
  std::vector<std::string> names() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [n, p] : procs_) out.push_back(n);
    return out;
  }
  /// Every log, for a failure message.
  std::string all_logs() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string out;
    for (const auto& [n, p] : procs_) out += "----- " + n + " -----\n" + read_file(p.log);
    return out;
  }

  /// SIGTERM to every child still running (a clean stop: no /dev/shm
  /// leftovers), up to 3 s, then SIGKILL to the process group of any left.
  void kill_all() {
    std::vector<std::string> alive;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [name, p] : procs_) {
        if (!p.exited) {
          ::kill(p.pid, SIGTERM);
          alive.push_back(name);
        }
      }
    }
    const auto end = std::chrono::steady_clock::now() + 3s;
    for (const auto& name : alive) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      wait(name, std::max(left, std::chrono::milliseconds(0)));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [name, p] : procs_) {
      if (p.exited) continue;
      ::kill(-p.pid, SIGKILL);
      ::kill(p.pid, SIGKILL);
      int status = 0;
      ::waitpid(p.pid, &status, 0);
      p.exited = true;
      p.status = status;
    }
  }

 private:
  struct Proc {
    pid_t pid;
    std::string log;
    bool exited;
    int status;
  };
  Proc& proc(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    return procs_.at(name);
  }
  void sample() {
    std::vector<pid_t> alive;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      alive.assign(pids_.begin(), pids_.end());  // a reaped child's /proc entry is simply gone
    }
    std::set<std::string> seen;
    for (pid_t pid : alive) {
      for (auto& f : shm_files_of(pid)) seen.insert(f);
    }
    for (auto& f : transport::fastdds_shm_files_of_this_process()) seen.insert(f);
    std::lock_guard<std::mutex> lock(mutex_);
    used_.insert(seen.begin(), seen.end());
  }

  std::string log_dir_;
  std::mutex mutex_;
  std::map<std::string, Proc> procs_;  // std::map: references stay valid while others are added
  std::set<std::string> used_;
  std::set<pid_t> pids_;
  std::atomic<bool> stop_sampler_{false};
  std::thread sampler_;
};

/// The pid (low 16 bits) a data-sharing file name carries: its writer's GUID
/// prefix is vendor(2) host(2) pid(2, little endian) ...; -1 if not one.
inline long datasharing_pid16(const std::string& f) {
  static const std::string prefix = "fast_datasharing_";
  if (f.rfind(prefix, 0) != 0) return -1;
  unsigned b[6] = {};
  if (std::sscanf(f.c_str() + prefix.size(), "%2x.%2x.%2x.%2x.%2x.%2x", &b[0], &b[1], &b[2], &b[3], &b[4], &b[5]) != 6) {
    return -1;
  }
  return static_cast<long>(b[4] | (b[5] << 8));
}

/// The five services of a rig, each with --rig and the same --set list.
inline const std::vector<std::pair<std::string, std::string>>& services() {
  static const std::vector<std::pair<std::string, std::string>> s{
      {"ingest", "hil-ingest"},
      {"force_controller", "hil-force-controller"},
      {"valve_controller", "hil-valve-controller"},
      {"tuner", "hil-tuner"},
      {"plant", "hil-plant"},
  };
  return s;
}

inline std::vector<std::string> service_args(const std::string& rig, const std::vector<std::string>& sets,
                                             const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a{"--rig", rig};
  for (const auto& s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

inline bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace hil::rig::test
