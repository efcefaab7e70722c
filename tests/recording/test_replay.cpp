// Replay: original timing and source timestamps, rate, window, loops,
// remapping, pause and single step; the hil-replay command line.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include "hil/recording/cdr.h"
#include "hil/recording/replayer.h"
#include "hil/recording/session.h"
#include "samples.h"
#include "test_support.h"

namespace hil::recording::test {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kT0 = 1'700'000'000'000'000'000LL;
constexpr std::int64_t kPeriod = 5'000'000;  // 5 ms

transport::QosConfig deep() {
  transport::QosConfig q;
  q.depth = 1000;
  q.data_sharing = transport::DataSharing::off;
  return q;
}

/// 100 plant states every 5 ms and 50 force demands every 10 ms.
fs::path make_session(const fs::path& dir) {
  const fs::path p = dir / "replay.db3";
  SessionWriter w(p.string(), {});
  const auto qos = qos_to_json(deep());
  const auto ts = w.add_topic("hil/plant_state", "hil_idl::PlantState",
                              std::string(find_type("PlantState")->resolved_idl()), qos);
  const auto td = w.add_topic("hil/force_demand", "hil_idl::ForceDemand",
                              std::string(find_type("ForceDemand")->resolved_idl()), qos);
  w.begin();
  for (std::uint64_t k = 0; k < 100; ++k) {
    w.add_message(ts, 1, 700 + static_cast<std::int64_t>(k) * 123, kT0 + static_cast<std::int64_t>(k) * kPeriod, k + 1,
                  k, encode_cdr(plant_state(k)));
    if (k % 2 == 0) {
      w.add_message(td, 2, 900 + static_cast<std::int64_t>(k), kT0 + static_cast<std::int64_t>(k) * kPeriod + 1, k / 2 + 1,
                    k, encode_cdr(force_demand(k)));
    }
  }
  w.commit();
  w.finalize();
  return p;
}

struct Received {
  std::int64_t source_ns;
  std::uint64_t frame;
  Clock::time_point at;
};

struct Sink {
  std::mutex m;
  std::vector<Received> got;
  void add(const Received& r) {
    std::lock_guard<std::mutex> l(m);
    got.push_back(r);
  }
  std::size_t size() {
    std::lock_guard<std::mutex> l(m);
    return got.size();
  }
  std::vector<Received> take() {
    std::lock_guard<std::mutex> l(m);
    auto v = std::move(got);
    got.clear();
    return v;
  }
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (size() >= n) return true;
      std::this_thread::sleep_for(5ms);
    }
    return size() >= n;
  }
};

