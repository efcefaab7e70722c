// Valve loop (step 2) against independent expectations: the model's ḟ_a equals
// the plant's right-hand side, the surface's finite-difference slope equals the
// reaching law, a sinusoidal force demand is tracked by the REAL valve and
// actuator model (QuarterCarPlant, mechanics held) within the derived bound
// φ2/λ5, backlash on and off, and the ordinary comparator chatters more.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <numbers>
#include <random>
#include <vector>

#include "hil/control/controller_model.h"
#include "hil/control/gains.h"
#include "hil/control/valve_loop.h"
#include "hil/model/quarter_car_plant.h"
#include "test_support.h"

namespace hil::control {
namespace {

constexpr double kT = 1.0e-3;

using test::state_from_truth;

/// f_d = F sin(ω t) with its exact derivatives.
ForceDemand sine_demand(double t, double F, double w) {
  ForceDemand d;
  d.f_d_n = F * std::sin(w * t);
  d.df_d_nps = F * w * std::cos(w * t);
  d.ddf_d_nps2 = -F * w * w * std::sin(w * t);
  return d;
}

struct ValveRun {
  std::vector<double> t, e, s_f, i_sv, x_v_true, x_v_est;
  std::vector<bool> limited;
};

/// Valve law on the real valve + actuator model, mechanics held still.
ValveRun run_valve_on_blocked_plant(ValveLaw& law, const model::PlantParams& plant_params, const Gains& g, double F,
                                    double freq_hz, double duration) {
  test::ConstantRoad road(0.0);
  model::QuarterCarPlant plant(plant_params, road);
  plant.reset(0.0);
  law.reset(0.0);
  const double w = 2.0 * std::numbers::pi * freq_hz;
  ValveRun r;
  const int n = static_cast<int>(std::lround(duration / kT));
  for (int k = 0; k <= n; ++k) {
    const PlantTruth truth = plant.truth();
    const ForceDemand d = sine_demand(truth.t_s, F, w);
    const ValveCommand c = law.update(state_from_truth(truth, static_cast<std::uint64_t>(k)), d, g);
    r.t.push_back(truth.t_s);
    r.e.push_back(truth.f_a_n - d.f_d_n);
    r.s_f.push_back(c.s_f_nps);
    r.i_sv.push_back(c.i_sv_m);
    r.x_v_true.push_back(truth.x_v_m);
    r.x_v_est.push_back(law.x_v_estimate_m());
    r.limited.push_back(c.limited);
    plant.advance(c.i_sv_m, kT);
  }
  return r;
}

model::PlantParams blocked_plant(bool backlash) {
  model::PlantParams p;
  p.hold_mechanics = true;
  p.actuator.backlash_enabled = backlash;
  return p;
}

/// The controller's model of the blocked bench: the mechanics do not move.
ValveLoopParams valve_params(bool backlash) {
  ValveLoopParams p;
  p.period_s = kT;
  p.actuator.backlash_enabled = backlash;
  p.predict_mechanics = false;
  return p;
}

/// Sign changes of Δi_sv per second over t >= t0.
double sign_changes_per_s(const ValveRun& r, double t0) {
  int n = 0;
  double prev = 0.0;
  double t_first = -1.0;
  for (std::size_t k = 1; k < r.t.size(); ++k) {
    if (r.t[k] < t0) continue;
    if (t_first < 0.0) t_first = r.t[k];
    const double d = r.i_sv[k] - r.i_sv[k - 1];
    if (d != 0.0) {
      if (prev != 0.0 && (d > 0) != (prev > 0)) ++n;
      prev = d;
    }
  }
  return n / (r.t.back() - t_first);
}

double max_abs_after(const std::vector<double>& t, const std::vector<double>& v, double t0) {
  double m = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0) m = std::max(m, std::abs(v[k]));
  return m;
}

constexpr double kF = 1000.0;    // demand amplitude [N]
constexpr double kHz = 2.0;      // demand frequency
const double kW = 2.0 * std::numbers::pi * kHz;

// ---------------------------------------------------------------------------

// The controller's eq. (4) equals the plant's right-hand side for the same
// parameters, including the square-root clamp and the relief limit.
TEST(ControllerModel, ActuatorForceRateEqualsPlantRightHandSide) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  test::ConstantRoad road(0.0);
  for (bool backlash : {false, true}) {
    model::PlantParams pp;
    pp.actuator.backlash_enabled = backlash;
    pp.bypass.enabled = false;  // the controllers' model is eq. (4): no blow-off (test_bypass_blend.cpp has the blend)
    const model::ActuatorParams& a = pp.actuator;
    const double F = a.force_limit_n();
    for (int i = 0; i < 20000; ++i) {
      model::PlantVector x = model::PlantVector::Zero();
      x[model::kZs] = 0.1 * u(rng);
      x[model::kDzs] = 1.0 * u(rng);
      x[model::kZu] = 0.1 * u(rng);
      x[model::kDzu] = 2.0 * u(rng);
      const int pick = i % 5;
      x[model::kFa] = pick == 0 ? F : pick == 1 ? -F : pick == 2 ? F * (1 - 1e-12) : 1.1 * F * u(rng);
      x[model::kXsp] = a.spool_stroke_m * u(rng);
      const double anchor = x[model::kXsp] + 2.0 * a.backlash_half_width_m * u(rng);
      const double x_v = model::valve_opening_m(a, anchor, x[model::kXsp]);
      const double expected = model::plant_derivative(pp, x, 0.0, {0.0, 0.0}, anchor)[model::kFa];
      const double got = actuator_force_rate(a, x[model::kFa], x_v, x[model::kDzs] - x[model::kDzu]);
      ASSERT_NEAR(got, expected, 1e-9 * (1.0 + std::abs(expected))) << "i = " << i;
    }
  }
}

