#include "hil/sim/plant_step.h"

#include <cmath>

namespace hil::sim {

namespace {
std::uint64_t fault_bit(std::uint32_t item) {
  return item < config::Scenario::kMaxFaults ? std::uint64_t{1} << item : 0;
}
}  // namespace

model::PlantParams PlantStep::passive_params(const model::PlantParams& p) {
  model::PlantParams q = p;
  q.actuator_active = false;
  return q;
}

PlantStep::PlantStep(const config::Scenario& sc, const SafeStateConfig& safe)
    : road_(road::make_road(sc.road)),
      active_(sc.plant, *road_),
      passive_(passive_params(sc.plant), *road_),
      bypass_physical_(sc.plant.bypass.enabled && sc.plant.actuator_active),
      sensors_(sc.sensors),
      faults_(sc.sensor_faults, sc.sensors),
      actuator_faults_(sc.actuator_faults, sc.plant),
      nominal_(model::ActuatorCondition::nominal(sc.plant.actuator)),
      condition_(nominal_),
      safe_(safe),
      dt_(sc.sim.period_s()),
      n_(sc.sim.step_count()) {
  active_.reset(0.0);
  passive_.reset(0.0);
  // The faults' bits and active masks hold 32 (a scenario built in code is not parsed).
  if (sc.sensor_faults.size() + sc.actuator_faults.size() > config::Scenario::kMaxFaults) {
    throw ConfigError("faults: " + std::to_string(sc.sensor_faults.size() + sc.actuator_faults.size()) +
                      " items, more than " + std::to_string(config::Scenario::kMaxFaults));
  }
  for (std::size_t i = 0; i < sc.sensor_faults.size(); ++i) sensor_fault_bits_.push_back(fault_bit(sc.sensor_fault_item(i)));
  for (std::size_t i = 0; i < sc.actuator_faults.size(); ++i) {
    actuator_fault_bits_.push_back(fault_bit(sc.actuator_fault_item(i)));
  }
}

void PlantStep::reset() noexcept {
  active_.reset(0.0);
  passive_.reset(0.0);
  safe_.reset();
  faults_.reset();
  condition_ = nominal_;
  active_.set_actuator_condition(nominal_);
  passive_.set_actuator_condition(nominal_);
  on_passive_ = false;
  k_ = 0;
}

void PlantStep::sample(std::uint64_t k, std::int64_t stamp_ns, PlantTruth& truth, SensorFrame& frame) noexcept {
  k_ = k;
  const FrameStamp stamp{k, stamp_ns};
  // The actuator's condition at t_k before its truth: a supply fault from t_k
  // already bounds f_a in frame k (as a sensor fault from t_k changes it).
  if (!actuator_faults_.empty()) apply_actuator_faults(static_cast<double>(k) * dt_);
  truth = current().truth();
  truth.stamp = stamp;
  if (!sensor_fault_bits_.empty() || !actuator_fault_bits_.empty()) {
    truth.faults_active = faults_active(static_cast<double>(k) * dt_);
  }
  frame = sensors_.sample(truth, stamp);
  if (!faults_.empty()) faults_.apply(static_cast<double>(k) * dt_, frame);
}

void PlantStep::sample(std::uint64_t k, std::int64_t stamp_ns, PlantTruth& truth, RoadSample& road,
                       SensorFrame& frame) noexcept {
  sample(k, stamp_ns, truth, frame);
  const double t = static_cast<double>(k) * dt_;
  const FrameStamp stamp{k, stamp_ns};
  const road::RoadPoint rp = road_->sample(t);
  road.stamp = stamp;
  road.t_s = t;
  road.z_r_m = rp.z_r_m;
  road.dz_r_mps = rp.dz_r_mps;
}

void PlantStep::apply_actuator_faults(double t_s) noexcept {
  const model::ActuatorCondition c = actuator_faults_.at(t_s);
  if (c == condition_) return;
  condition_ = c;
  active_.set_actuator_condition(c);
  passive_.set_actuator_condition(c);  // its spool sticks too (it has no hydraulics)
}

std::uint64_t PlantStep::faults_active(double t_s) const noexcept {
  std::uint64_t mask = 0;
  const std::uint32_t s = faults_.active_mask(t_s);
  for (std::size_t i = 0; i < sensor_fault_bits_.size() && i < 32; ++i) {
    mask |= (s >> i & 1U) != 0 ? sensor_fault_bits_[i] : 0;
  }
  const std::uint32_t a = actuator_faults_.active_mask(t_s);
  for (std::size_t i = 0; i < actuator_fault_bits_.size() && i < 32; ++i) {
    mask |= (a >> i & 1U) != 0 ? actuator_fault_bits_[i] : 0;
  }
  return mask;
}

double PlantStep::advance(bool fresh, double i_sv_m, double bypass_cmd) noexcept {
  const double t = static_cast<double>(k_) * dt_;
  const SafeDecision d = safe_.step(fresh, i_sv_m, t);
  if (bypass_physical_) {
    // The safe state's "actuator disabled" is the bypass opened (and the spool
    // at safe_i_sv_m); in hold the bypass is closed, in normal mode it is the
    // command's (held with it on a miss). A stuck bypass ignores them all
    // (QuarterCarPlant::set_actuator_condition).
    const double o = d.passive ? 1.0 : (safe_.mode() == SafeMode::hold ? 0.0 : bypass_cmd);
    active_.set_bypass_command(o);
    active_.advance_to(d.i_sv_m, static_cast<double>(k_ + 1) * dt_);
    return d.i_sv_m;
  }
  if (d.passive != on_passive_) {
    // Hand the state over with the actuator force at zero (disabled, or
    // re-enabled from rest).
    model::QuarterCarPlant& from = current();
    model::PlantVector x = from.state();
    x[model::kFa] = 0.0;
    const double t_s = from.t_s();
    const double x_v_m = from.x_v_m();  // the play's memory goes along: the opening does not jump
    on_passive_ = d.passive;
    current().set_state(x, t_s, x_v_m);
  }
  // To the absolute time of step k+1 from the index (as hil sim): never accumulated.
  current().advance_to(d.i_sv_m, static_cast<double>(k_ + 1) * dt_);
  return d.i_sv_m;
}

}  // namespace hil::sim
