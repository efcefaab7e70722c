// Actuator faults (model::ActuatorFaults) and the plant under them, against
// expectations that do not come from the code under test: a valve with no
// flow and no leakage leaves eq. (4) a pure spring, so f_a + α A_p² (z_s − z_u)
// is conserved (RK4 keeps linear invariants); with the mechanics held the
// leakage alone decays f_a as exp(−β t); a stuck spool's position does not
// change by one bit; the nominal condition is the plant as built, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "hil/model/actuator_faults.h"
#include "hil/model/quarter_car_plant.h"

namespace hil::model {
namespace {

/// A smooth road that keeps the suspension moving (two sines, 1.3 and 7 Hz).
class SineRoad final : public road::Road {
 public:
  explicit SineRoad(double scale = 1.0) : a1_(0.01 * scale), a2_(0.002 * scale) {}
  road::RoadPoint sample(double t) const override {
    const double w1 = 2.0 * M_PI * 1.3, w2 = 2.0 * M_PI * 7.0;
    return {a1_ * std::sin(w1 * t) + a2_ * std::sin(w2 * t),
            a1_ * w1 * std::cos(w1 * t) + a2_ * w2 * std::cos(w2 * t)};
  }
  std::string describe() const override { return "two sines"; }

 private:
  double a1_, a2_;
};

ActuatorFault fault(ActuatorFaultKind kind, double start_s, double duration_s, double value = 0.5) {
  ActuatorFault f;
  f.kind = kind;
  f.start_s = start_s;
  f.duration_s = duration_s;
  f.value = value;
  return f;
}

bool has(const Problems& p, const std::string& key) {
  for (const auto& q : p) {
    if (q.key == key) return true;
  }
  return false;
}

TEST(ActuatorFaults, NamesRoundTrip) {
  for (std::size_t i = 0; i < kActuatorFaultKindCount; ++i) {
    const auto k = static_cast<ActuatorFaultKind>(i);
    EXPECT_EQ(actuator_fault_kind(to_string(k)), k);
  }
  EXPECT_FALSE(actuator_fault_kind("stuck").has_value());  // a sensor kind
}

TEST(ActuatorFaults, ValidationNamesTheKeyOfTheFileItem) {
  const PlantParams plant;
  using K = ActuatorFaultKind;
  EXPECT_TRUE(validate_actuator_faults({fault(K::valve_gain, 0, 1, 0.0), fault(K::valve_gain, 1, 1, 1.0)}, plant)
                  .empty())
      << "the bounds themselves, and back-to-back faults of one kind";
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::valve_gain, 0, 1, 1.5)}, plant), "faults[0].value"));
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::valve_gain, 0, 1, NAN)}, plant), "faults[0].value"));
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::supply_pressure, 0, 1, 0.0)}, plant), "faults[0].value"));
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::supply_pressure, 0, 1, plant.actuator.P_s_pa * 1.01)}, plant),
                  "faults[0].value"))
      << "a pressure drop, not a rise";
  EXPECT_TRUE(validate_actuator_faults({fault(K::supply_pressure, 0, 1, plant.actuator.P_s_pa)}, plant).empty());
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::leakage, 0, 1, -1.0)}, plant), "faults[0].value"));
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::bypass_stuck, 0, 1, 2.0)}, plant), "faults[0].value"));
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::bypass_stuck, 0, 1, 0.5 * plant.bypass.seat_opening)}, plant),
                  "faults[0].value"))
      << "an opening the seated poppet cannot have";
  PlantParams coarse;
  coarse.integrator.max_step_s = 1e-3;
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::leakage, 0, 1, 2500.0)}, coarse), "faults[0].value"))
      << "beta h = 2.5 > 2: RK4 would diverge";
  EXPECT_TRUE(validate_actuator_faults({fault(K::leakage, 0, 1, 1900.0)}, coarse).empty());
  EXPECT_TRUE(validate_actuator_faults({fault(K::valve_gain, 0.1, 0.2, 0.5), fault(K::valve_gain, 0.3, 1, 0.5)}, plant)
                  .empty())
      << "0.1 + 0.2 meets 0.3: back to back, not overlapping";
  EXPECT_THROW(ActuatorFaults({fault(K::valve_gain, 0, 1, -0.5)}, plant), ConfigError)
      << "a list built in code is checked too";
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::spool_stuck, -0.1, 1)}, plant), "faults[0].start_s"));
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::spool_stuck, 0, 0)}, plant), "faults[0].duration_s"));
  // The keys of the file's items: faults[3] and faults[5] of a mixed list.
  const Problems overlap = validate_actuator_faults({fault(K::leakage, 0, 1, 5), fault(K::leakage, 0.5, 1, 9)}, plant,
                                                    {"faults[3]", "faults[5]"});
  ASSERT_TRUE(has(overlap, "faults[5].kind"));
  EXPECT_NE(overlap[0].why.find("faults[3]"), std::string::npos) << overlap[0].why;
  EXPECT_TRUE(validate_actuator_faults({fault(K::leakage, 0, 1, 5), fault(K::valve_gain, 0.5, 1, 0.2)}, plant).empty())
      << "faults of different kinds combine";
  PlantParams no_bypass;
  no_bypass.bypass.enabled = false;
  EXPECT_TRUE(has(validate_actuator_faults({fault(K::bypass_stuck, 0, 1, 1.0)}, no_bypass), "faults[0].kind"));
  PlantParams passive;
  passive.actuator_active = false;
  EXPECT_TRUE(validate_actuator_faults({fault(K::valve_gain, 0, 1, 0.5)}, passive).empty())
      << "the passive reference of a campaign takes the same list (nothing to act on)";
}