// ṡ_f by finite differences of the closed-form surface (26) — evaluated here
// from the PLANT's ḟ_a, not the controller's — equals the reaching law
// −η2 sat(s_f/φ2), η2 = ε_valve + k|s_f|. The first two periods have no
// disturbance estimate yet: the residual is then the O(T) part the frozen bench
// model misses, half a period of the drift's change, ½T|Ḋ| with
// Ḋ ≈ −λ4 f⃛_d + (λ5/λ4)(ṡ_f − λ5 ė), |ṡ_f| <= ε + k|s_f(0)|:
//   tol_first = T (λ4 F ω³ + (λ5/λ4)(ε + k|s_f(0)| + λ5 F ω))   (twice ½T|Ḋ|max).
// From then on the one-step estimate cancels the repeating part and what is left
// is O(T²) — the change of that error over a period (½T³ F ω⁴ ≈ 13 N/s² here)
// and the periods in which x_v crosses 0, where the flow term Φ = x_v g(x_v)
// does not ramp linearly because g differs on the two sides: we allow 0.1 % of ε.
TEST(ValveLoop, SurfaceSlopeMatchesReachingLaw) {
  const Gains g = recommended_fixed_gains();
  const ValveLoopParams vp = valve_params(false);
  ValveLoop law(vp);
  const model::PlantParams pp = blocked_plant(false);
  test::ConstantRoad road(0.0);
  model::QuarterCarPlant plant(pp, road);
  law.reset(0.0);
  std::vector<double> s_true;
  std::vector<double> law_slope;
  for (int k = 0; k <= 2000; ++k) {
    const PlantTruth truth = plant.truth();
    const ForceDemand d = sine_demand(truth.t_s, kF, kW);
    const ValveCommand c = law.update(state_from_truth(truth, static_cast<std::uint64_t>(k)), d, g);
    const double df_a_plant = model::plant_derivative(pp, plant.state(), c.i_sv_m, {0.0, 0.0}, plant.x_v_m())[model::kFa];
    const double s_f = g.lambda4 * (df_a_plant - d.df_d_nps) + g.lambda5 * (truth.f_a_n - d.f_d_n);  // (26)
    EXPECT_NEAR(s_f, c.s_f_nps, 1e-6 * (1.0 + std::abs(s_f)));  // the controller's ḟ_a is the plant's
    s_true.push_back(s_f);
    law_slope.push_back(-(g.eps_valve + vp.reaching_rate_per_s * std::abs(s_f)) *
                        std::clamp(s_f / g.phi_valve, -1.0, 1.0));
    plant.advance(c.i_sv_m, kT);
  }
  const double slope0 = g.eps_valve + vp.reaching_rate_per_s * std::abs(s_true[0]);
  const double tol_first = kT * (g.lambda4 * kF * kW * kW * kW + g.lambda5 / g.lambda4 * (slope0 + g.lambda5 * kF * kW));
  const double tol_late = 1e-3 * g.eps_valve;
  double worst_first = 0.0, worst_late = 0.0;
  for (std::size_t k = 0; k + 1 < s_true.size(); ++k) {
    const double r = std::abs((s_true[k + 1] - s_true[k]) / kT - law_slope[k]);
    (k < 2 ? worst_first : worst_late) = std::max(k < 2 ? worst_first : worst_late, r);
  }
  EXPECT_LT(worst_first, tol_first);
  EXPECT_LT(tol_first, 0.05 * slope0);  // the check is meaningful: 5 % of the slope asked
  EXPECT_LT(worst_late, tol_late);
  ::testing::Test::RecordProperty("slope_residual_first_late", std::to_string(worst_first) + " " + std::to_string(worst_late));
}

