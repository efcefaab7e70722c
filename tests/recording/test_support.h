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
#include "child_process.h"
#include "hil/transport/shm.h"
#include "hil/transport/transport.h"

namespace hil::recording::test {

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
inline fs::path temp_dir(const std::string& name) { return hil::test::fresh_temp_dir("rec", name); }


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
