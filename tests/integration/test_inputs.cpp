// Where inputs enter (no DDS): the plant's CommandIntake, the frame window
// every receiver applies (FrameWindow, beyond_window) and the controllers'
// InputQueue with it. The oracle is the genuine stream: after any forged
// sample the genuine ones are taken exactly as if it had never come.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "hil/rig/rig.h"

namespace hil::rig {
namespace {

constexpr double kStroke = 0.002;
constexpr std::uint64_t kForged = std::uint64_t{1} << 63;
const WriterId kGenuine{1, 2, 3};
const WriterId kRogue{9, 9, 9};

ValveCommand command(std::uint64_t frame, double i_sv_m) {
  ValveCommand c;
  c.stamp = {frame, static_cast<std::int64_t>(frame * 1'000'000ULL)};  // unsigned: a forged 2^63 wraps, defined
  c.i_sv_m = i_sv_m;
  c.s_f_nps = 0.5;
  return c;
}

TEST(CommandIntake, GenuineCommandsAreTakenInOrder) {
  CommandIntake in(kStroke, 2);
  for (std::uint64_t k = 0; k < 5; ++k) {
    EXPECT_EQ(in.offer(command(k, 1e-4 * static_cast<double>(k)), kGenuine, k), InputFault::none);
    EXPECT_EQ(in.latest().stamp.frame_seq, k);
  }
  EXPECT_EQ(in.rejections().count, 0U);
}

TEST(CommandIntake, AForgedFutureFrameIsRejectedAndNeverBecomesTheLatest) {
  CommandIntake in(kStroke, 2);
  ASSERT_EQ(in.offer(command(0, 1e-4), kGenuine, 0), InputFault::none);
  // A command claiming frame 2^63 while the plant waits for frame 1: not adopted.
  EXPECT_EQ(in.offer(command(kForged, 1e-3), kGenuine, 1), InputFault::future_frame);
  EXPECT_EQ(in.latest().stamp.frame_seq, 0U);
  EXPECT_EQ(in.latest().i_sv_m, 1e-4);
  // The genuine command of frame 1 is taken as if nothing had happened.
  EXPECT_EQ(in.offer(command(1, 2e-4), kGenuine, 1), InputFault::none);
  EXPECT_EQ(in.latest().stamp.frame_seq, 1U);
  EXPECT_EQ(in.latest().i_sv_m, 2e-4);
  // The edge of the window: expected + window is in, one more is out.
  EXPECT_EQ(in.offer(command(4, 0.0), kGenuine, 2), InputFault::none);
  EXPECT_EQ(in.offer(command(5, 0.0), kGenuine, 2), InputFault::future_frame);
  // Wrap-around: the largest frame number is far ahead, not behind.
  EXPECT_EQ(in.offer(command(~std::uint64_t{0}, 0.0), kGenuine, 2), InputFault::future_frame);
  EXPECT_EQ(in.rejections().count, 3U);
  EXPECT_EQ(in.rejections().by_fault[static_cast<std::size_t>(InputFault::future_frame)], 3U);
  EXPECT_EQ(in.rejections().last_seq, ~std::uint64_t{0});
}

TEST(CommandIntake, NonFiniteAndOutOfStrokeCommandsAreRejectedPerReason) {
  CommandIntake in(kStroke, 2);
  ASSERT_EQ(in.offer(command(0, 1e-4), kGenuine, 0), InputFault::none);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(in.offer(command(1, nan), kGenuine, 1), InputFault::non_finite);
  ValveCommand bad_sf = command(1, 1e-4);
  bad_sf.s_f_nps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(in.offer(bad_sf, kGenuine, 1), InputFault::non_finite);
  EXPECT_EQ(in.offer(command(1, 1.5 * kStroke), kGenuine, 1), InputFault::out_of_range);
  EXPECT_EQ(in.offer(command(1, -1.5 * kStroke), kGenuine, 1), InputFault::out_of_range);
  EXPECT_EQ(in.offer(command(1, kStroke), kGenuine, 1), InputFault::none) << "the stroke itself is in range";
  EXPECT_EQ(in.latest().i_sv_m, kStroke);
  const auto& by = in.rejections().by_fault;
  EXPECT_EQ(by[static_cast<std::size_t>(InputFault::non_finite)], 2U);
  EXPECT_EQ(by[static_cast<std::size_t>(InputFault::out_of_range)], 2U);
  EXPECT_EQ(in.rejections().last_fault, InputFault::out_of_range);
}

TEST(CommandIntake, TheBypassCommandMustBeAnOpeningInZeroToOne) {
  CommandIntake in(kStroke, 2);
  ASSERT_EQ(in.offer(command(0, 1e-4), kGenuine, 0), InputFault::none);
  ValveCommand c = command(1, 1e-4);
  c.bypass_cmd = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(in.offer(c, kGenuine, 1), InputFault::non_finite);
  c.bypass_cmd = 1.0 + 1e-12;
  EXPECT_EQ(in.offer(c, kGenuine, 1), InputFault::out_of_range);
  c.bypass_cmd = -1e-12;
  EXPECT_EQ(in.offer(c, kGenuine, 1), InputFault::out_of_range);
  c.bypass_cmd = 1.0;
  EXPECT_EQ(in.offer(c, kGenuine, 1), InputFault::none) << "fully open is in range";
  EXPECT_EQ(in.latest().bypass_cmd, 1.0);
}

TEST(CommandIntake, ASecondWriterIsRejectedUntilTheOwnerIsReleased) {
  CommandIntake in(kStroke, 2);
  ASSERT_EQ(in.offer(command(0, 1e-4), kGenuine, 0), InputFault::none);
  // A second valve controller answering the same frame first: refused.
  EXPECT_EQ(in.offer(command(1, -1e-3), kRogue, 1), InputFault::foreign_writer);
  EXPECT_EQ(in.offer(command(1, 2e-4), kGenuine, 1), InputFault::none);
  EXPECT_EQ(in.latest().i_sv_m, 2e-4);
  // The plant entered its safe state (the owner went quiet): the next accepted writer owns it.
  in.release_owner();
  EXPECT_EQ(in.offer(command(2, 3e-4), kRogue, 2), InputFault::none);
  EXPECT_EQ(in.offer(command(3, 4e-4), kGenuine, 3), InputFault::foreign_writer);
  EXPECT_EQ(in.latest().i_sv_m, 3e-4);
  EXPECT_EQ(in.owner_changes(), 1U);
  // A rejected command never takes ownership: a NaN from the rogue after a release.
  in.release_owner();
  EXPECT_EQ(in.offer(command(4, std::nan("")), kRogue, 4), InputFault::non_finite);
  EXPECT_FALSE(in.owned());
}

TEST(FrameWindow, AForgedFrameDoesNotMakeTheGenuineOnesStaleAndARunResynchronises) {
  FrameWindow w(2);
  EXPECT_EQ(w.expected(), 0U);
  EXPECT_FALSE(w.admit(5)) << "before the first frame, frame 0 is expected";
  for (std::uint64_t k = 0; k < 10; ++k) ASSERT_TRUE(w.admit(k)) << k;
  EXPECT_FALSE(w.admit(kForged));
  EXPECT_EQ(w.expected(), 10U);
  EXPECT_TRUE(w.admit(10));
  EXPECT_TRUE(w.admit(12)) << "two frames lost: within the window";
  EXPECT_TRUE(w.admit(7)) << "older frames are the caller's (stale) rule";
  EXPECT_EQ(w.expected(), 13U);
  // A real-time jump (a stalled process): kResyncRun consecutive frames move the window.
  for (std::uint32_t i = 0; i + 1 < FrameWindow::kResyncRun; ++i) EXPECT_FALSE(w.admit(1000 + i)) << i;
  EXPECT_TRUE(w.admit(1000 + FrameWindow::kResyncRun - 1));
  EXPECT_EQ(w.expected(), 1000U + FrameWindow::kResyncRun);
  EXPECT_EQ(w.resyncs(), 1U);
  // Forged frames that do not follow each other never resynchronise.
  for (std::uint64_t i = 0; i < 100; ++i) EXPECT_FALSE(w.admit(kForged + 2 * i));
  EXPECT_EQ(w.resyncs(), 1U);
}

TEST(FrameJoin, AFutureFrameIsRejectedNotQueuedAndTheNextGenuineFrameIsAnswered) {
  FrameCursor cur;
  JoinCounters n;
  InputQueue<PlantState> q(2);
  PlantState s;
  for (std::uint64_t k = 0; k < 3; ++k) {
    s.stamp.frame_seq = k;
    ASSERT_EQ(q.offer(s, cur, n), InputFault::none);
    ASSERT_TRUE(aligned(n, q));
    cur.done(q.seq());
    q.pop();
  }
  s.stamp.frame_seq = kForged;
  EXPECT_EQ(q.offer(s, cur, n), InputFault::future_frame);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(n.future, 1U);
  s.stamp.frame_seq = 3;
  EXPECT_EQ(q.offer(s, cur, n), InputFault::none);
  ASSERT_TRUE(aligned(n, q));
  EXPECT_EQ(q.seq(), 3U);
  EXPECT_EQ(n.stale, 0U);
  EXPECT_EQ(n.skipped, 0U);
}

TEST(RigConfig, FrameWindowDefaultsPerModeAndIsChecked) {
  const std::string dir = std::string(HIL_SOURCE_DIR) + "/configs/rigs/";
  EXPECT_EQ(load_rig(dir + "default.yaml").timing.frame_window, TimingConfig::kLockstepFrameWindow);
  EXPECT_EQ(load_rig(dir + "realtime.yaml").timing.frame_window, TimingConfig::kRealtimeFrameWindow);
  EXPECT_EQ(load_rig(dir + "default.yaml", {"timing.frame_window=7"}).timing.frame_window, 7);
  try {
    (void)load_rig(dir + "default.yaml", {"timing.frame_window=0"});
    ADD_FAILURE() << "frame_window 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("timing.frame_window"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("default.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::rig