// The same on FREE mechanics (flat road, the valve loop's own prediction of the
// quarter car on): the oil column turns by ωT = 0.36 rad per period, so the
// drift of ṡ_f changes by tens of % within a period; the prediction over the
// period keeps the sampled law on its reaching law, and the demand — 100 N at
// 2 Hz, well inside the valve's flow (piston speed ≈ 5 mm/s of 0.33 m/s no-load)
// — is tracked within φ2/λ5 (the mechanics' own response is in the prediction).
TEST(ValveLoop, TracksOnFreeMechanicsWithThePrediction) {
  const Gains g = recommended_fixed_gains();
  for (bool predict : {true, false}) {
    ValveLoopParams vp;
    vp.period_s = kT;
    vp.actuator.backlash_enabled = false;
    vp.predict_mechanics = predict;
    ValveLoop law(vp);
    model::PlantParams pp;
    pp.actuator.backlash_enabled = false;
    test::ConstantRoad road(0.0);
    model::QuarterCarPlant plant(pp, road);
    law.reset(0.0);
    const double F = 100.0;
    std::vector<double> t, e, s_f;
    for (int k = 0; k <= 3000; ++k) {
      const PlantTruth truth = plant.truth();
      const ForceDemand d = sine_demand(truth.t_s, F, kW);
      const ValveCommand c = law.update(state_from_truth(truth, static_cast<std::uint64_t>(k)), d, g);
      t.push_back(truth.t_s);
      e.push_back(truth.f_a_n - d.f_d_n);
      s_f.push_back(c.s_f_nps);
      plant.advance(c.i_sv_m, kT);
    }
    const double e_max = max_abs_after(t, e, 1.0);
    ::testing::Test::RecordProperty(predict ? "free_mech_error_predict_n" : "free_mech_error_frozen_n",
                                    std::to_string(e_max));
    if (predict) {
      EXPECT_LE(max_abs_after(t, s_f, 0.5), g.phi_valve);
      EXPECT_LE(e_max, g.phi_valve / g.lambda5);
      EXPECT_LE(e_max, 0.01 * F);  // in fact far inside the layer
    }
  }
}

