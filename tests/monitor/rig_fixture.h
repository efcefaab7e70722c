#pragma once
// Helpers of the monitor's multi-process tests: start the rig's five services
// (tests/monitor/rigs/realtime_loopback.yaml, loopback only, one DDS domain
// per test) and hil-monitor as children of the test, bounded in time; kill
// them all at the end; remove what a SIGKILLed child left in /dev/shm and
// assert nothing of ours is left there. Also used by bench/monitor.
//
// DDS domains (ctest runs every TEST in parallel), 170..179 (ids above 232 do not exist in Fast DDS's port mapping):
//   171/172 MonitorRig.InjectedDelayShowsOnItsTopicsAndInTheLoop (healthy / delayed)
//   173 MonitorRig.SigkilledProcessShowsLivelinessLost
//   174 MonitorPage.TablesAndChartsUpdate
//   170 MonitorEmptyDomain.SnapshotAndSummaryMatchTheSchema (test_monitor_unit)
//   175 bench/monitor (bench_monitor)

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/transport/shm_sweep.h"

namespace hil::monitor::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Json = nlohmann::json;

inline std::string bin(const std::string& name) { return std::string(HIL_BIN_DIR) + "/" + name; }
inline std::string src(const std::string& rel) { return std::string(HIL_SOURCE_DIR) + "/" + rel; }
inline std::string rig_file() { return src("tests/monitor/rigs/realtime_loopback.yaml"); }

inline std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// A child of the test: own process group, stdout and stderr to files.
class Child {
 public:
  Child(std::vector<std::string> args, const fs::path& out, const fs::path& err) : out_(out), err_(err) {
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::dup2(fo, STDOUT_FILENO);
      ::dup2(fe, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fo);
    ::close(fe);
  }
  ~Child() { kill_now(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool exited() const { return exited_; }
  int code() const { return code_; }
  std::string out() const { return read_file(out_); }
  std::string err() const { return read_file(err_); }

  /// @return exit code (128+N for signal N), or -1 on timeout (then SIGKILLed)
  int wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!exited_ && std::chrono::steady_clock::now() < until) {
      poll();
      if (!exited_) std::this_thread::sleep_for(10ms);
    }
    if (!exited_) {
      kill_now();
      return -1;
    }
    return code_;
  }
  bool poll() {
    if (exited_ || pid_ <= 0) return exited_;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      code_ = WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
    }
    return exited_;
  }
  void signal(int sig) {
    if (!exited_ && pid_ > 0) ::kill(pid_, sig);
  }
  /// SIGTERM, then SIGKILL after `grace`.
  int stop(std::chrono::milliseconds grace = 3000ms) {
    if (exited_) return code_;
    signal(SIGTERM);
    const int c = wait(grace);
    return c;
  }
  void kill_now() {
    if (pid_ > 0 && !exited_) {
      ::kill(-pid_, SIGKILL);
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      exited_ = true;
      code_ = 128 + SIGKILL;
    }
  }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

/// The rig's five services on `domain`, with extra arguments per process.
class Rig {
 public:
  static constexpr const char* kProcesses[] = {"ingest", "force_controller", "valve_controller", "tuner", "plant"};
  static std::string exe(const std::string& process) {
    std::string e = "hil-" + process;
    for (auto& c : e) c = c == '_' ? '-' : c;
    return bin(e);
  }

  /// `extra[process]`: arguments of one process; `extra["*"]`: of every process.
  Rig(std::uint32_t domain, const fs::path& dir, std::map<std::string, std::vector<std::string>> extra = {},
      double duration_s = 60.0)
      : domain_(domain), dir_(dir), shm_(domain) {
    shm_.set_own_process_counts(true);  // the test or benchmark may still have participants of its own
    for (const char* p : kProcesses) {
      std::vector<std::string> args{exe(p), "--rig", rig_file(), "--name", p, "--set",
                                    "domain_id=" + std::to_string(domain), "--set",
                                    "scenario.duration=" + std::to_string(duration_s), "--log-level", "warn"};
      for (auto& a : extra["*"]) args.push_back(a);
      for (auto& a : extra[p]) args.push_back(a);
      children_[p] = std::make_unique<Child>(args, dir / (std::string(p) + ".out"), dir / (std::string(p) + ".log"));
    }
  }
  ~Rig() { stop(); }

  Child& child(const std::string& p) { return *children_.at(p); }

  /// Remembers every live child's /dev/shm files (call while they run).
  void note_shm() {
    for (auto& [n, c] : children_) {
      if (!c->poll()) shm_.note_process(c->pid());
    }
  }

  /// SIGTERM every live child (SIGKILL after the grace); then removes what a
  /// SIGKILLed child left in /dev/shm (hil::transport::ShmSweep: whole
  /// families, this domain only, nothing a live process uses).
  void stop() {
    if (stopped_) return;
    stopped_ = true;
    note_shm();
    for (auto& [n, c] : children_) c->signal(SIGTERM);
    for (auto& [n, c] : children_) c->wait(5000ms);
    shm_.sweep();
  }
  /// Files of the families our children used still in /dev/shm (must be none after stop()).
  std::vector<std::string> leftovers() const { return shm_.left_by_children(); }
  std::string logs() const {
    std::string s;
    for (const auto& [n, c] : children_) s += "---- " + n + "\n" + c->err().substr(0, 4000) + "\n";
    return s;
  }

 private:
  std::uint32_t domain_;
  fs::path dir_;
  std::map<std::string, std::unique_ptr<Child>> children_;
  transport::ShmSweep shm_;
  bool stopped_ = false;
};

/// A fresh directory per test.
inline fs::path test_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hil_test_monitor_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Lines of `text` that parse as JSON objects.
inline std::vector<Json> json_lines(const std::string& text) {
  std::vector<Json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '{') continue;
    try {
      out.push_back(Json::parse(line));
    } catch (...) {
    }
  }
  return out;
}

inline const Json* topic(const Json& snap, const std::string& key) {
  for (const auto& t : snap["topics"]) {
    if (t["key"] == key) return &t;
  }
  return nullptr;
}
inline const Json* process(const Json& snap, const std::string& name) {
  for (const auto& p : snap["processes"]) {
    if (p["name"] == name) return &p;
  }
  return nullptr;
}

/// hil-monitor on the test rig's `domain` with `args` after the common ones.
inline std::vector<std::string> monitor_args(std::uint32_t domain, std::vector<std::string> args) {
  std::vector<std::string> a{bin("hil-monitor"), "--rig", rig_file(), "--set", "domain_id=" + std::to_string(domain)};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

}  // namespace hil::monitor::test
