// Gains: every field refused for NaN, ±Inf, zero and negative values, the
// guard keeps the last good set, presets; parameter structs report every
// problem by key.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "hil/control/control_params.h"
#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/control/valve_loop.h"

namespace hil::control {
namespace {

constexpr std::array<GainField, kGainFieldCount> kFields{
    GainField::lambda1,   GainField::lambda2,   GainField::lambda3,   GainField::lambda4,  GainField::lambda5,
    GainField::eps_force, GainField::phi_force, GainField::eps_valve, GainField::phi_valve,
};

double& field_ref(Gains& g, GainField f) {
  switch (f) {
    case GainField::lambda1: return g.lambda1;
    case GainField::lambda2: return g.lambda2;
    case GainField::lambda3: return g.lambda3;
    case GainField::lambda4: return g.lambda4;
    case GainField::lambda5: return g.lambda5;
    case GainField::eps_force: return g.eps_force;
    case GainField::phi_force: return g.phi_force;
    case GainField::eps_valve: return g.eps_valve;
    case GainField::phi_valve: return g.phi_valve;
  }
  std::abort();
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(Gains, PresetsAreValidAndThePaperOneIsFaithful) {
  const Gains p = paper_initial_gains();
  EXPECT_EQ(p.lambda1, 1.0);
  EXPECT_EQ(p.lambda2, 6.0);
  EXPECT_EQ(p.lambda3, 6.0);
  EXPECT_EQ(p.lambda4, 10.0);
  EXPECT_EQ(p.lambda5, 0.2);
  EXPECT_EQ(p.eps_force, 20.0);
  EXPECT_EQ(p.phi_force, 0.3);
  EXPECT_EQ(p.eps_valve, 20.0);
  EXPECT_EQ(p.phi_valve, 0.3);
  EXPECT_TRUE(check_gains(p).ok());
  EXPECT_TRUE(validate_gains(p).empty());
  const Gains r = recommended_fixed_gains();
  EXPECT_TRUE(check_gains(r).ok());
  EXPECT_TRUE(validate_gains(r).empty());
  // The recommended surface: a double root at −5 1/s (λ2² = 4 λ1 λ3).
  EXPECT_DOUBLE_EQ(r.lambda2 * r.lambda2, 4.0 * r.lambda1 * r.lambda3);
  EXPECT_DOUBLE_EQ(r.lambda2 / (2.0 * r.lambda3), 5.0);
  // Force-error rate λ5/λ4 well inside the valve bandwidth 1/τ = 30 1/s.
  EXPECT_LE(r.lambda5 / r.lambda4, 30.0 / 2.0);
}

TEST(Gains, EveryFieldIsRefusedForNaNInfZeroAndNegative) {
  for (GainField f : kFields) {
    for (double bad : {kNaN, kInf, -kInf, 0.0, -0.0, -1.0, -1e-300}) {
      Gains g = recommended_fixed_gains();
      field_ref(g, f) = bad;
      const GainCheck c = check_gains(g);
      ASSERT_FALSE(c.ok()) << gain_field_name(f) << " = " << bad;
      EXPECT_EQ(c.field, f);
      EXPECT_EQ(c.fault, std::isfinite(bad) ? GainFault::not_positive : GainFault::not_finite);
      const Problems p = validate_gains(g);
      ASSERT_EQ(p.size(), 1u);
      EXPECT_EQ(p[0].key, "gains." + std::string(gain_field_name(f)));
      EXPECT_FALSE(p[0].why.empty());
      EXPECT_NE(describe(c).find(gain_field_name(f)), std::string::npos);
    }
    // Tiny but positive values are legal (Hurwitz needs only the sign).
    Gains g = recommended_fixed_gains();
    field_ref(g, f) = 1e-300;
    EXPECT_TRUE(check_gains(g).ok());
  }
}

TEST(Gains, ValidateReportsEveryProblemAndCheckTheFirst) {
  Gains g = recommended_fixed_gains();
  g.lambda2 = -1.0;
  g.eps_valve = kNaN;
  g.phi_force = 0.0;
  const Problems p = validate_gains(g, "tuner");
  std::set<std::string> keys;
  for (const auto& q : p) keys.insert(q.key);
  EXPECT_EQ(keys, (std::set<std::string>{"tuner.lambda2", "tuner.phi_force", "tuner.eps_valve"}));
  EXPECT_EQ(check_gains(g).field, GainField::lambda2);
}

TEST(GainGuard, KeepsTheLastGoodSetCountsAndExplains) {
  GainGuard guard(recommended_fixed_gains());
  EXPECT_EQ(guard.rejected_count(), 0u);
  EXPECT_TRUE(guard.last_rejection().ok());
  Gains good = paper_initial_gains();
  good.gains_seq = 7;
  EXPECT_TRUE(guard.offer(good));
  EXPECT_EQ(guard.gains().gains_seq, 7u);
  EXPECT_EQ(guard.accepted_count(), 1u);

  Gains bad = recommended_fixed_gains();
  bad.gains_seq = 8;
  bad.lambda3 = -2.0;
  EXPECT_FALSE(guard.offer(bad));
  EXPECT_EQ(guard.gains().gains_seq, 7u);  // the last good set stays
  EXPECT_EQ(guard.gains().lambda3, 6.0);
  EXPECT_EQ(guard.rejected_count(), 1u);
  EXPECT_EQ(guard.last_rejection().field, GainField::lambda3);
  EXPECT_EQ(guard.last_rejection().fault, GainFault::not_positive);
  EXPECT_EQ(guard.last_rejection().value, -2.0);
  EXPECT_EQ(guard.last_rejected_seq(), 8u);
  const std::string msg = guard.last_rejection_message();
  EXPECT_NE(msg.find("lambda3"), std::string::npos);
  EXPECT_NE(msg.find("8"), std::string::npos);

  bad = good;
  bad.gains_seq = 9;
  bad.phi_valve = kInf;
  EXPECT_FALSE(guard.offer(bad));
  EXPECT_EQ(guard.rejected_count(), 2u);
  EXPECT_EQ(guard.last_rejection().field, GainField::phi_valve);
  EXPECT_EQ(guard.last_rejection().fault, GainFault::not_finite);
  EXPECT_EQ(guard.gains().gains_seq, 7u);
}

TEST(GainGuard, RefusesAnInvalidInitialSet) {
  Gains g = recommended_fixed_gains();
  g.lambda1 = 0.0;
  EXPECT_THROW(GainGuard{g}, ConfigError);
  try {
    GainGuard guard(g);
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "gains.lambda1");
  }
}

bool has_key(const Problems& p, const std::string& key) {
  for (const auto& q : p)
    if (q.key == key) return true;
  return false;
}

TEST(ControlParams, DefaultsAreValid) {
  EXPECT_TRUE(ForceLoopParams{}.validate().empty());
  EXPECT_TRUE(ValveLoopParams{}.validate().empty());
  EXPECT_TRUE(ControlParams{}.validate().empty());
}

TEST(ControlParams, ForceLoopProblemsNameTheirKeys) {
  ForceLoopParams p;
  p.period_s = 0.0;
  p.f_dis_bound_mps2 = -1.0;
  p.anti_windup.force_limit_margin = 1.5;
  p.anti_windup.back_calc_threshold_n = kNaN;
  p.vehicle.m_s_kg = 0.0;
  const Problems q = p.validate();
  EXPECT_TRUE(has_key(q, "force_loop.period_s"));
  EXPECT_TRUE(has_key(q, "force_loop.f_dis_bound_mps2"));
  EXPECT_TRUE(has_key(q, "force_loop.anti_windup.force_limit_margin"));
  EXPECT_TRUE(has_key(q, "force_loop.anti_windup.back_calc_threshold_n"));
  EXPECT_TRUE(has_key(q, "force_loop.vehicle.m_s"));
  EXPECT_THROW(ForceLoop{p}, ConfigError);

  ForceLoopParams r;
  r.anti_windup.back_calc_time_s = 0.5 * r.period_s;  // faster than a period
  EXPECT_TRUE(has_key(r.validate(), "force_loop.anti_windup.back_calc_time_s"));
  r = ForceLoopParams{};
  r.anti_windup.force_limit_margin = 0.0;
  EXPECT_TRUE(has_key(r.validate(), "force_loop.anti_windup.force_limit_margin"));
}

TEST(ControlParams, ValveLoopProblemsNameTheirKeys) {
  ValveLoopParams p;
  p.i_sv_limit_m = 2.0 * p.actuator.spool_stroke_m;
  p.min_pressure_drop_pa = p.actuator.P_s_pa;
  p.deadband_crossing_time_s = 0.5 * p.period_s;
  p.deadband_rate_band_mps = 0.0;
  p.ordinary_phi_nps = -1.0;
  p.disturbance_gain = 1.5;
  p.reaching_rate_per_s = 1e4;  // k T = 10
  p.spool_adaptation_memory_s = 0.5 * p.period_s;
  p.spool_adaptation_min_step_m = 0.0;
  const Problems q = p.validate();
  for (const char* key :
       {"valve_loop.i_sv_limit_m", "valve_loop.min_pressure_drop_pa", "valve_loop.deadband_crossing_time_s",
        "valve_loop.deadband_rate_band_mps", "valve_loop.ordinary_phi_nps", "valve_loop.disturbance_gain",
        "valve_loop.reaching_rate_per_s", "valve_loop.spool_adaptation_memory_s",
        "valve_loop.spool_adaptation_min_step_m"}) {
    EXPECT_TRUE(has_key(q, key)) << key;
  }
  EXPECT_THROW(ValveLoop{p}, ConfigError);
  EXPECT_THROW(OrdinarySmcValve{p}, ConfigError);
  EXPECT_THROW(make_valve_law(p), ConfigError);

  // A period so long that the oil column turns by more than 1.5 rad per period.
  ValveLoopParams slow;
  slow.period_s = 0.01;
  slow.deadband_crossing_time_s = 0.01;
  slow.reaching_rate_per_s = 0.0;
  EXPECT_TRUE(has_key(slow.validate(), "valve_loop.period_s"));
  slow.predict_mechanics = false;
  EXPECT_FALSE(has_key(slow.validate(), "valve_loop.period_s"));
}

TEST(ControlParams, ParseEnumerations) {
  EXPECT_EQ(parse_wheel_accel_source("measured"), WheelAccelSource::measured);
  EXPECT_EQ(parse_wheel_accel_source("model"), WheelAccelSource::model);
  EXPECT_EQ(parse_valve_law("dynamic"), ValveLawKind::dynamic);
  EXPECT_EQ(parse_valve_law("ordinary"), ValveLawKind::ordinary);
  EXPECT_EQ(to_string(ValveLawKind::ordinary), "ordinary");
  EXPECT_EQ(to_string(WheelAccelSource::model), "model");
  EXPECT_THROW(parse_valve_law("fuzzy", "controller.valve_law"), ConfigError);
  try {
    parse_wheel_accel_source("gyro", "force_loop.wheel_accel_source");
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "force_loop.wheel_accel_source");
  }
  const Problems all = [] {
    ControlParams c;
    c.force.period_s = -1.0;
    c.valve.period_s = -1.0;
    return c.validate();
  }();
  EXPECT_TRUE(has_key(all, "force_loop.period_s"));
  EXPECT_TRUE(has_key(all, "valve_loop.period_s"));
}

}  // namespace
}  // namespace hil::control