// Tracking of f_d = F sin ωt by the real valve + actuator (mechanics held).
// Derived bound: once |s_f| <= φ2, λ4 ė + λ5 e = s_f gives
//   |e(t)| <= |e(t1)| e^{−(λ5/λ4)(t − t1)} + φ2/λ5,
// so after the reaching time and 5 time constants λ4/λ5 the error is below
// φ2/λ5 (+ e^{-5} of the error at entry, here < 1 N: allowance 1 N). Reaching:
// t1 <= |s_f(0)|/η2 + T; with the play, the spool must first cross half the dead
// band, which the crossing term does in a few T_c: allowance 5 T_c.
void expect_tracking(bool backlash) {
  const Gains g = recommended_fixed_gains();
  const ValveLoopParams vp = valve_params(backlash);
  ValveLoop law(vp);
  const ValveRun r = run_valve_on_blocked_plant(law, blocked_plant(backlash), g, kF, kHz, 3.0);
  std::size_t k_in = r.t.size();
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (std::abs(r.s_f[k]) <= g.phi_valve) {
      k_in = k;
      break;
    }
  }
  ASSERT_LT(k_in, r.t.size());
  const double reach_bound = std::abs(r.s_f[0]) / g.eps_valve + kT + (backlash ? 5.0 * vp.deadband_crossing_time_s : 0.0);
  EXPECT_LE(r.t[k_in], reach_bound);
  for (std::size_t k = k_in; k < r.t.size(); ++k) ASSERT_LE(std::abs(r.s_f[k]), g.phi_valve) << "t = " << r.t[k];
  const double t_settled = r.t[k_in] + 5.0 * g.lambda4 / g.lambda5;
  const double e_max = max_abs_after(r.t, r.e, t_settled);
  EXPECT_LE(e_max, g.phi_valve / g.lambda5 + 1.0);
  ::testing::Test::RecordProperty("max_tracking_error_n", std::to_string(e_max));
  // The replica of the play is exact (the spool is monotone within a period).
  for (std::size_t k = 0; k < r.t.size(); ++k) ASSERT_NEAR(r.x_v_est[k], r.x_v_true[k], 1e-15);
  for (bool lim : r.limited) ASSERT_FALSE(lim);
}

TEST(ValveLoop, TracksSinusoidalDemandWithinDerivedBoundNoBacklash) { expect_tracking(false); }
TEST(ValveLoop, TracksSinusoidalDemandWithinDerivedBoundWithBacklash) { expect_tracking(true); }

// Valve time constant wrong by ±50 % (the robustness rows), spool adaptation
// OFF: the law's control gain is off by ρ = τ_model/τ_plant, so inside the layer
//   ṡ_f = (1 − ρ) D − ρ (η2/φ2) s_f  ⇒  |s_f| ≈ |1 − ρ| |D| φ2/(ρ η2),
// with |D| ≈ F sqrt((λ4 ω²)² + (λ5 ω)²) for the sine, and e = s_f/(λ5 + jωλ4):
//   |e| <= |1 − ρ|/ρ · |D| φ2/η2 / |λ5 + jωλ4|   (we allow 20 % on top).
TEST(ValveLoop, ToleratesValveTimeConstantErrorWithinDerivedBound) {
  const Gains g = recommended_fixed_gains();
  for (double tau_scale : {1.5, 0.5}) {
    for (bool backlash : {false, true}) {
      ValveLoopParams vp = valve_params(backlash);
      vp.spool_adaptation_memory_s = 0.0;  // the law inverts the model's τ
      ValveLoop law(vp);
      model::PlantParams pp = blocked_plant(backlash);
      pp.actuator.tau_s *= tau_scale;
      const ValveRun r = run_valve_on_blocked_plant(law, pp, g, kF, kHz, 3.0);
      const double rho = 1.0 / tau_scale;
      const double D = kF * std::hypot(g.lambda4 * kW * kW, g.lambda5 * kW);
      const double bound =
          1.2 * std::abs(1.0 - rho) / rho * D * g.phi_valve / g.eps_valve / std::hypot(g.lambda5, kW * g.lambda4);
      EXPECT_LE(max_abs_after(r.t, r.e, 1.0), bound) << "tau x" << tau_scale << " backlash " << backlash;
      EXPECT_LE(max_abs_after(r.t, r.s_f, 1.0), g.phi_valve);
    }
  }
}

// Spool adaptation ON (the default): the valve's step factor is measured from
// the spool LVDT, the estimate converges to the plant's τ and the tracking is
// back at the nominal level (within φ2/λ5 and within 2 N here). The estimate
// keeps a prior of weight w0 = (2 µm)² on the model's c, a bias of
// w0/(Σ(i_sv − x_sp)² + w0) of the gap; with this demand's µm-sized spool steps
// that is a few %: we allow 5 % on τ.
TEST(ValveLoop, SpoolAdaptationRecoversTheValveTimeConstant) {
  const Gains g = recommended_fixed_gains();
  for (double tau_scale : {1.5, 0.5}) {
    for (bool backlash : {false, true}) {
      const ValveLoopParams vp = valve_params(backlash);
      ASSERT_GT(vp.spool_adaptation_memory_s, 0.0);
      ValveLoop law(vp);
      model::PlantParams pp = blocked_plant(backlash);
      pp.actuator.tau_s *= tau_scale;
      const ValveRun r = run_valve_on_blocked_plant(law, pp, g, kF, kHz, 3.0);
      EXPECT_NEAR(law.tau_estimate_s(), pp.actuator.tau_s, 0.05 * pp.actuator.tau_s);
      EXPECT_LE(max_abs_after(r.t, r.e, 1.0), 2.0) << "tau x" << tau_scale << " backlash " << backlash;
      EXPECT_LE(max_abs_after(r.t, r.s_f, 1.0), g.phi_valve);
    }
  }
}

