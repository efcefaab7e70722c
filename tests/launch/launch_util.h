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
//   211 Bench.QuickRunReportsEveryFigure       212 Launch.RecordBlockRecordsTheRun
//   213 Launch.MonitorSummaryIsWrittenBesideTheRun  214 Launch.KilledRecorderLeavesTheRigRunning
//   215 Launch.SecondRigOnTheDomainIsRefused    216/217 Bridge.BypassCrossesTheLink
//   218 Launch.StalledPlantStopsTheRig          219 Launch.ForeignReaderDoesNotHoldTheShutdown
//   220 Launch.SpinningRealtimeThreadIsDemoted  221 Launch.ObserversComeAndGoAroundARealtimeRigUnderLoad
//   222 Launch.ForeignReaderBeforeTheRigCostsNoRow
//   223..225 StalledReader.* (tests/integration/test_stalled_reader.cpp)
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

#include "child_process.h"
#include "hil/transport/shm.h"
#include "hil/transport/shm_sweep.h"

namespace hil::launch::test {

using hil::test::bin;
using hil::test::Process;
using hil::test::read_file;
using hil::test::Result;
using hil::test::run;
using hil::test::src;
using hil::test::write_file;

namespace fs = std::filesystem;
using namespace std::chrono_literals;


/// A fresh directory for one test.
inline fs::path temp_dir(const std::string& name) { return hil::test::fresh_temp_dir("launch", name); }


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

/// The PID the launcher reported for process `name` ("started <name> (pid N)"), 0 if none.
inline pid_t started_pid(const std::string& output, const std::string& name) {
  const std::string key = "started " + name + " (pid ";
  const auto at = output.find(key);
  return at == std::string::npos ? 0 : static_cast<pid_t>(std::stol(output.substr(at + key.size())));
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
/// file must stay an orphan through three checks a second apart (a clean
/// shutdown elsewhere unmaps before it unlinks; under ctest -j2 on two cores
/// one second was seen not to be enough for a parallel test's segment).
/// Each call waits; assert on one call's list (EXPECT_EQ(join(orphans()), "")).
class ShmWatch {
 public:
  /// @param domains  the DDS domains of this test (their port files count)
  explicit ShmWatch(std::vector<int> domains) : domains_(std::move(domains)) {
    for (auto& n : hil::transport::fastdds_shm_files()) before_.insert(n);
  }
  std::vector<std::string> orphans() const {
    auto candidates = unused_new();
    for (int check = 0; check < 3 && !candidates.empty(); ++check) {
      std::this_thread::sleep_for(1s);
      const auto again = unused_new();
      const std::set<std::string> still(again.begin(), again.end());
      std::vector<std::string> kept;
      for (auto& n : candidates) {
        if (still.count(n) != 0) kept.push_back(n);
      }
      candidates = std::move(kept);
    }
    return candidates;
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
