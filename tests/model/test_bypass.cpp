// The bypass and the blow-off (BypassParams) against independent expectations:
// the orifice law at constant load pressure, the closed-form pressure decay
// through a constant opening, the lag's exact solution, the blow-off's
// steady state against the valve (solved here by bisection), the energy
// balance of the oil column with the bypass open (the actuator only
// dissipates), and a fully open bypass against the passive suspension.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "hil/model/quarter_car_plant.h"

namespace hil::model {
namespace {

/// A road held at a constant height.
class FlatRoad final : public road::Road {
 public:
  road::RoadPoint sample(double) const override { return {0.0, 0.0}; }
  std::string describe() const override { return "flat"; }
};

/// Smooth random-looking road: a sum of incommensurate sines, 0.5 to 12 Hz at
/// the wheel, several centimetres (the bypass must handle fast suspension motion).
class SinesRoad final : public road::Road {
 public:
  road::RoadPoint sample(double t) const override {
    double z = 0.0, dz = 0.0;
    for (const auto& [amp, hz] : kTerms) {
      const double w = 2.0 * std::numbers::pi * hz;
      z += amp * std::sin(w * t);
      dz += amp * w * std::cos(w * t);
    }
    return {z, dz};
  }
  std::string describe() const override { return "sines"; }

 private:
  static constexpr std::pair<double, double> kTerms[] = {{0.03, 0.7}, {0.01, 2.3}, {0.004, 8.9}, {0.002, 12.1}};
};

TEST(BypassFlow, FollowsTheOrificeLawAtConstantLoadPressure) {
  const BypassParams b;
  const double K = b.rated_flow_lpm / 60000.0 / std::sqrt(b.rated_drop_bar * 1e5);
  // Fully open at the rated drop: the rated flow, both directions.
  EXPECT_NEAR(bypass_flow_m3ps(b, 1.0, b.rated_drop_bar * 1e5), b.rated_flow_lpm / 60000.0, 1e-15);
  EXPECT_NEAR(bypass_flow_m3ps(b, 1.0, -b.rated_drop_bar * 1e5), -b.rated_flow_lpm / 60000.0, 1e-15);
  const double p_tr = b.transition_bar * 1e5;
  for (const double o : {0.01, 0.3, 1.0}) {
    for (const double p : {2.0 * p_tr, 10e5, 80e5}) {
      EXPECT_NEAR(bypass_flow_m3ps(b, o, p), K * o * std::sqrt(p), 1e-12 * K * o * std::sqrt(p)) << o << " " << p;
    }
    // Laminar below the transition: linear, and continuous at it.
    EXPECT_NEAR(bypass_flow_m3ps(b, o, 0.25 * p_tr), 0.25 * K * o * std::sqrt(p_tr), 1e-18);
    EXPECT_NEAR(bypass_flow_m3ps(b, o, p_tr * (1 - 1e-12)), bypass_flow_m3ps(b, o, p_tr * (1 + 1e-12)), 1e-15);
  }
  EXPECT_EQ(bypass_flow_m3ps(b, 0.0, 50e5), 0.0);
  BypassParams off = b;
  off.enabled = false;
  EXPECT_EQ(bypass_flow_m3ps(off, 1.0, 50e5), 0.0);
}

TEST(BypassFlow, BlowOffCracksAtItsPressureAndPassesTheValveFlowAtSupply) {
  const BypassParams b;
  const ActuatorParams a;
  const double p_c = b.crack_ratio * a.P_s_pa;
  EXPECT_EQ(blow_off_flow_m3ps(b, a, 0.99 * p_c), 0.0);
  EXPECT_EQ(blow_off_flow_m3ps(b, a, -0.99 * p_c), 0.0);
  EXPECT_NEAR(blow_off_flow_m3ps(b, a, a.P_s_pa), a.full_stroke_flow_m3ps(a.P_s_pa), 1e-15);
  EXPECT_NEAR(blow_off_flow_m3ps(b, a, -a.P_s_pa), -a.full_stroke_flow_m3ps(a.P_s_pa), 1e-15);
}

/// Body and wheel held, spool centred (no valve flow), β = 0, no blow-off:
/// only the bypass moves f_a.
PlantParams blocked_with_bypass(double time_constant_s) {
  PlantParams p;
  p.hold_mechanics = true;
  p.actuator.beta_per_s = 0.0;
  p.actuator.backlash_enabled = false;
  p.bypass.blow_off = false;
  p.bypass.time_constant_s = time_constant_s;
  return p;
}

TEST(Bypass, OpeningFollowsTheLagsExactSolutionAndSeats) {
  PlantParams p = blocked_with_bypass(0.01);
  FlatRoad road;
  QuarterCarPlant plant(p, road);
  plant.set_bypass_command(1.0);
  for (int k = 1; k <= 30; ++k) {
    plant.advance(0.0, 1e-3);
    EXPECT_NEAR(plant.bypass_opening(), 1.0 - std::exp(-k * 1e-3 / 0.01), 1e-12) << "ms " << k;
  }
  plant.set_bypass_command(0.0);
  const double o0 = plant.bypass_opening();
  for (int k = 1; k <= 30; ++k) {
    plant.advance(0.0, 1e-3);
    EXPECT_NEAR(plant.bypass_opening(), o0 * std::exp(-k * 1e-3 / 0.01), 1e-12) << "ms " << k;
  }
  // Below the seat opening (1e-3: after ln(o0/1e-3)·τ ≈ 66 ms more) it is closed, exactly.
  for (int k = 0; k < 70; ++k) plant.advance(0.0, 1e-3);
  EXPECT_EQ(plant.bypass_opening(), 0.0);
  // Commands are clipped to [0, 1]; NaN opens (the safe side); below the seat closes.
  plant.set_bypass_command(7.0);
  EXPECT_EQ(plant.bypass_command(), 1.0);
  plant.set_bypass_command(std::nan(""));
  EXPECT_EQ(plant.bypass_command(), 1.0);
  plant.set_bypass_command(-1.0);
  EXPECT_EQ(plant.bypass_command(), 0.0);
  plant.set_bypass_command(0.5 * p.bypass.seat_opening);
  EXPECT_EQ(plant.bypass_command(), 0.0);
}

TEST(Bypass, PressureDecaysAsTheClosedFormThroughAConstantOpening) {
  // ḟ_a = −α K_b o f_a / sqrt(max(|f_a|/A_p, P_tr)). Above P_tr:
  //   d sqrt|f|/dt = −α K_b o sqrt(A_p) / 2  ⇒  sqrt|f(t)| = sqrt|f0| − (α K_b o sqrt(A_p)/2) t;
  // below it: |f(t)| = |f1| e^{−α K_b o (t − t1)/sqrt(P_tr)}.
  for (const double o : {0.01, 0.05}) {
    PlantParams p = blocked_with_bypass(1e-4);
    FlatRoad road;
    QuarterCarPlant plant(p, road);
    plant.set_bypass_command(o);
    plant.advance(0.0, 0.05);  // 500 lag time constants: the opening is o to the last bit
    ASSERT_NEAR(plant.bypass_opening(), o, 1e-15);
    const double f0 = 3000.0;
    PlantVector x = PlantVector::Zero();
    x[kFa] = f0;
    plant.set_state(x, 0.0);
    const ActuatorParams& a = p.actuator;
    const double c = a.alpha_npm5 * p.bypass.flow_coefficient() * o;
    const double slope = c * std::sqrt(a.A_p_m2) / 2.0;
    const double p_tr = p.bypass.transition_bar * 1e5;
    const double f1 = p_tr * a.A_p_m2;
    const double t1 = (std::sqrt(f0) - std::sqrt(f1)) / slope;
    const double rate = c / std::sqrt(p_tr);
    double t = 0.0;
    const double dt = t1 / 50.0;
    int checked_turbulent = 0, checked_laminar = 0;
    while (t < t1 + 3.0 / rate) {
      plant.advance(0.0, dt);
      t += dt;
      const double f = plant.state()[kFa];
      double expected;
      if (t <= t1) {
        expected = std::pow(std::sqrt(f0) - slope * t, 2);
        ++checked_turbulent;
      } else {
        expected = f1 * std::exp(-rate * (t - t1));
        ++checked_laminar;
      }
      // RK4 on a sqrt law: a relative 1e-5 (the transition's kink costs one sub-step's order).
      ASSERT_NEAR(f, expected, 1e-5 * f0) << "o " << o << " t " << t;
    }
    EXPECT_GT(checked_turbulent, 40);
    EXPECT_GT(checked_laminar, 5);
  }
}

TEST(Bypass, BlowOffHoldsTheBlockedPistonWhereValveAndReliefFlowsMeet) {
  // Spool fully open into a blocked piston (β = 0, bypass closed): f_a rises
  // until the valve's flow (γ/α) x sqrt(P_s − P) equals the blow-off's
  // K_r (P − P_c). The crossing, by bisection here, is the steady state.
  PlantParams p;
  p.hold_mechanics = true;
  p.actuator.beta_per_s = 0.0;
  p.actuator.backlash_enabled = false;
  FlatRoad road;
  QuarterCarPlant plant(p, road);
  const ActuatorParams& a = p.actuator;
  const double stroke = a.spool_stroke_m;
  for (int k = 0; k < 2000; ++k) plant.advance(stroke, 1e-3);
  double lo = p.bypass.crack_ratio * a.P_s_pa, hi = a.P_s_pa;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double net = a.orifice_coefficient() * stroke * std::sqrt(a.P_s_pa - mid) - blow_off_flow_m3ps(p.bypass, a, mid);
    (net > 0 ? lo : hi) = mid;
  }
  const double f_expected = 0.5 * (lo + hi) * a.A_p_m2;
  EXPECT_NEAR(plant.state()[kFa], f_expected, 1e-6 * f_expected);
  EXPECT_LT(plant.state()[kFa], a.force_limit_n());
  EXPECT_GT(plant.state()[kFa], p.bypass.crack_ratio * a.force_limit_n());
}

TEST(Bypass, WithTheBypassOpenTheActuatorOnlyDissipates) {
  // Oil column energy E = f_a²/(2 α A_p²). With the spool centred (no supply
  // flow) eq. (4) with the bypass gives
  //   f_a (ż_s − ż_u) = −dE/dt − P_L Q_b − β f_a²/(α A_p²):
  // the work done on the mechanics, W = ∫ f_a (ż_s − ż_u) dt, is at most what
  // the column gave back, W <= E(0) − E(t), and the balance closes with the
  // dissipation integrated on its own (trapezoid, a second method).
  for (const double o : {0.02, 0.2, 1.0}) {
    PlantParams p;
    p.actuator.backlash_enabled = false;
    SinesRoad road;
    QuarterCarPlant plant(p, road);
    plant.set_bypass_command(o);
    const ActuatorParams& a = p.actuator;
    const double k_oil = a.alpha_npm5 * a.A_p_m2 * a.A_p_m2;
    auto power = [&](const PlantVector& x) { return x[kFa] * (x[kDzs] - x[kDzu]); };
    auto loss = [&](const PlantVector& x) {
      const double p_l = x[kFa] / a.A_p_m2;
      return p_l * bypass_flow_m3ps(p.bypass, plant.bypass_opening(), p_l) + a.beta_per_s * x[kFa] * x[kFa] / k_oil;
    };
    const double dt = 2e-5;
    double work = 0.0, dissipated = 0.0;
    PlantVector x = plant.state();
    double pw = power(x), ls = loss(x);
    for (int k = 0; k < 100000; ++k) {  // 2 s
      plant.advance(0.0, dt);
      const PlantVector y = plant.state();
      const double pw1 = power(y), ls1 = loss(y);
      work += 0.5 * dt * (pw + pw1);
      dissipated += 0.5 * dt * (ls + ls1);
      pw = pw1;
      ls = ls1;
    }
    const double stored = plant.state()[kFa] * plant.state()[kFa] / (2.0 * k_oil);
    EXPECT_GT(dissipated, 0.0) << o;
    EXPECT_LE(work + stored, 1e-9) << "opening " << o << ": the actuator delivered energy";
    EXPECT_NEAR(work + stored + dissipated, 0.0, 1e-3 * dissipated) << "opening " << o;
  }
}

TEST(Bypass, FullyOpenIsWithinTwoPercentOfPassive) {
  // The stated tolerance (docs/model.md): with the spool centred and the
  // bypass fully open, RMS body acceleration within 2 % of the passive
  // suspension (f_a ≡ 0) on a rough road, and |f_a| small against P_s A_p.
  PlantParams passive;
  passive.actuator_active = false;
  PlantParams open;
  open.actuator.backlash_enabled = false;
  SinesRoad road;
  QuarterCarPlant a(passive, road), b(open, road);
  b.set_bypass_command(1.0);
  // Start with the bypass already open (as the safe state or the blend leaves it).
  b.advance(0.0, 0.2);
  a.advance(0.0, 0.2);
  double sa = 0.0, sb = 0.0, peak_fa = 0.0;
  const int n = 8000;
  for (int k = 0; k < n; ++k) {
    a.advance(0.0, 1e-3);
    b.advance(0.0, 1e-3);
    sa += std::pow(a.truth().ddz_s_mps2, 2);
    sb += std::pow(b.truth().ddz_s_mps2, 2);
    peak_fa = std::max(peak_fa, std::abs(b.truth().f_a_n));
  }
  const double ratio = std::sqrt(sb / sa);
  EXPECT_NEAR(ratio, 1.0, 0.02);
  EXPECT_LT(peak_fa, 0.05 * open.actuator.force_limit_n());
}

TEST(Bypass, ClosedBypassLeavesTheFastPathBitForBit) {
  // With the bypass closed the plant integrates exactly as without the
  // element, as long as the blow-off does not crack (small commands here).
  PlantParams with;
  PlantParams without;
  without.bypass.enabled = false;
  SinesRoad road;
  QuarterCarPlant a(with, road), b(without, road);
  for (int k = 0; k < 3000; ++k) {
    const double i_sv = 2e-4 * std::sin(k * 0.01);
    a.advance(i_sv, 1e-3);
    b.advance(i_sv, 1e-3);
    ASSERT_TRUE((a.state().array() == b.state().array()).all()) << "step " << k;
  }
  ASSERT_LT(std::abs(a.state()[kFa]), with.bypass.crack_ratio * with.actuator.force_limit_n());
}

TEST(Bypass, OpenBypassTakesSubstepsShortEnoughForItsRate) {
  PlantParams p;
  FlatRoad road;
  QuarterCarPlant plant(p, road);
  const double rate = p.actuator.alpha_npm5 * p.bypass.flow_coefficient() / std::sqrt(p.bypass.transition_bar * 1e5);
  EXPECT_EQ(plant.substeps_with_bypass(1e-3, 0.0), plant.substeps_for(1e-3));
  // The blow-off's rate α K_r keeps the default valve's 1e-4 s sub-step (2/(α K_r) ≈ 1.2e-4 s).
  EXPECT_EQ(plant.substeps_for(1e-3), 10);
  const int n = plant.substeps_with_bypass(1e-3, 1.0);
  EXPECT_LE(rate * 1e-3 / n, 2.0);
  EXPECT_GT(rate * 1e-3 / (n - 1), 2.0);
}

}  // namespace
}  // namespace hil::model