// The ordinary law (36) chatters: on the same demand its command reverses
// direction several times more often than the dynamic law's (whose reversals
// are the demand's own extrema and the kinks where x_v crosses 0 and g switches
// side). With the play, the naive x_sp inverse and the ignored valve lag turn
// the chattering into a slow, large limit cycle instead: there its tracking
// error is what shows it (hundreds of N against about 1 N).
TEST(OrdinarySmcValve, ChattersMoreThanTheDynamicLaw) {
  const Gains g = recommended_fixed_gains();
  for (bool backlash : {false, true}) {
    ValveLoopParams vp = valve_params(backlash);
    ValveLoop dyn(vp);
    vp.law = ValveLawKind::ordinary;
    OrdinarySmcValve ord(vp);
    const ValveRun rd = run_valve_on_blocked_plant(dyn, blocked_plant(backlash), g, kF, kHz, 3.0);
    const ValveRun ro = run_valve_on_blocked_plant(ord, blocked_plant(backlash), g, kF, kHz, 3.0);
    const double cd = sign_changes_per_s(rd, 1.0), co = sign_changes_per_s(ro, 1.0);
    const double ed = max_abs_after(rd.t, rd.e, 1.0), eo = max_abs_after(ro.t, ro.e, 1.0);
    ::testing::Test::RecordProperty(backlash ? "reversals_per_s_dyn_ord_backlash" : "reversals_per_s_dyn_ord",
                   std::to_string(cd) + " " + std::to_string(co));
    if (!backlash) {
      EXPECT_GT(co, 4.0 * cd);
      EXPECT_LE(cd, 8.0 * kHz);  // a few reversals per demand period
    } else {
      EXPECT_GT(eo, 100.0 * ed);
    }
  }
}

// Random finite inputs, including f_a at ±P_s A_p (g → 0 on the loading
// side) and spool positions beyond the stroke: finite outputs, command in range.
TEST(ValveLaws, NoNaNUnderRandomFiniteInputs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (bool backlash : {false, true}) {
    ValveLoopParams vp = valve_params(backlash);
    ValveLoop dyn(vp);
    OrdinarySmcValve ord(vp);
    const double F = vp.actuator.force_limit_n();
    for (int i = 0; i < 50000; ++i) {
      PlantState st;
      st.z_s_m = 0.2 * u(rng);
      st.dz_s_mps = 3.0 * u(rng);
      st.ddz_s_mps2 = 100.0 * u(rng);
      st.z_u_m = 0.2 * u(rng);
      st.dz_u_mps = 5.0 * u(rng);
      st.ddz_u_mps2 = 500.0 * u(rng);
      const int pick = i % 6;
      st.f_a_n = pick == 0 ? F : pick == 1 ? -F : pick == 2 ? F * (1.0 - 1e-15) : pick == 3 ? 0.0 : 1.2 * F * u(rng);
      st.x_sp_m = (pick == 4 ? 0.0 : 2.0 * vp.actuator.spool_stroke_m * u(rng));
      ForceDemand d;
      d.f_d_n = F * u(rng);
      d.df_d_nps = 1e6 * u(rng);
      d.ddf_d_nps2 = 1e9 * u(rng);
      Gains g = recommended_fixed_gains();
      g.lambda4 = std::exp(4.0 * u(rng));
      g.lambda5 = std::exp(4.0 * u(rng));
      g.eps_valve = 1e5 * std::exp(3.0 * u(rng));
      g.phi_valve = 500.0 * std::exp(3.0 * u(rng));
      for (ValveLaw* law : {static_cast<ValveLaw*>(&dyn), static_cast<ValveLaw*>(&ord)}) {
        const ValveCommand c = law->update(st, d, g);
        ASSERT_TRUE(std::isfinite(c.i_sv_m) && std::isfinite(c.s_f_nps)) << "i = " << i;
        ASSERT_LE(std::abs(c.i_sv_m), vp.i_sv_limit_m);
        ASSERT_TRUE(std::isfinite(law->x_v_estimate_m()));
      }
    }
    EXPECT_EQ(dyn.hold_count(), 0u);
    EXPECT_EQ(ord.hold_count(), 0u);
  }
}

