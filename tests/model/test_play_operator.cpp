#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hil/model/play_operator.h"

namespace hil::model {
namespace {

TEST(PlayOperator, OutputLagsByHalfWidthAndHasSlopeZeroOrOne) {
  const double h = 0.1;  // Fig. 3: a = b = 0.1
  double y = 0.0;
  double prev_x = 0.0;
  double prev_y = 0.0;
  int fractional = 0;
  for (int k = 1; k <= 4000; ++k) {
    const double x = std::sin(2 * std::numbers::pi * k / 1000.0);  // amplitude 1 > h, 4 periods
    y = play_output(y, x, h);
    // Output stays within the band around the input.
    ASSERT_LE(std::abs(x - y), h + 1e-15);
    // Slope dy/dx is 0 or 1, except on the one sample per reversal where the
    // input reaches the band's far edge part-way through the sample.
    if (std::abs(x - prev_x) > 1e-12) {
      const double slope = (y - prev_y) / (x - prev_x);
      ASSERT_GE(slope, -1e-9);
      ASSERT_LE(slope, 1.0 + 1e-9);
      if (std::abs(slope) > 1e-9 && std::abs(slope - 1.0) > 1e-9) ++fractional;
    }
    prev_x = x;
    prev_y = y;
  }
  EXPECT_LE(fractional, 9);  // 8 reversals + the first engagement from rest
}

TEST(PlayOperator, ReversalCrossesTheDeadBandBeforeMoving) {
  const double h = 0.1;
  double y = 0.0;
  // Rising to 1: output follows at x − h.
  for (int k = 0; k <= 100; ++k) y = play_output(y, k * 0.01, h);
  EXPECT_NEAR(y, 0.9, 1e-9);
  // Falling by less than 2h: output does not move.
  for (int k = 100; k >= 81; --k) y = play_output(y, k * 0.01, h);
  EXPECT_NEAR(y, 0.9, 1e-9);
  // Past 2h: output follows at x + h.
  y = play_output(y, 0.5, h);
  EXPECT_NEAR(y, 0.6, 1e-12);
}

TEST(PlayOperator, ZeroWidthIsIdentityAndSlopeReportsEngagement) {
  EXPECT_EQ(play_output(0.3, -0.2, 0.0), -0.2);
  EXPECT_EQ(play_slope(0.0, 0.1, 0.1, +1.0), 1.0);   // at the upper edge, moving up
  EXPECT_EQ(play_slope(0.0, 0.05, 0.1, +1.0), 0.0);  // inside the band
  EXPECT_EQ(play_slope(0.0, -0.1, 0.1, -1.0), 1.0);  // at the lower edge, moving down
}

}  // namespace
}  // namespace hil::model