TEST(ActuatorFaults, ConditionIsTheNominalOneWithEveryActiveFault) {
  const PlantParams plant;
  const ActuatorParams& a = plant.actuator;
  using K = ActuatorFaultKind;
  const ActuatorFaults f({fault(K::valve_gain, 0.3, 0.2, 0.25), fault(K::supply_pressure, 0.4, 0.3, 4e6),
                          fault(K::leakage, 0.1, 0.1, 30.0), fault(K::spool_stuck, 0.6, 0.1),
                          fault(K::bypass_stuck, 0.9, INFINITY, 1.0)},
                         plant);
  const ActuatorCondition nominal = ActuatorCondition::nominal(a);
  EXPECT_EQ(f.at(0.0), nominal);
  EXPECT_TRUE(f.at(0.0).hydraulics_nominal(a));
  EXPECT_EQ(f.at(0.15).beta_per_s, 30.0);
  EXPECT_EQ(f.at(0.2).beta_per_s, a.beta_per_s) << "ends at start + duration";
  EXPECT_EQ(f.at(0.3 - 1e-10).flow_gain, 0.25) << "edges to within 1 ns";
  const ActuatorCondition both = f.at(0.45);
  EXPECT_EQ(both.flow_gain, 0.25);
  EXPECT_EQ(both.supply_pressure_pa, 4e6);
  EXPECT_FALSE(both.spool_stuck);
  EXPECT_TRUE(f.at(0.65).spool_stuck);
  EXPECT_EQ(f.at(0.65).supply_pressure_pa, 4e6);
  EXPECT_FALSE(f.at(0.85).bypass_command.has_value());
  EXPECT_EQ(f.at(100.0).bypass_command, 1.0) << "no duration: to the end of the run";
  EXPECT_EQ(f.active_mask(0.45), 0b00011U);
  EXPECT_EQ(f.active_mask(0.65), 0b01010U);
}

// Valve command that keeps the spool moving through the stroke.
double command_m(const ActuatorParams& a, double t) { return 0.6 * a.spool_stroke_m * std::sin(2 * M_PI * 3.0 * t); }

TEST(ActuatorFaultPlant, NominalConditionIsThePlantAsBuilt) {
  SineRoad road;
  const PlantParams p;
  QuarterCarPlant built(p, road);
  QuarterCarPlant touched(p, road);
  ActuatorCondition other = ActuatorCondition::nominal(p.actuator);
  other.flow_gain = 0.5;
  other.beta_per_s = 40.0;
  touched.set_actuator_condition(other);
  touched.set_actuator_condition(ActuatorCondition::nominal(p.actuator));  // and back
  for (int k = 0; k < 500; ++k) {
    const double t_end = (k + 1) * 1e-3;
    built.advance_to(command_m(p.actuator, k * 1e-3), t_end);
    touched.advance_to(command_m(p.actuator, k * 1e-3), t_end);
  }
  EXPECT_EQ(std::memcmp(built.state().data(), touched.state().data(), sizeof(double) * 8), 0);
}

