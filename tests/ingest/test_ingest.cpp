// Ingest against independent expectations: it inverts the sensor model's
// calibration exactly, rejects what it must with the reason in the mask, and
// its velocity estimate converges to the analytic velocity of a known motion.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "hil/ingest/ingest.h"
#include "hil/model/sensor_model.h"

namespace hil::ingest {
namespace {

constexpr auto ch(SensorChannel c) { return static_cast<std::size_t>(c); }

model::SensorParams calibrated() {
  model::SensorParams p;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    p.channels[i].gain = 0.5 + 0.25 * static_cast<double>(i);
    p.channels[i].offset = -0.01 * static_cast<double>(i);
  }
  return p;
}

PlantTruth some_truth() {
  PlantTruth t;
  t.z_s_m = 0.012;
  t.dz_s_mps = -0.3;
  t.ddz_s_mps2 = 2.5;
  t.z_u_m = -0.004;
  t.dz_u_mps = 0.8;
  t.ddz_u_mps2 = -35.0;
  t.f_a_n = 1500.0;
  t.x_sp_m = 2e-4;
  return t;
}

TEST(Ingest, InvertsTheSensorCalibration) {
  IngestParams ip;
  ip.calibration = calibrated();
  Ingest ingest(ip);
  model::SensorModel sensors(ip.calibration);
  const PlantTruth t = some_truth();
  const PlantState s = ingest.process(sensors.sample(t, {1, 1000}));
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.stamp.frame_seq, 1u);
  EXPECT_NEAR(s.z_s_m, t.z_s_m, 1e-15);
  EXPECT_NEAR(s.dz_s_mps, t.dz_s_mps, 1e-15);
  EXPECT_NEAR(s.ddz_s_mps2, t.ddz_s_mps2, 1e-14);
  EXPECT_NEAR(s.ddz_u_mps2, t.ddz_u_mps2, 1e-13);
  EXPECT_NEAR(s.f_a_n, t.f_a_n, 1e-11);
  EXPECT_NEAR(s.x_sp_m, t.x_sp_m, 1e-16);  // rounding against the 0.07 offset
}

TEST(Ingest, NonFiniteChannelIsRejectedAndTheLastGoodStateHeld) {
  Ingest ingest(IngestParams{});
  model::SensorModel sensors(model::SensorParams{});
  const PlantState good = ingest.process(sensors.sample(some_truth(), {1, 0}));
  SensorFrame bad = sensors.sample(some_truth(), {2, 0});
  bad.raw[ch(SensorChannel::body_accel)] = std::numeric_limits<double>::quiet_NaN();
  const PlantState held = ingest.process(bad);
  EXPECT_FALSE(held.valid);
  EXPECT_EQ(held.reject_mask, 1u << ch(SensorChannel::body_accel));
  EXPECT_EQ(held.stamp.frame_seq, 2u);
  EXPECT_EQ(held.ddz_s_mps2, good.ddz_s_mps2);
  EXPECT_EQ(ingest.counters().non_finite, 1u);
  EXPECT_NE(Ingest::describe_rejection(held.reject_mask).find("body_accel"), std::string::npos);
}

TEST(Ingest, OutOfRangeAndStaleFramesAreRejected) {
  Ingest ingest(IngestParams{});
  model::SensorModel sensors(model::SensorParams{});
  ingest.process(sensors.sample(some_truth(), {5, 0}));
  PlantTruth wild = some_truth();
  wild.f_a_n = 5e4;  // beyond any actuator of this size
  const PlantState r = ingest.process(sensors.sample(wild, {6, 0}));
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reject_mask, 1u << ch(SensorChannel::actuator_force));
  EXPECT_EQ(ingest.counters().out_of_range, 1u);
  // Sequence number 5 again: stale.
  const PlantState st = ingest.process(sensors.sample(some_truth(), {5, 0}));
  EXPECT_FALSE(st.valid);
  EXPECT_TRUE(st.reject_mask & kRejectStale);
  EXPECT_EQ(ingest.counters().stale, 1u);
  EXPECT_EQ(ingest.counters().rejected_frames, 2u);
  EXPECT_EQ(ingest.counters().frames, 3u);
}

