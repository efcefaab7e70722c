// The saturation-aware bypass blend (bypass_blend.h) against independent
// expectations: the flow part of the utilisation against a brute-force
// integration of the spool's lag and the valve's flow, and the blend's
// stated guarantees checked over long random input sequences (brute force):
// a saturated valve never has a closed bypass for longer than
// open_after_periods, the command is continuous (bounded ramps), it changes
// direction at most once per min_open_s, and it closes when the valve can follow.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hil/control/bypass_blend.h"

namespace hil::control {
namespace {

constexpr double kT = 1.0e-3;

TEST(BypassBlend, FlowUtilisationMatchesABruteForceSpoolAndFlowIntegration) {
  // Independent: the spool's lag ẋ = (σ x_max − x)/τ by forward Euler at 1 µs,
  // the valve's volume Σ (γ/α) σ x sqrt(P_s − σ f_a/A_p) dt, the tolerance volume
  // F_tol/(α A_p), and u = |Q_req| H / (V_valve + V_tol).
  const model::ActuatorParams a;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> vel(-1.5, 1.5), force(-3000.0, 3000.0), spool(-1.0, 1.0), dfd(-2e5, 2e5);
  for (int c = 0; c < 40; ++c) {
    BlendInput in;
    in.susp_vel_mps = vel(rng);
    in.f_a_n = force(rng);
    in.x_sp_m = spool(rng) * a.spool_stroke_m;
    in.df_d_nps = dfd(rng);
    const double H = 0.01, f_tol = 300.0;
    const double alpha_A_p = a.alpha_npm5 * a.A_p_m2;
    const double q_req = a.A_p_m2 * in.susp_vel_mps + (in.df_d_nps + a.beta_per_s * in.f_a_n) / alpha_A_p;
    const double sigma = q_req >= 0 ? 1.0 : -1.0;
    const double drop = std::max(0.0, a.P_s_pa - sigma * in.f_a_n / a.A_p_m2);
    double x = in.x_sp_m, volume = 0.0;
    const int n = 100000;
    const double dt = H / n;
    for (int k = 0; k < n; ++k) {
      const double x_mid = x + 0.5 * dt * (sigma * a.spool_stroke_m - x) / a.tau_s;
      volume += dt * (a.gamma / a.alpha_npm5) * sigma * x_mid * std::sqrt(drop);
      x += dt * (sigma * a.spool_stroke_m - x_mid) / a.tau_s;  // midpoint rule: O(dt²)
    }
    const double capacity = volume + f_tol / alpha_A_p;
    const double expected =
        capacity > 0 ? std::abs(q_req) * H / capacity : std::numeric_limits<double>::infinity();
    const double u = valve_utilisation(a, H, f_tol, in);
    if (std::isinf(expected)) {
      EXPECT_TRUE(std::isinf(u)) << c;
    } else {
      EXPECT_NEAR(u, expected, 1e-6 * std::max(1.0, expected)) << c;
    }
  }
}

/// Inputs whose index U is a chosen value: only the force error acts
/// (|f_a − f_d| = U · error_open_n, the valve at rest with no flow needed).
BlendInput with_index(const BypassBlendParams& p, double u) {
  BlendInput in;
  in.f_a_n = 0.0;
  in.f_d_n = u * p.error_open_n;
  return in;
}

TEST(BypassBlend, GuaranteesHoldOverRandomInputs) {
  const BypassBlendParams p;
  const model::ActuatorParams a;
  BypassBlend blend(p, a, kT);
  std::mt19937_64 rng(11);
  // A random walk of U around both thresholds with bursts, 200 s of periods.
  std::uniform_real_distribution<double> step(-0.25, 0.25);
  std::uniform_int_distribution<int> burst(0, 400);
  double u = 0.5;
  int above_run = 0;
  double prev_cmd = 0.0;
  int last_direction = 0;  // +1 rising, −1 falling
  double last_reversal_t = -1e9;
  double min_reversal_gap = 1e9;
  std::uint64_t saturated_steps = 0;
  for (int k = 0; k < 200000; ++k) {
    u = std::clamp(u + step(rng), 0.0, 2.0);
    if (burst(rng) == 0) u = 1.8;
    const double cmd = blend.update(with_index(p, u));
    const double t = k * kT;
    above_run = u > p.open_above ? above_run + 1 : 0;
    if (above_run > 0) ++saturated_steps;
    // 1. A saturated valve has a commanded bypass after open_after_periods.
    if (above_run >= p.open_after_periods) {
      ASSERT_GT(cmd, 0.0) << "k " << k;
    }
    // 2. Continuous: bounded ramps.
    ASSERT_LE(cmd - prev_cmd, kT / p.open_time_s + 1e-12) << k;
    ASSERT_LE(prev_cmd - cmd, kT / p.close_time_s + 1e-12) << k;
    ASSERT_GE(cmd, 0.0);
    ASSERT_LE(cmd, 1.0);
    // 3. Falling starts at least min_open_s after the last rise started.
    const int dir = cmd > prev_cmd ? 1 : (cmd < prev_cmd ? -1 : 0);
    if (dir != 0 && dir != last_direction) {
      if (dir == -1) min_reversal_gap = std::min(min_reversal_gap, t - last_reversal_t);
      last_reversal_t = t;
      last_direction = dir;
    }
    prev_cmd = cmd;
  }
  EXPECT_GT(blend.openings(), 100u);
  EXPECT_GT(saturated_steps, 1000u);
  EXPECT_GE(min_reversal_gap, p.min_open_s - 1e-9);
}

TEST(BypassBlend, ClosesWhenTheValveCanFollowAndStaysClosedBelowTheHysteresis) {
  const BypassBlendParams p;
  BypassBlend blend(p, model::ActuatorParams{}, kT);
  for (int k = 0; k < 10; ++k) blend.update(with_index(p, 1.5));
  EXPECT_GT(blend.command(), 0.0);
  // Between the thresholds it stays open ...
  for (int k = 0; k < 500; ++k) blend.update(with_index(p, 0.5 * (p.open_above + p.close_below)));
  EXPECT_EQ(blend.command(), 1.0);
  // ... below close_below it closes within the ramp time, and stays closed.
  const int ramp = static_cast<int>(std::ceil(p.close_time_s / kT));
  for (int k = 0; k < ramp + 1; ++k) blend.update(with_index(p, 0.3));
  EXPECT_EQ(blend.command(), 0.0);
  EXPECT_EQ(blend.phase(), BypassBlend::Phase::closed);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(blend.update(with_index(p, 0.95 * p.open_above)), 0.0);
}

TEST(BypassBlend, ForceLimitAndBrokenInputOpenIt) {
  const BypassBlendParams p;
  BypassBlend blend(p, model::ActuatorParams{}, kT);
  BlendInput in;
  in.force_saturated = true;
  for (int k = 0; k < p.open_after_periods; ++k) blend.update(in);
  EXPECT_GT(blend.command(), 0.0);
  BypassBlend other(p, model::ActuatorParams{}, kT);
  BlendInput nan;
  nan.susp_vel_mps = std::nan("");
  for (int k = 0; k < p.open_after_periods; ++k) other.update(nan);
  EXPECT_GT(other.command(), 0.0);
  BypassBlendParams off = p;
  off.enabled = false;
  BypassBlend none(off, model::ActuatorParams{}, kT);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(none.update(in), 0.0);
}

TEST(BypassBlend, InvalidParametersAreNamed) {
  BypassBlendParams p;
  p.open_above = 0.5;  // below close_below: no hysteresis
  p.open_time_s = 1e-5;
  p.horizon_s = 5.0;
  const Problems problems = p.validate("valve_loop.blend", kT);
  auto has = [&](const std::string& key) {
    for (const auto& q : problems) {
      if (q.key == key) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("valve_loop.blend.open_above"));
  EXPECT_TRUE(has("valve_loop.blend.open_time_s"));
  EXPECT_TRUE(has("valve_loop.blend.horizon_s"));
  EXPECT_EQ(problems.size(), 3u);
}

}  // namespace
}  // namespace hil::control