// No valve flow (gain 0) and no leakage (β = 0), bypass closed, relief below
// its crack force: eq. (4) is ḟ_a = −α A_p² (ż_s − ż_u), so
// f_a + α A_p² (z_s − z_u) stays what it was when the fault began.
TEST(ActuatorFaultPlant, ClosedValveWithoutLeakageConservesTheOilColumnsSpring) {
  SineRoad road(0.2);  // a locked suspension on the full road would crack the relief
  const PlantParams p;
  QuarterCarPlant plant(p, road);
  const double k_oil = p.actuator.alpha_npm5 * p.actuator.A_p_m2 * p.actuator.A_p_m2;
  auto invariant = [&] { return plant.state()[kFa] + k_oil * (plant.state()[kZs] - plant.state()[kZu]); };
  int k = 0;
  for (; k < 300; ++k) plant.advance_to(0.02 * command_m(p.actuator, k * 1e-3), (k + 1) * 1e-3);
  ActuatorCondition c = ActuatorCondition::nominal(p.actuator);
  c.flow_gain = 0.0;
  c.beta_per_s = 0.0;
  plant.set_actuator_condition(c);
  const double i0 = invariant();
  double travel_moved = 0.0, worst = 0.0, f_max = 0.0;
  const double travel0 = plant.state()[kZs] - plant.state()[kZu];
  for (; k < 1300; ++k) {
    plant.advance_to(command_m(p.actuator, k * 1e-3), (k + 1) * 1e-3);
    worst = std::max(worst, std::abs(invariant() - i0));
    travel_moved = std::max(travel_moved, std::abs(plant.state()[kZs] - plant.state()[kZu] - travel0));
    f_max = std::max(f_max, std::abs(plant.state()[kFa]));
  }
  ASSERT_LT(f_max, p.bypass.crack_ratio * p.actuator.force_limit_n()) << "the relief stayed shut";
  EXPECT_GT(travel_moved * k_oil, 50.0) << "the column was compressed (tens of newtons), not at rest";
  EXPECT_LT(worst, 1e-9 * (std::abs(i0) + f_max + 1.0)) << "invariant moved by " << worst << " N";
}

// Mechanics held, no flow, leakage β: ḟ_a = −β f_a, f_a(t) = f_a(t0) e^{−β (t − t0)}.
TEST(ActuatorFaultPlant, LeakageAloneDecaysTheForceExponentially) {
  SineRoad road;
  PlantParams p;
  p.hold_mechanics = true;
  QuarterCarPlant plant(p, road);
  for (int k = 0; k < 5; ++k) plant.advance_to(0.2 * p.actuator.spool_stroke_m, (k + 1) * 1e-3);
  const double f0 = plant.state()[kFa];
  ASSERT_GT(std::abs(f0), 100.0) << "the open valve built up a force";
  ActuatorCondition c = ActuatorCondition::nominal(p.actuator);
  c.flow_gain = 0.0;
  c.beta_per_s = 50.0;
  plant.set_actuator_condition(c);
  for (int k = 5; k < 105; ++k) {
    plant.advance_to(0.2 * p.actuator.spool_stroke_m, (k + 1) * 1e-3);
    const double t = (k + 1 - 5) * 1e-3;
    ASSERT_NEAR(plant.state()[kFa], f0 * std::exp(-50.0 * t), 1e-9 * std::abs(f0)) << "t = " << t;
  }
}

TEST(ActuatorFaultPlant, StuckSpoolDoesNotMoveByOneBitAndTruthKeepsTheCommand) {
  SineRoad road;
  const PlantParams p;
  QuarterCarPlant plant(p, road);
  int k = 0;
  for (; k < 40; ++k) plant.advance_to(command_m(p.actuator, k * 1e-3), (k + 1) * 1e-3);
  const double x_sp = plant.state()[kXsp];
  ASSERT_NE(x_sp, 0.0);
  ActuatorCondition c = ActuatorCondition::nominal(p.actuator);
  c.spool_stuck = true;
  plant.set_actuator_condition(c);
  for (; k < 240; ++k) {
    const double cmd = command_m(p.actuator, k * 1e-3);
    plant.advance_to(cmd, (k + 1) * 1e-3);
    ASSERT_EQ(plant.state()[kXsp], x_sp) << k;
    ASSERT_EQ(plant.truth().i_sv_applied_m, cmd);
  }
  plant.set_actuator_condition(ActuatorCondition::nominal(p.actuator));
  for (int j = 0; j < 20; ++j, ++k) plant.advance_to(command_m(p.actuator, k * 1e-3), (k + 1) * 1e-3);
  EXPECT_NE(plant.state()[kXsp], x_sp) << "freed, it follows its command again";
}

TEST(ActuatorFaultPlant, LowerSupplyClampsTheForceAtOnce) {
  SineRoad road;
  PlantParams p;
  p.hold_mechanics = true;
  QuarterCarPlant plant(p, road);
  for (int k = 0; k < 50; ++k) plant.advance_to(p.actuator.spool_stroke_m, (k + 1) * 1e-3);
  ASSERT_GT(plant.state()[kFa], 0.5 * p.actuator.force_limit_n());
  ActuatorCondition c = ActuatorCondition::nominal(p.actuator);
  c.supply_pressure_pa = 0.25 * p.actuator.P_s_pa;
  plant.set_actuator_condition(c);
  EXPECT_EQ(plant.force_limit_n(), c.supply_pressure_pa * p.actuator.A_p_m2);
  EXPECT_LE(plant.state()[kFa], plant.force_limit_n());
  EXPECT_LE(plant.truth().f_a_n, c.supply_pressure_pa * p.actuator.A_p_m2);
}

}  // namespace
}  // namespace hil::model