// At and next to the relief limit with the opening on the loading side, g → 0
// (g = 0 exactly at ±P_s A_p): the law divides by the floored g, so the command
// stays finite and inside the stroke for both laws and both signs.
TEST(ValveLaws, GFloorGuardsTheRelief) {
  for (ValveLawKind kind : {ValveLawKind::dynamic, ValveLawKind::ordinary}) {
    ValveLoopParams vp;
    vp.period_s = kT;
    vp.law = kind;
    const double F = vp.actuator.force_limit_n();
    for (double sign : {1.0, -1.0}) {
      for (double frac : {1.0, 1.0 - 1e-15, 1.0 - 1e-9, 1.0 - 1e-4}) {
        auto law = make_valve_law(vp);
        PlantState st;
        st.f_a_n = sign * F * frac;
        st.x_sp_m = sign * 1e-4;  // loading side: sgn(x_v) f_a > 0
        law->reset(st.x_sp_m);
        ForceDemand d;
        d.f_d_n = sign * (F + 100.0);  // more than the supply can give
        d.df_d_nps = sign * 1e4;
        d.ddf_d_nps2 = sign * 1e6;
        for (int k = 0; k < 3; ++k) {
          const ValveCommand c = law->update(st, d, recommended_fixed_gains());
          ASSERT_TRUE(std::isfinite(c.i_sv_m) && std::isfinite(c.s_f_nps));
          ASSERT_LE(std::abs(c.i_sv_m), vp.i_sv_limit_m);
        }
        EXPECT_EQ(law->hold_count(), 0u);
      }
    }
  }
}

TEST(ValveLaws, HoldLastCommandOnInvalidInputAndCarryTheStamp) {
  for (ValveLawKind kind : {ValveLawKind::dynamic, ValveLawKind::ordinary}) {
    ValveLoopParams vp = valve_params(true);
    vp.law = kind;
    auto law = make_valve_law(vp);
    EXPECT_EQ(law->kind(), kind);
    const Gains g = recommended_fixed_gains();
    PlantState st;
    st.stamp = {9, 99};
    ForceDemand d;
    d.f_d_n = 500.0;
    const ValveCommand c0 = law->update(st, d, g);
    EXPECT_EQ(c0.stamp.frame_seq, 9u);
    EXPECT_EQ(c0.stamp.frame_stamp_ns, 99);
    PlantState bad = st;
    bad.valid = false;
    bad.stamp.frame_seq = 10;
    ValveCommand c = law->update(bad, d, g);
    EXPECT_EQ(c.stamp.frame_seq, 10u);
    EXPECT_DOUBLE_EQ(c.i_sv_m, c0.i_sv_m);
    bad = st;
    bad.f_a_n = std::numeric_limits<double>::infinity();
    c = law->update(bad, d, g);
    EXPECT_DOUBLE_EQ(c.i_sv_m, c0.i_sv_m);
    ForceDemand bad_d = d;
    bad_d.ddf_d_nps2 = std::numeric_limits<double>::quiet_NaN();
    c = law->update(st, bad_d, g);
    EXPECT_DOUBLE_EQ(c.i_sv_m, c0.i_sv_m);
    Gains bg = g;
    bg.lambda4 = -1.0;
    c = law->update(st, d, bg);
    EXPECT_DOUBLE_EQ(c.i_sv_m, c0.i_sv_m);
    EXPECT_EQ(law->hold_count(), 4u);
  }
}

}  // namespace
}  // namespace hil::control
