// The plausibility checks (ingest::Plausibility) against what follows from
// their definitions, brute force over where a fault starts: a frozen noisy
// channel is flagged stuck exactly stuck_samples − 1 frames after it froze
// and never before; a signal whose slope stays below max_rate (mean value
// theorem) is never flagged, a spike above it twice (up and back); a
// velocity offset on consistent kinematics is a mismatch from the
// mismatch_samples-th frame; a sequence jump is a gap of the frames skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "hil/ingest/ingest.h"
#include "hil/ingest/plausibility.h"

namespace hil::ingest {
namespace {

constexpr double kDt = 1e-3;
constexpr std::size_t kAccel = static_cast<std::size_t>(SensorChannel::body_accel);
constexpr std::size_t kZs = static_cast<std::size_t>(SensorChannel::body_disp);
constexpr std::size_t kDzs = static_cast<std::size_t>(SensorChannel::body_vel);

using Values = std::array<double, kSensorChannelCount>;

TEST(Plausibility, FrozenNoisyChannelIsStuckExactlyNMinusOneFramesLater) {
  for (std::uint32_t n : {2U, 5U, 50U}) {
    for (std::uint64_t freeze_at : {1ULL, 7ULL, 100ULL, 333ULL}) {
      PlausibilityParams p;
      p.channels[kAccel].stuck_samples = n;  // band 0: any change ends a run
      Plausibility check(p, kDt);
      std::mt19937_64 rng(freeze_at * 31 + n);
      std::normal_distribution<double> noise(0.0, 0.05);
      double held = 0.0;
      std::int64_t first_flag = -1;
      for (std::uint64_t k = 0; k < 600; ++k) {
        Values v{};
        v[kAccel] = std::sin(0.01 * static_cast<double>(k)) + noise(rng);
        if (k == freeze_at) held = v[kAccel];
        if (k >= freeze_at) v[kAccel] = held;
        const auto f = check.check(k, v);
        if ((f.stuck >> kAccel & 1U) != 0 && first_flag < 0) first_flag = static_cast<std::int64_t>(k);
        EXPECT_EQ(f.stuck & ~(1U << kAccel), 0U) << "only the configured channel";
      }
      EXPECT_EQ(first_flag, static_cast<std::int64_t>(freeze_at + n - 1)) << "n " << n << " frozen at " << freeze_at;
      EXPECT_EQ(check.counters().stuck_onsets[kAccel], 1U);
    }
  }
}

TEST(Plausibility, ABandLetsNoiseCountAsStuckAndASignalMovingFasterDoesNot) {
  PlausibilityParams p;
  p.channels[kAccel].stuck_samples = 10;
  p.channels[kAccel].stuck_band = 0.1;
  Plausibility check(p, kDt);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);  // within ±band of any sample of the run
  std::uint64_t flagged = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    Values v{};
    // A ramp of 0.25 per frame (every step beyond the band) for 100 frames, then
    // a sensor frozen at 25 with jitter inside the band.
    v[kAccel] = k < 100 ? 0.25 * static_cast<double>(k) : 25.0 + jitter(rng);
    const auto f = check.check(k, v);
    if (k < 100) {
      ASSERT_EQ(f.stuck, 0U) << k;
    } else {
      flagged += f.stuck != 0 ? 1 : 0;
    }
  }
  EXPECT_EQ(flagged, 100U - 9U) << "from the tenth frozen frame on";
}

TEST(Plausibility, RateLimitBelowTheSlopeNeverFlagsAndASpikeFlagsTwice) {
  const double a = 2.0, w = 2 * M_PI * 5.0;  // slope at most a·w
  PlausibilityParams p;
  p.channels[kAccel].max_rate = 1.01 * a * w;
  Plausibility check(p, kDt);
  std::uint64_t flagged = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    Values v{};
    v[kAccel] = a * std::sin(w * static_cast<double>(k) * kDt);
    if (k == 400) v[kAccel] += 1.0;  // 1000 per second above the slope: up at 400, back at 401
    const auto f = check.check(k, v);
    if (f.rate != 0) {
      ++flagged;
      EXPECT_TRUE(k == 400 || k == 401) << k;
    }
  }
  EXPECT_EQ(flagged, 2U);
  EXPECT_EQ(check.counters().rate_onsets[kAccel], 1U) << "one onset: flagged two frames running";
}

