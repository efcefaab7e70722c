#pragma once
// Helpers of the launcher tests: run a binary of the build (bounded in
// time, output captured), compare files, check /dev/shm.
//
// DDS domains: every TEST its own (ctest runs them in parallel), 200..232:
//   200 Launch.LockstepRunEqualsHilSim        201 Launch.SigintStopsEveryChild
//   202 Launch.KilledChildIsNamedAndSwept     203 Launch.OnFailureRestartsUpToMax
//   204 Launch.NeverRestartFailsNamingIt      205/206 Bridge.LockstepEqualsPlainRig
//   207/208 Bridge.WithSensorNoiseEqualsPlainRig
//   209 Deploy.SingleHostRig                  210 Deploy.MultiHostUdpRigOnLoopback
//   211 Bench.QuickRunReportsEveryFigure
// UDP ports of the DAQ link: 66x0/66x1 per test; discovery server 11830.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil/transport/shm.h"
#include "hil/transport/shm_sweep.h"

namespace hil::launch::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline std::string bin(const std::string& name) { return std::string(HIL_BIN_DIR) + "/" + name; }
inline std::string src(const std::string& rel) { return std::string(HIL_SOURCE_DIR) + "/" + rel; }

/// A fresh directory for one test.
inline fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hil_test_launch_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A child process of the test: its own process group, stdout+stderr into a file.
class Process {
 public:
  Process(const std::vector<std::string>& args, const fs::path& log) : log_(log) {
    std::vector<std::string> a = args;
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fd);
  }
  ~Process() {
    if (pid_ > 0 && !exited_) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const { ::kill(pid_, sig); }

  /// Waits up to `timeout`. @return exit code (128 + N for signal N), or -1 on timeout (then killed)
  int wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    ::kill(-pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    exited_ = true;
    return -1;
  }

  std::string output() const { return read_file(log_); }

  /// Waits until the output contains `text`. @return false on timeout or exit
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
};

struct Result {
  int code = -1;
  std::string output;
};

/// Runs a binary to completion (at most `timeout`, then killed: code -1).
inline Result run(const std::vector<std::string>& args, const fs::path& log, std::chrono::milliseconds timeout = 90s) {
  Process p(args, log);
  Result r;
  r.code = p.wait(timeout);
  r.output = p.output();
  return r;
}

/// PIDs the launcher reported starting ("started <name> (pid N)").
inline std::vector<pid_t> started_pids(const std::string& output) {
  std::vector<pid_t> out;
  std::size_t pos = 0;
  while ((pos = output.find("(pid ", pos)) != std::string::npos) {
    pos += 5;
    out.push_back(static_cast<pid_t>(std::stol(output.substr(pos))));
  }
  return out;
}

inline bool alive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

// File families and ports as hil::transport::ShmSweep names them (its own
// unit tests check those rules); which files are orphans is decided here
// independently of the sweep under test.
inline std::string shm_family(const std::string& f) { return hil::transport::ShmSweep::family_of(f); }
inline long shm_port_of(const std::string& family) { return hil::transport::ShmSweep::port_of_family(family); }
inline std::set<std::string> shm_in_use() { return hil::transport::ShmSweep::in_use("/dev/shm", true); }

/// Remembers the Fast DDS files in /dev/shm at construction; orphans()
/// lists those created since whose family no live process uses (what a
/// killed process leaves behind). Other tests (of other directories too)
/// run in parallel: a port of another domain is theirs and not counted, a
/// family counts as alive while any member is mapped or open (a live port's
/// semaphore file is mapped only while the port is opened or closed), and a
/// file must stay an orphan for a second (a clean shutdown elsewhere unmaps
/// before it unlinks).
class ShmWatch {
 public:
  /// @param domains  the DDS domains of this test (their port files count)
  explicit ShmWatch(std::vector<int> domains) : domains_(std::move(domains)) {
    for (auto& n : hil::transport::fastdds_shm_files()) before_.insert(n);
  }
  std::vector<std::string> orphans() const {
    auto candidates = unused_new();
    if (candidates.empty()) return {};
    std::this_thread::sleep_for(1s);
    const auto again = unused_new();
    const std::set<std::string> still(again.begin(), again.end());
    std::vector<std::string> out;
    for (auto& n : candidates) {
      if (still.count(n) != 0) out.push_back(n);
    }
    return out;
  }

 private:
  bool ours(const std::string& family) const {
    const long port = shm_port_of(family);
    if (port < 0) return true;  // a segment or data-sharing pool: no domain in its name
    for (const int d : domains_) {
      if (port >= 7400 + 250L * d && port < 7400 + 250L * (d + 1)) return true;
    }
    return false;
  }
  std::vector<std::string> unused_new() const {
    std::vector<std::string> fresh;
    for (auto& n : hil::transport::fastdds_shm_files()) {
      if (before_.count(n) == 0 && ours(shm_family(n))) fresh.push_back(n);
    }
    if (fresh.empty()) return {};
    std::set<std::string> busy;
    for (const auto& n : shm_in_use()) busy.insert(shm_family(n));
    std::vector<std::string> out;
    for (auto& n : fresh) {
      if (busy.count(shm_family(n)) == 0 && fs::exists("/dev/shm/" + n)) out.push_back(n);
    }
    return out;
  }

  std::vector<int> domains_;
  std::set<std::string> before_;
};

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace hil::launch::test
