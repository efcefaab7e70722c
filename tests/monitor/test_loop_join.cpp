// The monitor's loop join (loop_join.h) against a second method: every
// frame's latency computed directly from the events that were generated,
// over random arrival orders (a command before or after its frame, some
// frames unanswered), and the ring's count of frames overwritten unanswered.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hil/monitor/loop_join.h"

namespace hil::monitor {
namespace {

struct Event {
  bool frame;
  std::uint64_t seq;
  std::int64_t src_ns;
  std::int64_t rx_ns;
};

TEST(LoopJoin, AnyArrivalOrderJoinsEveryAnsweredFrameOnce) {
  std::mt19937_64 rng(20261222);
  for (int round = 0; round < 200; ++round) {
    const std::uint64_t n = 1 + rng() % 600;
    std::vector<Event> events;
    std::vector<std::int64_t> expected_loop, expected_rx;
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::int64_t frame_src = 1'000'000 * static_cast<std::int64_t>(k);
      events.push_back({true, k, frame_src, 0});
      if (rng() % 10 == 0) continue;  // unanswered
      const std::int64_t loop = 1000 + static_cast<std::int64_t>(rng() % 500'000);
      const std::int64_t rx = loop + static_cast<std::int64_t>(rng() % 50'000);
      events.push_back({false, k, frame_src + loop, frame_src + rx});
      expected_loop.push_back(loop);
      expected_rx.push_back(rx);
    }
    std::shuffle(events.begin(), events.end(), rng);
    LoopJoin j;
    for (const auto& e : events) {
      if (e.frame) {
        j.on_frame(e.seq, e.src_ns);
      } else {
        j.on_command(e.seq, e.src_ns, e.rx_ns);
      }
    }
    EXPECT_EQ(j.frames(), n);
    EXPECT_EQ(j.answered(), expected_loop.size());
    EXPECT_EQ(j.unanswered(), 0U) << "nothing left the ring";
    std::vector<std::int64_t> got = j.window_ns(), got_rx = j.rx_window_ns();
    std::sort(got.begin(), got.end());
    std::sort(got_rx.begin(), got_rx.end());
    std::sort(expected_loop.begin(), expected_loop.end());
    std::sort(expected_rx.begin(), expected_rx.end());
    ASSERT_EQ(got, expected_loop) << "round " << round;
    ASSERT_EQ(got_rx, expected_rx) << "round " << round;
    EXPECT_EQ(j.total().count(), expected_loop.size());
    j.clear_window();
    EXPECT_TRUE(j.window_ns().empty());
    EXPECT_EQ(j.total().count(), expected_loop.size()) << "the total stays";
  }
}

TEST(LoopJoin, ASecondCommandForAFrameDoesNotCount) {
  LoopJoin j;
  j.on_frame(7, 100);
  j.on_command(7, 300, 400);
  j.on_command(7, 900, 950);
  ASSERT_EQ(j.window_ns(), (std::vector<std::int64_t>{200}));
  EXPECT_EQ(j.answered(), 1U);
}

TEST(LoopJoin, FramesOverwrittenUnansweredAreCounted) {
  LoopJoin j;
  const std::uint64_t n = LoopJoin::kSlots + 1000;
  for (std::uint64_t k = 0; k < n; ++k) {
    j.on_frame(k, static_cast<std::int64_t>(k));
    if (k % 2 == 0) j.on_command(k, static_cast<std::int64_t>(k) + 5, static_cast<std::int64_t>(k) + 6);
  }
  // The odd frames that a newer frame overwrote: those of the first 1000.
  EXPECT_EQ(j.unanswered(), 500U);
  EXPECT_EQ(j.answered(), n / 2);
  // A command for a frame long gone joins nothing.
  j.on_command(1, 10, 11);
  EXPECT_EQ(j.answered(), n / 2);
}

}  // namespace
}  // namespace hil::monitor
