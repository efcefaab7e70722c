#pragma once
// Helpers of the recording tests: run the build's binaries as child
// processes (bounded in time, output captured), temp dirs, a loopback rig
// file, sample makers, /dev/shm checks.
//
// DDS domains: every TEST its own (ctest runs them in parallel), 131..149
// (free between the transport tests' 101..130 and tests/integration's
// 150..199; ids above 232 do not exist in Fast DDS's port mapping):
//   131 RecordDds.EveryTypeRecordedAndReadBackByNode   132 RecordDds.PauseResumeStopStart
//   133 RecordProcess.SigkillLeavesReadableFile        134 RecordProcess.FullDiskStopsRecordingRigKeepsRunning
//   135 RecordProcess.UnwritablePathAndUnknownTopicAreClearErrors
//   136 RigSession.LockstepRecordExportsRunCsvAndMcap
//   137..141 RigSession.CompareForceAndValveControllers (record, pass, fail, valve, nobody there)
//   142 Replay.TimingWindowLoopRemapStep               143 Replay.CliFastRemap
// (bench/recording uses 100.)

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil/recording/types.h"
#include "hil/transport/shm.h"
#include "hil/transport/transport.h"

namespace hil::recording::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline std::string bin(const std::string& name) { return std::string(HIL_BIN_DIR) + "/" + name; }
inline std::string src(const std::string& rel) { return std::string(HIL_SOURCE_DIR) + "/" + rel; }

inline fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hil_test_rec_" + name + "_" + std::to_string(::getpid()));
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

inline void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

/// A child process: own process group, stdout+stderr into a file.
class Process {
 public:
  Process(const std::vector<std::string>& args, const fs::path& log) : log_(log) {
    std::vector<std::string> a = args;
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::dup2(devnull, STDIN_FILENO);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fd);
    ::close(devnull);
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
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      code_ = WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
      return false;
    }
    return true;
  }

  /// @return exit code (128 + N for signal N), or -1 on timeout (then killed)
  int wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (!running()) return code_;
      std::this_thread::sleep_for(20ms);
    }
    ::kill(-pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    exited_ = true;
    return -1;
  }

  std::string output() const { return read_file(log_); }

  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (output().find(text) != std::string::npos) return true;
      if (!running()) return output().find(text) != std::string::npos;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

struct Result {
  int code = -1;
  std::string output;
};

inline Result run(const std::vector<std::string>& args, const fs::path& log, std::chrono::milliseconds timeout = 60s) {
  Process p(args, log);
  Result r;
  r.code = p.wait(timeout);
  r.output = p.output();
  return r;
}

/// A rig file on loopback UDP (no shared memory: a killed process leaves
/// nothing in /dev/shm), the paper's road 1 scenario.
inline fs::path write_rig(const fs::path& dir, std::uint32_t domain, const std::string& extra = "") {
  const fs::path p = dir / "rig.yaml";
  std::ostringstream y;
  y << "name: recording_test\n"
    << "scenario: " << src("configs/scenarios/paper_road1.yaml") << "\n"
    << "mode: lockstep\n"
    << "domain_id: " << domain << "\n"
    << "transport:\n"
    << "  transport: udp\n"
    << "  interfaces: [127.0.0.1]\n"
    << "  initial_peers: [127.0.0.1]\n"
    << "timing:\n"
    << "  match_timeout_s: 30\n"
    << extra;
  write_file(p, y.str());
  return p;
}

inline transport::ParticipantConfig loopback(std::uint32_t domain, const std::string& name) {
  register_type_objects();  // Fast DDS 2.9.1 type-discovery crash (types.h)
  transport::ParticipantConfig c;
  c.domain_id = domain;
  c.name = name;
  c.transport = transport::TransportKind::udp;
  c.interfaces = {"127.0.0.1"};
  c.initial_peers = {"127.0.0.1"};
  c.initial_peers_range = 40;
  return c;
}

/// node and the npm packages of tools/js, or why not.
inline std::string node_unavailable() {
  if (std::system("node --version > /dev/null 2>&1") != 0) return "node is not installed";
  const fs::path m = src("tools/js/node_modules");
  for (const char* pkg : {"@mcap/core", "@foxglove/omgidl-parser", "@foxglove/omgidl-serialization"}) {
    if (!fs::exists(m / pkg / "package.json")) {
      return std::string("the npm package ") + pkg + " is not installed (run tools/js/install.sh)";
    }
  }
  return {};
}

/// Runs tools/js/check_mcap.js; `out` gets its output.
inline int check_mcap(const fs::path& mcap, const fs::path& expected, const fs::path& log, std::string& out) {
  const auto r = run({"/usr/bin/env", "node", src("tools/js/check_mcap.js"), mcap.string(), expected.string()}, log,
                     120s);
  out = r.output;
  return r.code;
}

}  // namespace hil::recording::test
