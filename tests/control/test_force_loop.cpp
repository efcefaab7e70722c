// Force loop (step 1) against independent expectations: Theorem 1's reaching
// time on an ideal actuator integrated by the test's own RK4, ṡ = −η sat(s/φ)
// by finite differences of the closed-form surface, f̈_d against a finite
// difference of ḟ_d, anti-windup equilibria, holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "test_support.h"

namespace hil::control {
namespace {

using test::IdealCar;

constexpr double kT = 1.0e-3;  // controller period

ForceLoopParams nominal_params() {
  ForceLoopParams p;
  p.period_s = kT;
  return p;
}

struct Trace {
  std::vector<double> t, s, df, ddf, f_d;
  std::vector<bool> saturated;
};

/// Closed loop force loop + ideal actuator for `duration` seconds.
Trace run_ideal(ForceLoop& loop, IdealCar& car, const Gains& gains, double f_d0, double duration) {
  loop.reset(f_d0);
  Trace tr;
  const int n = static_cast<int>(std::lround(duration / kT));
  for (int k = 0; k <= n; ++k) {
    // The ideal actuator's force at t_k is the demand published at t_k.
    const double f_now = loop.f_d_n();
    const ForceDemand d = loop.update(car.state(f_now, static_cast<std::uint64_t>(k)), gains);
    EXPECT_DOUBLE_EQ(d.f_d_n, f_now);
    tr.t.push_back(car.t());
    tr.s.push_back(d.s);
    tr.df.push_back(d.df_d_nps);
    tr.ddf.push_back(d.ddf_d_nps2);
    tr.f_d.push_back(d.f_d_n);
    tr.saturated.push_back(d.saturated);
    car.advance(d.f_d_n, d.df_d_nps, kT);
  }
  return tr;
}

struct Initial {
  IdealCar::Y y;
  double f_d0;
};

const std::vector<Initial>& initial_conditions() {
  static const std::vector<Initial> ics{
      {{0.05, 0.0, 0.0, 0.0}, 0.0},     // body displaced 5 cm
      {{-0.03, 0.4, 0.0, 0.0}, 0.0},    // body moving up
      {{0.0, 0.0, 0.02, -0.5}, 0.0},    // wheel hop
      {{0.02, -0.2, -0.01, 0.3}, 500.0},  // mixed, actuator preloaded
      {{0.0, 0.0, 0.0, 0.0}, -1500.0},  // at rest, actuator pushing down
  };
  return ics;
}

// Theorem 1: |s| <= φ is reached within |s(0)|/ε and never left. With the
// boundary layer the sharper bound is (|s(0)| − φ)/ε. Discretisation allowance:
// one controller period (s is only checked at samples), and a residual slope
// `r` the sampled law cannot see: on a moving road with measured z̈_u it is the
// road's share of the wheel jerk over half a period,
//   r = ½ T (λ3 b_s/m_s) max|k_t ż_r + b_t z̈_r|/m_u,
// so ṡ <= −(ε − r) outside the layer: t_reach <= (|s(0)| − φ)/(ε − r) + T.
// On a constant road r is the O(T²) remainder of the midpoint-corrected rate,
// below 0.5 % of ε (SurfaceDerivativeMatchesReachingLaw): r = 0.005 ε there.
// `scale` shrinks the initial conditions so that the demand stays inside the
// force limit (the theorem knows no saturation; the test asserts it is not hit).
void expect_reaching(const Gains& gains, ForceLoopParams params, const road::Road& road, double scale,
                     double r = 0.0) {
  ForceLoop loop(params);
  for (const Initial& ic : initial_conditions()) {
    IdealCar car(params.vehicle, road);
    const IdealCar::Y y0{scale * ic.y[0], scale * ic.y[1], scale * ic.y[2], scale * ic.y[3]};
    car.set(y0, 0.0);
    const double f_d0 = scale * ic.f_d0;
    const double s0 = gains.lambda1 * y0[0] + gains.lambda2 * y0[1] + gains.lambda3 * car.state(f_d0, 0).ddz_s_mps2;
    const double bound = std::abs(s0) / (gains.eps_force - r) + kT + 1e-9;
    const double sharp = std::max(0.0, std::abs(s0) - gains.phi_force) / (gains.eps_force - r) + kT + 1e-9;
    const Trace tr = run_ideal(loop, car, gains, f_d0, bound + 1.0);
    ASSERT_NEAR(tr.s[0], s0, 1e-12 * (1.0 + std::abs(s0)));
    std::size_t k_in = tr.s.size();
    for (std::size_t k = 0; k < tr.s.size(); ++k) {
      if (std::abs(tr.s[k]) <= gains.phi_force) {
        k_in = k;
        break;
      }
    }
    for (bool sat : tr.saturated) ASSERT_FALSE(sat) << "the test must not need the anti-windup, s0 = " << s0;
    ASSERT_LT(k_in, tr.s.size()) << "never reached the layer, s0 = " << s0;
    EXPECT_LE(tr.t[k_in], bound) << "s0 = " << s0;
    EXPECT_LE(tr.t[k_in], sharp) << "s0 = " << s0;
    for (std::size_t k = k_in; k < tr.s.size(); ++k) {
      ASSERT_LE(std::abs(tr.s[k]), gains.phi_force) << "left the layer at t = " << tr.t[k] << ", s0 = " << s0;
    }
  }
}

/// r of expect_reaching for z_r = A sin(ω t).
double sine_road_residual(const ForceLoopParams& p, const Gains& g, double amplitude_m, double frequency_hz) {
  const auto& v = p.vehicle;
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const double road_jerk = (v.k_t_npm * amplitude_m * w + v.b_t_nspm * amplitude_m * w * w) / v.m_u_kg;
  return 0.5 * kT * g.lambda3 * v.b_s_nspm / v.m_s_kg * road_jerk;
}

// Eq. (37)'s slow surface needs far more force per unit of s: the initial
// conditions are scaled to 20 % to stay inside ±0.95 P_s A_p.
TEST(ForceLoop, ReachesLayerWithinTheoremBoundPaperGains) {
  const Gains g = paper_initial_gains();
  expect_reaching(g, nominal_params(), test::ConstantRoad(0.0), 0.2, 0.005 * g.eps_force);
}

TEST(ForceLoop, ReachesLayerWithinTheoremBoundRecommendedGains) {
  const Gains g = recommended_fixed_gains();
  expect_reaching(g, nominal_params(), test::ConstantRoad(0.0), 1.0, 0.005 * g.eps_force);
}

TEST(ForceLoop, ReachesLayerOnAMovingRoadWithMeasuredWheelAccel) {
  const ForceLoopParams p = nominal_params();
  const Gains g = recommended_fixed_gains();
  expect_reaching(g, p, test::SineRoad(0.04, 1.5), 1.0, sine_road_residual(p, g, 0.04, 1.5));
}

// Modelled z̈_u: the road is unknown, |f_dis| = |b_t ż_r + k_t z_r|/m_u <= 113 m/s²
// here, below the configured 140, so η = ε + (λ3 b_s/m_s)·140 keeps Theorem 1.
TEST(ForceLoop, ReachesLayerWithModelledWheelAccelAndBoundedRoad) {
  ForceLoopParams p = nominal_params();
  p.wheel_accel_source = WheelAccelSource::model;
  p.f_dis_bound_mps2 = 140.0;
  const test::SineRoad road(0.04, 1.0);
  const auto& v = p.vehicle;
  ASSERT_LT((v.b_t_nspm * 0.04 * 2 * std::numbers::pi + v.k_t_npm * 0.04) / v.m_u_kg, p.f_dis_bound_mps2);
  Gains g = recommended_fixed_gains();
  expect_reaching(g, p, road, 1.0);
  ForceLoop loop(p);
  EXPECT_NEAR(loop.eta(g), g.eps_force + g.lambda3 * v.b_s_nspm / v.m_s_kg * 140.0, 1e-12);
}

/// K of ṡ = K + (λ3/m_s) ḟ_a (docs/model.md §4, "Force loop"), from the
/// true state: the known part of the surface's derivative.
double known_part(const model::VehicleParams& v, const Gains& g, const PlantState& x) {
  return g.lambda1 * x.dz_s_mps + g.lambda2 * x.ddz_s_mps2 +
         g.lambda3 / v.m_s_kg *
             (-v.b_s_nspm * x.ddz_s_mps2 + v.b_s_nspm * x.ddz_u_mps2 - v.k_s_npm * x.dz_s_mps + v.k_s_npm * x.dz_u_mps);
}

struct SlopeCheck {
  double worst = 0.0;          ///< max |Δs/T + η sat(s/φ)|
  double worst_vs_euler = 0.0; ///< max |Δs/T + η sat(s/φ) − ½ ΔK|
  double max_half_dK = 0.0;    ///< max ½|ΔK|
  std::size_t samples = 0;
};

/// ṡ by finite differences of the closed-form surface (15) along a trajectory.
SlopeCheck surface_slope(const Gains& g, bool midpoint, const road::Road& road, const IdealCar::Y& y0) {
  ForceLoopParams p = nominal_params();
  p.midpoint_correction = midpoint;
  ForceLoop loop(p);
  IdealCar car(p.vehicle, road);
  car.set(y0, 0.0);
  loop.reset(0.0);
  SlopeCheck out;
  double s_prev = 0.0, K_prev = 0.0, law_prev = 0.0;
  bool have_prev = false;
  for (int k = 0; k <= 2000; ++k) {
    const PlantState st = car.state(loop.f_d_n(), static_cast<std::uint64_t>(k));
    const ForceDemand d = loop.update(st, g);
    const double s = g.lambda1 * st.z_s_m + g.lambda2 * st.dz_s_mps + g.lambda3 * st.ddz_s_mps2;  // (15)
    const double K = known_part(p.vehicle, g, st);
    if (have_prev) {
      const double fd = (s - s_prev) / kT;
      out.worst = std::max(out.worst, std::abs(fd - law_prev));
      out.worst_vs_euler = std::max(out.worst_vs_euler, std::abs(fd - law_prev - 0.5 * (K - K_prev)));
      out.max_half_dK = std::max(out.max_half_dK, 0.5 * std::abs(K - K_prev));
      ++out.samples;
    }
    // The law is only in force while the clamp is not.
    have_prev = !d.saturated;
    s_prev = s;
    K_prev = K;
    law_prev = -loop.eta(g) * std::clamp(s / g.phi_force, -1.0, 1.0);
    car.advance(d.f_d_n, d.df_d_nps, kT);
  }
  return out;
}

// Along the ideal-actuator trajectory s[k+1] − s[k] = T(K[k] + c ḟ_d[k]) +
// ∫(K(t) − K[k])dt. Plain eq. (24) at t_k (midpoint_correction = false) leaves
// the second term: the difference quotient is −η sat + ½ΔK + O(T²), an O(T)
// error of about ½|ΔK| (5 % of ε at this wheel hop). The midpoint-corrected rate
// cancels it on a constant road, to O(T²); on a moving road what remains is the
// road's share of ΔK, which no sampled law can see: r of expect_reaching.
TEST(ForceLoop, SurfaceDerivativeMatchesReachingLaw) {
  const IdealCar::Y y0{0.03, -0.2, 0.01, 0.2};
  for (const Gains& g : {paper_initial_gains(), recommended_fixed_gains()}) {
    const test::ConstantRoad flat(0.01);
    const SlopeCheck corrected = surface_slope(g, true, flat, y0);
    const SlopeCheck euler = surface_slope(g, false, flat, y0);
    ASSERT_GT(corrected.samples, 1000u);
    EXPECT_LT(corrected.worst, 0.1);                  // 0.5 % of ε = 20
    EXPECT_LT(corrected.worst, 0.05 * euler.worst);   // the correction removes the O(T) term
    EXPECT_LT(euler.worst_vs_euler, 0.1);             // and the O(T) term is ½ΔK

    const test::SineRoad road(0.02, 2.0);
    const SlopeCheck moving = surface_slope(g, true, road, y0);
    const double r = sine_road_residual(nominal_params(), g, 0.02, 2.0);
    EXPECT_LT(moving.worst, r + 0.02);
  }
}

// f̈_d (analytic, wheel jerk from eq. 2) against the central difference of ḟ_d
// on a constant road (there the neglected road-rate term ḟ_dis is exactly 0),
// with and without the midpoint correction. Error budget: the analytic form
// assumes the continuous closed loop (ṡ = −η sat, ḟ_a = ḟ_d), which the sampled
// loop follows to O(T): relative error of order ½ T ω with ω ≈ 56 rad/s the
// wheel mode, 2.8 %; we allow 2 % of the largest |f̈_d| (the central difference
// itself is O(T²)). Samples next to a layer-boundary crossing (where f̈_d jumps)
// are skipped. Negative control: dropping the wheel jerk — the term b_s z⃛_u of
// f̈_d — would be wrong by far more than the tolerance here.
TEST(ForceLoop, SecondDerivativeMatchesFiniteDifferenceOfRate) {
  for (const Gains& g : {paper_initial_gains(), recommended_fixed_gains()}) {
    for (bool midpoint : {true, false}) {
      ForceLoopParams p = nominal_params();
      p.midpoint_correction = midpoint;
      ForceLoop loop(p);
      const test::ConstantRoad road(0.02);
      IdealCar car(p.vehicle, road);
      car.set({0.03, 0.1, 0.0, -0.6}, 0.0);  // wheel hop
      std::vector<double> a_u;
      loop.reset(0.0);
      Trace tr;
      for (int k = 0; k <= 2000; ++k) {
        const PlantState st = car.state(loop.f_d_n(), static_cast<std::uint64_t>(k));
        const ForceDemand d = loop.update(st, g);
        tr.s.push_back(d.s);
        tr.df.push_back(d.df_d_nps);
        tr.ddf.push_back(d.ddf_d_nps2);
        tr.saturated.push_back(d.saturated);
        a_u.push_back(st.ddz_u_mps2);
        car.advance(d.f_d_n, d.df_d_nps, kT);
      }
      double worst = 0.0, scale = 0.0, wheel_term = 0.0;
      for (std::size_t k = 1; k + 1 < tr.s.size(); ++k) {
        const bool in0 = std::abs(tr.s[k - 1]) < g.phi_force, in1 = std::abs(tr.s[k]) < g.phi_force,
                   in2 = std::abs(tr.s[k + 1]) < g.phi_force;
        if (in0 != in1 || in1 != in2) continue;
        if (tr.saturated[k - 1] || tr.saturated[k] || tr.saturated[k + 1]) continue;
        const double fd = (tr.df[k + 1] - tr.df[k - 1]) / (2.0 * kT);
        worst = std::max(worst, std::abs(fd - tr.ddf[k]));
        scale = std::max(scale, std::abs(fd));
        wheel_term = std::max(wheel_term, p.vehicle.b_s_nspm * std::abs(a_u[k + 1] - a_u[k - 1]) / (2.0 * kT));
      }
      EXPECT_LT(worst, 0.02 * scale) << "midpoint " << midpoint;
      EXPECT_GT(wheel_term, 20.0 * worst) << "midpoint " << midpoint;
    }
  }
}

TEST(ForceLoop, ClampStopsIntegrationInTheSaturatingDirectionOnly) {
  ForceLoopParams p = nominal_params();
  p.anti_windup.back_calculation = false;
  ForceLoop loop(p);
  const Gains g = recommended_fixed_gains();
  // Body pushed up hard and the actuator not following (f_a stays 0): the law
  // keeps asking for force downwards... s > 0 ⇒ ḟ_d < 0.
  PlantState st;
  st.z_s_m = 0.1;
  st.ddz_s_mps2 = 5.0;
  loop.reset(0.0);
  ForceDemand d{};
  int k_sat = -1;
  for (int k = 0; k < 5000; ++k) {
    d = loop.update(st, g);
    ASSERT_GE(d.f_d_n, -loop.force_limit_n());
    if (d.saturated && k_sat < 0) k_sat = k;
  }
  ASSERT_GE(k_sat, 0);
  EXPECT_DOUBLE_EQ(d.f_d_n, -loop.force_limit_n());
  EXPECT_DOUBLE_EQ(d.df_d_nps, 0.0);
  EXPECT_DOUBLE_EQ(d.ddf_d_nps2, 0.0);
  EXPECT_NEAR(loop.force_limit_n(), 0.95 * p.actuator.P_s_pa * p.actuator.A_p_m2, 1e-9);
  // Reverse the surface: integration resumes at once (no stored excess).
  st.z_s_m = -0.1;
  st.ddz_s_mps2 = -5.0;
  d = loop.update(st, g);
  EXPECT_FALSE(d.saturated);
  EXPECT_GT(d.df_d_nps, 0.0);
  EXPECT_GT(loop.f_d_n(), -loop.force_limit_n());
}

// Back-calculation: with the actuator stuck at f_a = 0 and a constant law rate
// ḟ_law, f_d settles where ḟ_law + (f_a − f_d + E)/T_bc = 0, i.e.
// f_d = −E + T_bc ḟ_law (ḟ_law < 0), instead of winding up to the clamp.
TEST(ForceLoop, BackCalculationSettlesAtDerivedEquilibrium) {
  ForceLoopParams p = nominal_params();
  p.midpoint_correction = false;  // keeps ḟ_law in the closed form below
  p.anti_windup.back_calculation = true;
  p.anti_windup.back_calc_threshold_n = 200.0;
  p.anti_windup.back_calc_time_s = 0.1;
  ForceLoop loop(p);
  Gains g = recommended_fixed_gains();
  PlantState st;
  st.z_s_m = 0.0;
  st.ddz_s_mps2 = 2.0;  // s = 2 > φ: ḟ_law = −(m_s/λ3)(K + ε) with K = λ2 x3 − (λ3 b_s/m_s) x3
  const double K = g.lambda2 * 2.0 - g.lambda3 * p.vehicle.b_s_nspm / p.vehicle.m_s_kg * 2.0;
  const double df_law = -(p.vehicle.m_s_kg / g.lambda3) * (K + g.eps_force);
  loop.reset(0.0);
  ForceDemand d{};
  for (int k = 0; k < 3000; ++k) d = loop.update(st, g);
  const double expected = -200.0 + 0.1 * df_law;
  ASSERT_GT(expected, -loop.force_limit_n());
  EXPECT_NEAR(d.f_d_n, expected, 1e-6 * std::abs(expected));
  EXPECT_NEAR(d.df_d_nps, 0.0, 1e-6);
  EXPECT_FALSE(d.saturated);
}

TEST(ForceLoop, HoldsOnInvalidStateNonFiniteInputAndBadGains) {
  ForceLoop loop(nominal_params());
  const Gains g = recommended_fixed_gains();
  PlantState st;
  st.ddz_s_mps2 = 1.0;
  loop.reset(100.0);
  loop.update(st, g);
  const double f_held = loop.f_d_n();
  PlantState bad = st;
  bad.valid = false;
  bad.stamp.frame_seq = 42;
  ForceDemand d = loop.update(bad, g);
  EXPECT_EQ(d.stamp.frame_seq, 42u);
  EXPECT_DOUBLE_EQ(d.f_d_n, f_held);
  EXPECT_DOUBLE_EQ(d.df_d_nps, 0.0);
  bad = st;
  bad.dz_u_mps = std::numeric_limits<double>::quiet_NaN();
  d = loop.update(bad, g);
  EXPECT_DOUBLE_EQ(d.f_d_n, f_held);
  Gains gb = g;
  gb.lambda3 = 0.0;
  d = loop.update(st, gb);
  EXPECT_DOUBLE_EQ(d.f_d_n, f_held);
  EXPECT_EQ(loop.hold_count(), 3u);
  EXPECT_DOUBLE_EQ(loop.f_d_n(), f_held);
}

TEST(ForceLoop, OutputCarriesTheStateStamp) {
  ForceLoop loop(nominal_params());
  PlantState st;
  st.stamp = {7, 123456789};
  const ForceDemand d = loop.update(st, recommended_fixed_gains());
  EXPECT_EQ(d.stamp.frame_seq, 7u);
  EXPECT_EQ(d.stamp.frame_stamp_ns, 123456789);
}

TEST(ForceLoop, ResetClampsToTheForceLimit) {
  ForceLoop loop(nominal_params());
  loop.reset(1e9);
  EXPECT_DOUBLE_EQ(loop.f_d_n(), loop.force_limit_n());
  loop.reset(std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(loop.f_d_n(), 0.0);
}

}  // namespace
}  // namespace hil::control