TEST(Ingest, EveryChannelAndKindOfBadValueIsClassifiedAsAChannelByChannelCheckWould) {
  // Brute force over channels x values x velocity source, against the plain
  // rule: a checked channel is non-finite (NaN, ±inf), or out of range
  // (outside [min, max], the bounds themselves inside), or good; velocity
  // channels are not checked when velocities are estimated.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const VelocitySource source : {VelocitySource::measured, VelocitySource::estimated}) {
    for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
      IngestParams ip;
      ip.velocity_source = source;
      const ChannelRange r = ip.ranges[i];
      const double step = 1e-9 * (r.max - r.min);
      for (const double value : {nan, inf, -inf, r.max + step, r.min - step, r.max, r.min, 0.5 * (r.min + r.max)}) {
        Ingest ingest(ip);
        model::SensorModel sensors(model::SensorParams{});  // identity calibration: raw = value
        ASSERT_TRUE(ingest.process(sensors.sample(some_truth(), {1, 0})).valid);
        SensorFrame f = sensors.sample(some_truth(), {2, 0});
        f.raw[i] = value;
        const PlantState st = ingest.process(f);
        const bool velocity = i == ch(SensorChannel::body_vel) || i == ch(SensorChannel::wheel_vel);
        const bool checked = !velocity || source == VelocitySource::measured;
        const bool non_finite = checked && !std::isfinite(value);
        const bool out_of_range = checked && std::isfinite(value) && (value < r.min || value > r.max);
        const bool rejected = non_finite || out_of_range;
        SCOPED_TRACE(std::string(model::channel_name(static_cast<SensorChannel>(i))) + " = " + std::to_string(value) +
                     (source == VelocitySource::measured ? " (measured)" : " (estimated)"));
        EXPECT_EQ(st.valid, !rejected);
        EXPECT_EQ(st.reject_mask, rejected ? 1u << i : 0u);
        EXPECT_EQ(ingest.counters().non_finite, non_finite ? 1u : 0u);
        EXPECT_EQ(ingest.counters().out_of_range, out_of_range ? 1u : 0u);
        EXPECT_EQ(ingest.counters().rejected_frames, rejected ? 1u : 0u);
      }
    }
  }
  // Both kinds in one frame: both counted, both bits set, one rejected frame.
  Ingest ingest(IngestParams{});
  model::SensorModel sensors(model::SensorParams{});
  SensorFrame f = sensors.sample(some_truth(), {1, 0});
  f.raw[ch(SensorChannel::body_disp)] = nan;
  f.raw[ch(SensorChannel::spool_pos)] = 1.0;  // beyond ±0.01 m
  const PlantState st = ingest.process(f);
  EXPECT_EQ(st.reject_mask, (1u << ch(SensorChannel::body_disp)) | (1u << ch(SensorChannel::spool_pos)));
  EXPECT_EQ(ingest.counters().non_finite, 1u);
  EXPECT_EQ(ingest.counters().out_of_range, 1u);
  EXPECT_EQ(ingest.counters().rejected_frames, 1u);
}

TEST(Ingest, EstimatedVelocityConvergesToTheAnalyticVelocity) {
  IngestParams ip;
  ip.velocity_source = VelocitySource::estimated;
  Ingest ingest(ip);
  const double w = 2 * std::numbers::pi * 1.5;
  const double a = 0.02;
  double worst = 0.0;
  for (std::uint64_t k = 1; k <= 3000; ++k) {
    const double t = static_cast<double>(k) * ip.sample_period_s;
    SensorFrame f;
    f.stamp = {k, 0};
    f.raw[ch(SensorChannel::body_disp)] = a * std::sin(w * t);
    f.raw[ch(SensorChannel::body_accel)] = -a * w * w * std::sin(w * t);
    f.raw[ch(SensorChannel::body_vel)] = std::nan("");  // no velocity sensor: ignored, not rejected
    const PlantState s = ingest.process(f);
    ASSERT_TRUE(s.valid) << k;
    if (t > 1.0) worst = std::max(worst, std::abs(s.dz_s_mps - a * w * std::cos(w * t)));
  }
  // Exact kinematics (position and acceleration consistent): the tracker's
  // error is the discretisation of a·ω³ over one period, far below 1 % of a·ω.
  EXPECT_LT(worst, 0.01 * a * w);
}

TEST(Ingest, InvalidParametersAreNamed) {
  IngestParams ip;
  ip.tracker_alpha = 0;
  ip.ranges[0] = {1.0, -1.0};
  const Problems p = ip.validate();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].key, "ingest.ranges.body_disp.max");
  EXPECT_EQ(p[1].key, "ingest.tracker_alpha");
  EXPECT_THROW(Ingest{ip}, ConfigError);
}

}  // namespace
}  // namespace hil::ingest
