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
  for (int k = 1; k <= 4000; ++k) {
    const double x = std::sin(2 * std::numbers::pi * k / 1000.0);  // amplitude 1 > h
    y = play_output(y, x, h);
    // Output stays within the band around the input.
    ASSERT_LE(std::abs(x - y), h + 1e-15);
    // Slope dy/dx is 0 or 1.
    if (std::abs(x - prev_x) > 1e-12) {
      const double slope = (y - prev_y) / (x - prev_x);
      ASSERT_TRUE(std::abs(slope) < 1e-9 || std::abs(slope - 1.0) < 1e-9) << slope;
    }
    prev_x = x;
    prev_y = y;
  }
}

TEST(PlayOperator, ReversalCrossesTheDeadBandBeforeMoving) {
  const double h = 0.1;
  double y = 0.0;
  // Rising to 1: output follows at x − h.
  for (double x = 0.0; x <= 1.0; x += 0.01) y = play_output(y, x, h);
  EXPECT_NEAR(y, 0.9, 1e-9);
  // Falling by less than 2h: output does not move.
  for (double x = 1.0; x >= 0.81; x -= 0.01) y = play_output(y, x, h);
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
