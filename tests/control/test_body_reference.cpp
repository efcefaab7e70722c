// The force loop's reference height (body_reference.h) against independent
// expectations: the exact discretisation against a fine RK4 of the continuous
// filter, the derivatives against finite differences along a smooth input, the
// low-pass's DC gain and its frequency response in closed loop (ideal
// actuator: the body rides the road's slow content with the filter's gain),
// and the paper mode unchanged bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hil/control/body_reference.h"
#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "test_support.h"

namespace hil::control {
namespace {

constexpr double kT = 1.0e-3;

ReferenceParams following(double corner_hz) {
  ReferenceParams p;
  p.mode = ReferenceMode::road_following;
  p.corner_hz = corner_hz;
  return p;
}

TEST(BodyReference, PaperModeIsZero) {
  BodyReference r(ReferenceParams{}, kT);
  const ReferenceSample s = r.sample(0.05, 0.3, 2.0);
  EXPECT_EQ(s.r, 0.0);
  EXPECT_EQ(s.dr, 0.0);
  EXPECT_EQ(s.ddr, 0.0);
  EXPECT_EQ(s.d3r, 0.0);
  EXPECT_EQ(s.d4r, 0.0);
  EXPECT_EQ(r.fifth_derivative(s, 10.0), 0.0);
}

TEST(BodyReference, ExactDiscretisationMatchesAFineIntegrationOfTheFilter) {
  const double fc = 0.8, w = 2 * std::numbers::pi * fc;
  BodyReference ref(following(fc), kT);
  // Input: a held (zero-order) sequence of wheel positions.
  auto z_u = [](int k) { return 0.04 * std::sin(0.004 * k) + (k > 1500 ? 0.02 : 0.0); };
  double r = z_u(0), dr = 0.0;  // starts at rest on the first sample
  for (int k = 0; k < 4000; ++k) {
    const ReferenceSample s = ref.sample(z_u(k), 0.0, 0.0);
    ASSERT_NEAR(s.r, r, 1e-12) << k;
    ASSERT_NEAR(s.dr, dr, 1e-10) << k;
    ref.advance(z_u(k));
    // The same period by RK4 at T/1000 with the input held.
    const int n = 1000;
    const double h = kT / n, u = z_u(k);
    for (int i = 0; i < n; ++i) {
      auto f = [&](double x, double v) { return std::array<double, 2>{v, w * w * (u - x) - 2 * w * v}; };
      const auto k1 = f(r, dr);
      const auto k2 = f(r + 0.5 * h * k1[0], dr + 0.5 * h * k1[1]);
      const auto k3 = f(r + 0.5 * h * k2[0], dr + 0.5 * h * k2[1]);
      const auto k4 = f(r + h * k3[0], dr + h * k3[1]);
      r += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      dr += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    }
  }
  // DC gain 1: a constant input is reached.
  for (int k = 0; k < 20000; ++k) ref.advance(0.02);
  EXPECT_NEAR(ref.sample(0.02, 0, 0).r, 0.02, 1e-9);
}

TEST(BodyReference, DerivativesMatchFiniteDifferencesAlongTheFilter) {
  // Along a smooth input the derivatives the law uses must be the time
  // derivatives of r, ṙ, r̈, r⃛ (central differences of the samples).
  const double fc = 1.0;
  const double T = 1e-5;  // a fine period: the filter's ZOH input is then nearly the continuous one
  BodyReference ref(following(fc), T);
  const double a = 0.05, wu = 2 * std::numbers::pi * 1.7;
  auto zu = [&](double t) { return a * std::sin(wu * t); };
  auto vu = [&](double t) { return a * wu * std::cos(wu * t); };
  auto au = [&](double t) { return -a * wu * wu * std::sin(wu * t); };
  std::vector<ReferenceSample> s;
  for (int k = 0; k < 200000; ++k) {
    const double t = k * T;
    s.push_back(ref.sample(zu(t), vu(t), au(t)));
    ref.advance(zu(t));
  }
  for (int k = 100000; k < 199000; k += 7919) {
    const double d_r = (s[k + 1].r - s[k - 1].r) / (2 * T);
    const double d_dr = (s[k + 1].dr - s[k - 1].dr) / (2 * T);
    const double d_ddr = (s[k + 1].ddr - s[k - 1].ddr) / (2 * T);
    const double d_d3r = (s[k + 1].d3r - s[k - 1].d3r) / (2 * T);
    EXPECT_NEAR(s[k].dr, d_r, 1e-3 * std::abs(s[k].dr) + 1e-6) << k;
    EXPECT_NEAR(s[k].ddr, d_dr, 2e-3 * std::abs(s[k].ddr) + 1e-4) << k;
    EXPECT_NEAR(s[k].d3r, d_ddr, 5e-3 * std::abs(s[k].d3r) + 1e-2) << k;
    EXPECT_NEAR(s[k].d4r, d_d3r, 1e-2 * std::abs(s[k].d4r) + 1e-1) << k;
  }
}

TEST(BodyReference, InClosedLoopTheBodyRidesTheRoadsSlowContentWithTheFiltersGain) {
  // Ideal actuator, a slow 4 cm road at 0.25 Hz. Paper mode holds the body
  // still; road-following makes z_s follow r, the wheel through the low-pass:
  // amplitude |H(jf/fc)| = 1/(1 + (f/fc)²) of the (nearly road-following) wheel.
  const double f_road = 0.25, fc = 0.5;
  const double expected_gain = 1.0 / (1.0 + std::pow(f_road / fc, 2));
  for (const bool follow : {false, true}) {
    ForceLoopParams p;
    p.period_s = kT;
    if (follow) p.reference = following(fc);
    ForceLoop loop(p);
    test::SineRoad road(0.04, f_road);
    test::IdealCar car(p.vehicle, road);
    const Gains g = recommended_fixed_gains();
    loop.reset(0.0);
    double peak_late = 0.0;
    for (int k = 0; k < 16000; ++k) {
      const double f_now = loop.f_d_n();
      const ForceDemand d = loop.update(car.state(f_now, static_cast<std::uint64_t>(k)), g);
      car.advance(d.f_d_n, d.df_d_nps, kT);
      if (k >= 8000) peak_late = std::max(peak_late, std::abs(car.y()[0]));
    }
    if (follow) {
      EXPECT_NEAR(peak_late / 0.04, expected_gain, 0.05) << "road-following amplitude ratio";
    } else {
      EXPECT_LT(peak_late, 0.002) << "paper mode holds the body at 0";
    }
  }
}

TEST(BodyReference, CornerOutsideItsRangeIsNamed) {
  for (const double bad : {0.0, -1.0, 11.0, std::nan("")}) {
    ReferenceParams p = following(bad);
    const Problems problems = p.validate("force_loop.reference", kT);
    ASSERT_EQ(problems.size(), 1u) << bad;
    EXPECT_EQ(problems[0].key, "force_loop.reference.corner_hz");
  }
  EXPECT_TRUE(following(10.0).validate("r", kT).empty());
  EXPECT_FALSE(following(10.0).validate("r", 0.01).empty());  // above 1/(20 T)
}

}  // namespace
}  // namespace hil::control