/// Median time between consecutive receptions [s].
double median_interval_s(const std::vector<Received>& got) {
  std::vector<double> d;
  for (std::size_t k = 1; k < got.size(); ++k) d.push_back(std::chrono::duration<double>(got[k].at - got[k - 1].at).count());
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

TEST(Replay, TimingWindowLoopRemapStep) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("replay");
  const auto file = make_session(dir);
  SessionReader session(file.string());
  {
    transport::Participant pub(loopback(142, "replay"));
    transport::Participant sub(loopback(142, "sub"));
    Sink states, demands, remapped;
    transport::Reader<hil_idl::PlantState> rs(sub, "hil/plant_state", deep(),
                                              [&](const hil_idl::PlantState& s, const transport::SampleMeta& m) {
                                                states.add({m.source_timestamp_ns, s.stamp().frame_seq(), Clock::now()});
                                              });
    transport::Reader<hil_idl::ForceDemand> rd(sub, "hil/force_demand", deep(),
                                               [&](const hil_idl::ForceDemand& s, const transport::SampleMeta& m) {
                                                 demands.add({m.source_timestamp_ns, s.stamp().frame_seq(), Clock::now()});
                                               });
    transport::Reader<hil_idl::PlantState> rr(sub, "test/remapped_state", deep(),
                                              [&](const hil_idl::PlantState& s, const transport::SampleMeta& m) {
                                                remapped.add({m.source_timestamp_ns, s.stamp().frame_seq(), Clock::now()});
                                              });
    auto replay = [&](ReplayOptions o, ReplayControl& control) {
      Replayer r(pub, session, o);
      EXPECT_TRUE(r.wait_for_readers(1, 15s));
      const auto st = r.run(control);
      // A bound, not a timing check: on a loaded 2-core machine acks can take seconds.
      EXPECT_TRUE(r.wait_acknowledged(20s));
      return st;
    };

    // 1. Original timing, source timestamps preserved.
    double median_1x_s = 0.0;
    {
      ReplayControl c;
      const auto st = replay({}, c);
      EXPECT_EQ(st.published, 150U);
      EXPECT_EQ(st.failed, 0U);
      ASSERT_TRUE(states.wait_for(100, 5s));
      ASSERT_TRUE(demands.wait_for(50, 5s));
      auto got = states.take();
      demands.take();
      for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].frame, k);
        EXPECT_EQ(got[k].source_ns, 700 + static_cast<std::int64_t>(k) * 123) << "source timestamp kept";
      }
      // Paced on an absolute clock: the run cannot end before the window has
      // elapsed; the receiver's median interval is the recorded 5 ms (a
      // median, so a loaded machine's stalls and catch-up bursts do not move it).
      EXPECT_NEAR(st.window_s, 0.495, 1e-6);
      EXPECT_GE(st.wall_s, st.window_s - 1e-3);
      median_1x_s = median_interval_s(got);
      EXPECT_NEAR(median_1x_s, 0.005, 0.002);
      // The replayer's own measure of its timing (loose: a loaded 2-core machine).
      EXPECT_LT(st.interval_err_p50_ns, 1'000'000);
    }
    // 2. Twice as fast.
    {
      ReplayOptions o;
      o.rate = 2.0;
      ReplayControl c;
      const auto st = replay(o, c);
      EXPECT_EQ(st.published, 150U);
      EXPECT_GE(st.wall_s, st.window_s / 2.0 - 1e-3);
      ASSERT_TRUE(states.wait_for(100, 5s));
      // Twice as fast: half the interval of the 1x run, measured the same way.
      EXPECT_NEAR(median_interval_s(states.take()) / median_1x_s, 0.5, 0.15);
      demands.wait_for(50, 5s);
      demands.take();
    }
    // 3. A window: 0.1 s .. 0.2 s after the first message, plant_state only.
    {
      ReplayOptions o;
      o.start_offset_s = 0.1;
      o.end_offset_s = 0.2;
      o.topics = {"plant_state"};
      ReplayControl c;
      const auto st = replay(o, c);
      EXPECT_EQ(st.published, 21U);  // frames 20..40
      ASSERT_TRUE(states.wait_for(21, 5s));
      std::this_thread::sleep_for(100ms);
      const auto got = states.take();
      ASSERT_EQ(got.size(), 21U);
      EXPECT_EQ(got.front().frame, 20U);
      EXPECT_EQ(got.back().frame, 40U);
      EXPECT_EQ(demands.size(), 0U);
    }
    // 4. Looped, as fast as possible, remapped.
    {
      ReplayOptions o;
      o.loops = 3;
      o.as_fast_as_possible = true;
      o.topics = {"hil/plant_state"};
      o.remap["hil/plant_state"] = "test/remapped_state";
      ReplayControl c;
      const auto st = replay(o, c);
      EXPECT_EQ(st.published, 300U);
      EXPECT_EQ(st.loops, 3);
      ASSERT_TRUE(remapped.wait_for(300, 5s));
      EXPECT_EQ(states.size(), 0U) << "remapped: nothing on the original name";
      const auto got = remapped.take();
      EXPECT_EQ(got[100].frame, 0U);
      EXPECT_EQ(got[100].source_ns, 700);  // each pass keeps the original stamps
    }
    // 5. Start paused, single-step three messages, then resume.
    {
      ReplayOptions o;
      o.start_paused = true;
      o.topics = {"plant_state"};
      ReplayControl c;
      Replayer r(pub, session, o);
      ASSERT_TRUE(r.wait_for_readers(1, 15s));
      ReplayStats st;
      std::thread t([&] { st = r.run(c); });
      std::this_thread::sleep_for(300ms);
      EXPECT_EQ(states.size(), 0U) << "paused";
      c.step(3);
      ASSERT_TRUE(states.wait_for(3, 5s));
      std::this_thread::sleep_for(300ms);
      EXPECT_EQ(states.size(), 3U) << "three steps, three messages";
      c.resume();
      t.join();
      EXPECT_EQ(st.published, 100U);
      ASSERT_TRUE(states.wait_for(100, 5s));
      const auto got = states.take();
      for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k].frame, k);
    }
    // Bad options.
    {
      ReplayOptions o;
      o.topics = {"hil/nope"};
      EXPECT_THROW(Replayer(pub, session, o), UnknownTopicError);
      ReplayOptions b;
      b.rate = 0;
      EXPECT_THROW(Replayer(pub, session, b), std::invalid_argument);
    }
  }
  EXPECT_TRUE(transport::fastdds_shm_files_of_this_process().empty());
  fs::remove_all(dir);
}

TEST(Replay, CliFastRemap) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("replaycli");
  const auto file = make_session(dir);
  const auto rig = write_rig(dir, 143);
  {
    transport::Participant sub(loopback(143, "sub"));
    Sink got;
    transport::Reader<hil_idl::PlantState> r(sub, "cli/state", deep(),
                                             [&](const hil_idl::PlantState& s, const transport::SampleMeta& m) {
                                               got.add({m.source_timestamp_ns, s.stamp().frame_seq(), Clock::now()});
                                             });
    const auto res = run({bin("hil-replay"), file.string(), "--rig", rig.string(), "--fast", "--topics", "plant_state",
                          "--remap", "hil/plant_state:=cli/state", "--wait-readers", "1", "--wait-readers-s", "15",
                          "--stats-json", (dir / "stats.json").string()},
                         dir / "replay.log");
    EXPECT_EQ(res.code, 0) << res.output;
    ASSERT_TRUE(got.wait_for(100, 5s)) << res.output;
    const auto v = got.take();
    EXPECT_EQ(v.size(), 100U);
    EXPECT_EQ(v.back().source_ns, 700 + 99 * 123);
    const auto stats = nlohmann::json::parse(read_file(dir / "stats.json"));
    EXPECT_EQ(stats["published"], 100);
  }
  const auto bad = run({bin("hil-replay"), file.string(), "--rig", rig.string(), "--topics", "nope"}, dir / "bad.log");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("no topic 'nope'"), std::string::npos) << bad.output;
  const auto missing = run({bin("hil-replay"), (dir / "missing.db3").string(), "--rig", rig.string()}, dir / "m.log");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("no such file"), std::string::npos) << missing.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::recording::test
