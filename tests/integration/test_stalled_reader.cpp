// What a reliable reader that stops acknowledging, or nearly (a hil monitor
// SIGSTOPped and let run 3 ms every 300 ms: any participant outside the rig
// that starves), costs a KEEP_LAST writer of the rig's QoS, in this process,
// over Fast DDS's default transports (shared memory to that reader). DDS says
// a KEEP_LAST writer never waits for a reader: once its history holds
// `depth` samples, a write replaces the oldest. Fast DDS 2.9.1 keeps to
// that here: no write refused, at the rig's depth and the launcher's deep
// one, with and without data sharing (the rig's writers refusing writes in a
// loaded run is docs/architecture.md's open case). Domains 223..225.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "child_process.h"
#include "hil/transport/transport.h"

namespace hil::test {
namespace {

using namespace std::chrono_literals;
namespace tr = hil::transport;

struct Case {
  int depth;
  bool data_sharing;
  std::uint32_t domain;  ///< each its own: ctest runs the cases side by side
};

class StalledReader : public ::testing::TestWithParam<Case> {};

TEST_P(StalledReader, KeepLastWriterNeverRefuses) {
  const Case c = GetParam();
  const std::uint32_t domain = c.domain;
  const auto dir = fresh_temp_dir("stalled_reader", std::to_string(c.depth) + (c.data_sharing ? "_ds" : ""));
  tr::ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = "writer";
  pc.interfaces = {"127.0.0.1"};  // loopback only, both ends
  pc.initial_peers = {"127.0.0.1"};
  tr::Participant p(pc);
  tr::QosConfig q;
  q.reliability = tr::Reliability::reliable;
  q.history = tr::History::keep_last;
  q.depth = c.depth;
  q.heartbeat_period_s = 0.1;
  q.lease_duration_s = 1.0;  // the monitor requests 2 s
  q.data_sharing = c.data_sharing ? tr::DataSharing::automatic : tr::DataSharing::off;
  tr::Writer<hil_idl::PlantState> w(p, "hil/plant_state", q);
  Process monitor({bin("hil-monitor"), "--domain", std::to_string(domain), "--interface", "127.0.0.1", "--peer",
                   "127.0.0.1", "--reliable", "--nice", "0", "--log-level", "warn"},
                  dir / "monitor.log");
  ASSERT_TRUE(w.wait_for_matched(1, 20s)) << read_file(dir / "monitor.log");
  hil_idl::PlantState s;
  for (int k = 0; k < 100; ++k) {
    s.stamp().frame_seq(static_cast<std::uint64_t>(k));
    EXPECT_TRUE(w.write(s));
    std::this_thread::sleep_for(1ms);
  }
  monitor.signal(SIGSTOP);
  std::this_thread::sleep_for(200ms);
  std::atomic<bool> done{false};
  std::thread starve([&] {
    while (!done) {
      std::this_thread::sleep_for(300ms);
      monitor.signal(SIGCONT);
      std::this_thread::sleep_for(3ms);
      monitor.signal(SIGSTOP);
    }
  });
  int refused = 0;
  const int n = 3 * c.depth + 200;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 100; k < 100 + n; ++k) {
    s.stamp().frame_seq(static_cast<std::uint64_t>(k));
    if (!w.write(s)) ++refused;
    std::this_thread::sleep_for(1ms);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  starve.join();
  monitor.signal(SIGCONT);
  monitor.signal(SIGTERM);
  (void)monitor.wait(20s);
  EXPECT_EQ(refused, 0) << n << " writes in " << secs << " s";
  std::cerr << "depth " << c.depth << (c.data_sharing ? " data sharing" : "") << ": " << refused << " of " << n
            << " refused, " << secs << " s\n";
}

INSTANTIATE_TEST_SUITE_P(Depths, StalledReader,
                         ::testing::Values(Case{8, true, 223}, Case{1024, true, 224}, Case{1024, false, 225}),
                         [](const auto& i) {
                           return "depth" + std::to_string(i.param.depth) + (i.param.data_sharing ? "_ds" : "");
                         });

}  // namespace
}  // namespace hil::test
