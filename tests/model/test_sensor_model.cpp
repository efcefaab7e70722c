#include <gtest/gtest.h>

#include <cmath>

#include "hil/model/sensor_model.h"

namespace hil::model {
namespace {

TEST(SensorModel, NoiselessIdentityCalibrationReportsTruthExactly) {
  SensorModel m(SensorParams{});
  PlantTruth t;
  t.z_s_m = 0.01;
  t.dz_s_mps = -0.2;
  t.ddz_s_mps2 = 3.0;
  t.z_u_m = 0.004;
  t.dz_u_mps = 0.7;
  t.ddz_u_mps2 = -40.0;
  t.f_a_n = 1234.5;
  t.x_sp_m = 1e-4;
  const SensorFrame f = m.sample(t, {7, 123});
  EXPECT_EQ(f.stamp.frame_seq, 7u);
  const auto truth = truth_channels(t);
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) EXPECT_EQ(f.raw[i], truth[i]);
}

TEST(SensorModel, NoiseHasConfiguredStatisticsAndIsSeeded) {
  SensorParams p;
  p.channels[2].noise_std = 0.5;
  p.channels[2].gain = 2.0;
  p.channels[2].offset = 1.0;
  p.seed = 99;
  SensorModel a(p);
  SensorModel b(p);
  PlantTruth t;
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double ra = a.sample(t, {}).raw[2];
    ASSERT_EQ(ra, b.sample(t, {}).raw[2]);
    const double si = ra * 2.0 + 1.0;  // invert the calibration
    sum += si;
    sum2 += si * si;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.5, 0.01);
}

TEST(SensorModel, RejectsZeroGainAndNegativeNoise) {
  SensorParams p;
  p.channels[0].gain = 0.0;
  p.channels[3].noise_std = -1.0;
  const Problems problems = p.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].key, "sensors.body_disp.gain");
  EXPECT_EQ(problems[1].key, "sensors.wheel_disp.noise_std");
}

}  // namespace
}  // namespace hil::model