TEST(Plausibility, VelocityOffsetIsAMismatchFromTheMthFrame) {
  const double a = 0.05, w = 2 * M_PI * 2.0;
  for (std::uint32_t m : {1U, 3U, 10U}) {
    PlausibilityParams p;
    p.velocity_mismatch_mps = 0.02;  // the trapezoid's error here: a w^3 dt^2 / 12 ~ 2e-6 m/s
    p.mismatch_samples = m;
    Plausibility check(p, kDt);
    std::int64_t first = -1;
    for (std::uint64_t k = 0; k < 800; ++k) {
      const double t = static_cast<double>(k) * kDt;
      Values v{};
      v[kZs] = a * std::sin(w * t);
      v[kDzs] = a * w * std::cos(w * t) + (k >= 500 ? 0.1 : 0.0);  // the average is 0.05 off at 500
      const auto f = check.check(k, v);
      if (f.mismatch != 0 && first < 0) {
        first = static_cast<std::int64_t>(k);
        EXPECT_EQ(f.mismatch, (1U << kZs) | (1U << kDzs)) << "the body's pair";
      }
    }
    EXPECT_EQ(first, 500 + static_cast<std::int64_t>(m) - 1) << "m " << m;
  }
}

TEST(Plausibility, SequenceJumpsAreGapsOfTheFramesSkipped) {
  Plausibility check(PlausibilityParams{}, kDt);
  const Values v{};
  for (std::uint64_t seq : {0ULL, 1ULL, 2ULL, 5ULL, 6ULL, 16ULL}) {
    const auto f = check.check(seq, v);
    EXPECT_EQ(f.frames_missing, seq == 5 ? 2U : seq == 16 ? 9U : 0U) << seq;
  }
  EXPECT_EQ(check.counters().gaps, 2U);
  EXPECT_EQ(check.counters().frames_missing, 11U);
  PlausibilityCounters none{};
  EXPECT_EQ(describe_new_findings(check.counters(), none), "2 frame gap(s) (11 frame(s) missing)");
  EXPECT_EQ(describe_new_findings(check.counters(), check.counters()), "");
}

TEST(Plausibility, BadParametersNameTheirKey) {
  auto keys = [](const Problems& ps) {
    std::string s;
    for (const auto& q : ps) s += q.key + ";";
    return s;
  };
  PlausibilityParams p;
  p.channels[kAccel].stuck_samples = 1;
  p.channels[kZs].max_rate = -1.0;
  p.channels[kDzs].stuck_band = std::numeric_limits<double>::quiet_NaN();
  p.mismatch_samples = 0;
  const std::string k = keys(p.validate());
  EXPECT_NE(k.find("ingest.checks.body_accel.stuck_samples"), std::string::npos) << k;
  EXPECT_NE(k.find("ingest.checks.body_disp.max_rate"), std::string::npos) << k;
  EXPECT_NE(k.find("ingest.checks.body_vel.stuck_band"), std::string::npos) << k;
  EXPECT_NE(k.find("ingest.checks.mismatch_samples"), std::string::npos) << k;
  IngestParams ip;
  ip.velocity_source = VelocitySource::estimated;
  ip.checks.velocity_mismatch_mps = 0.1;
  EXPECT_NE(keys(ip.validate()).find("ingest.checks.velocity_mismatch_mps"), std::string::npos)
      << "estimated velocities follow the positions: nothing to compare";
  ip.checks.velocity_mismatch_mps = 0.0;
  ip.checks.channels[kDzs].stuck_samples = 5;
  EXPECT_NE(keys(ip.validate()).find("ingest.checks.body_vel.stuck_samples"), std::string::npos)
      << "a velocity channel ingest does not read";
}

// Ingest runs the checks on accepted frames only: a rejected (non-finite)
// frame is no sample, so the accepted frames around it are not consecutive
// and a stuck run starts again after it; but it arrived, so it is no gap.
TEST(Plausibility, IngestChecksAcceptedFramesOnly) {
  IngestParams ip;
  ip.checks.channels[kAccel].stuck_samples = 3;
  Ingest ingest(ip);
  SensorFrame f;
  for (std::uint64_t k = 0; k < 9; ++k) {
    f.stamp = {k, static_cast<std::int64_t>(k)};
    f.raw = {};
    f.raw[kAccel] = k == 2 || k == 3 ? std::numeric_limits<double>::quiet_NaN() : 1.0;  // constant wherever accepted
    const PlantState s = ingest.process(f);
    EXPECT_EQ(s.valid, k != 2 && k != 3);
    if (!s.valid) continue;
    const bool stuck = (ingest.last_flags().stuck >> kAccel & 1U) != 0;
    EXPECT_EQ(stuck, k >= 6) << "runs 0-1 and 4-...: the third consecutive accepted frame is 6, frame " << k;
  }
  EXPECT_EQ(ingest.plausibility_counters().gaps, 0U);
  // A frame that never came is one: 8 was the last seen, 11 comes next (9 and 10 missing).
  f.stamp = {11, 11};
  f.raw[kAccel] = 1.0;
  (void)ingest.process(f);
  EXPECT_EQ(ingest.last_flags().frames_missing, 2U);
  EXPECT_EQ(ingest.plausibility_counters().gaps, 1U);
}

}  // namespace
}  // namespace hil::ingest
