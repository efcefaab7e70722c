#include "hil/model/actuator_faults.h"

#include <cmath>

namespace hil::model {

namespace {

constexpr std::string_view kNames[kActuatorFaultKindCount] = {"spool_stuck", "valve_gain", "supply_pressure",
                                                              "leakage", "bypass_stuck"};

bool overlap(const ActuatorFault& a, const ActuatorFault& b) {
  return fault_windows_overlap(a.start_s, a.duration_s, b.start_s, b.duration_s);
}

}  // namespace

std::string_view to_string(ActuatorFaultKind kind) noexcept { return kNames[static_cast<std::size_t>(kind)]; }

std::optional<ActuatorFaultKind> actuator_fault_kind(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kActuatorFaultKindCount; ++i) {
    if (kNames[i] == name) return static_cast<ActuatorFaultKind>(i);
  }
  return std::nullopt;
}

Problems validate_actuator_faults(const std::vector<ActuatorFault>& faults, const PlantParams& plant,
                                  const std::vector<std::string>& keys, const std::string& prefix) {
  Problems p;
  auto key_of = [&](std::size_t i) { return fault_key(keys, prefix, i); };
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const ActuatorFault& f = faults[i];
    const std::string k = key_of(i) + ".";
    validate_fault_window(p, k, f.start_s, f.duration_s);
    switch (f.kind) {
      case ActuatorFaultKind::spool_stuck:
        break;
      case ActuatorFaultKind::valve_gain:
        require(p, std::isfinite(f.value) && f.value >= 0.0 && f.value <= 1.0, k + "value", f.value,
                "must be in [0, 1] (the share of the valve's flow left)");
        break;
      case ActuatorFaultKind::supply_pressure:
        require(p, std::isfinite(f.value) && f.value > 0.0 && f.value <= plant.actuator.P_s_pa, k + "value", f.value,
                "must be in (0, actuator.P_s_pa = " + std::to_string(plant.actuator.P_s_pa) +
                    "] Pa (the supply pressure during the fault)");
        break;
      case ActuatorFaultKind::leakage:
        require(p, std::isfinite(f.value) && f.value >= 0.0 && f.value <= 1e4, k + "value", f.value,
                "must be in [0, 1e4] 1/s (the leakage beta during the fault)");
        // RK4 on ḟ_a = −β f_a is stable for β h <= 2.78; the plant keeps 2.
        require(p, !(f.value * plant.integrator.max_step_s > 2.0), k + "value", f.value,
                "times sim.max_step_s (" + std::to_string(plant.integrator.max_step_s) +
                    " s) exceeds 2: the integration would diverge (shorten sim.max_step_s)");
        break;
      case ActuatorFaultKind::bypass_stuck:
        require(p, std::isfinite(f.value) && f.value >= 0.0 && f.value <= 1.0, k + "value", f.value,
                "must be in [0, 1] (the opening it is stuck at: 0 closed, 1 open)");
        require(p, !(f.value > 0.0 && f.value < plant.bypass.seat_opening), k + "value", f.value,
                "is below actuator.bypass.seat_opening (" + std::to_string(plant.bypass.seat_opening) +
                    "): the poppet would sit closed; say 0 for stuck closed");
        if (!plant.bypass.enabled) {
          p.push_back({k + "kind", "bypass_stuck", "needs a bypass (actuator.bypass.enabled: true)"});
        }
        break;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (faults[j].kind != f.kind || !overlap(f, faults[j])) continue;
      p.push_back({k + "kind", std::string(to_string(f.kind)),
                   "overlaps " + key_of(j) + ", a " + std::string(to_string(f.kind)) +
                       " fault too: one of a kind at a time"});
    }
  }
  return p;
}

ActuatorFaults::ActuatorFaults(std::vector<ActuatorFault> faults, const PlantParams& plant)
    : faults_(std::move(faults)), nominal_(ActuatorCondition::nominal(plant.actuator)) {
  throw_if_any(validate_actuator_faults(faults_, plant), "actuator faults");
}

ActuatorCondition ActuatorFaults::at(double t_s) const noexcept {
  ActuatorCondition c = nominal_;
  for (const ActuatorFault& f : faults_) {
    if (!f.active(t_s)) continue;
    switch (f.kind) {
      case ActuatorFaultKind::spool_stuck: c.spool_stuck = true; break;
      case ActuatorFaultKind::valve_gain: c.flow_gain = f.value; break;
      case ActuatorFaultKind::supply_pressure: c.supply_pressure_pa = f.value; break;
      case ActuatorFaultKind::leakage: c.beta_per_s = f.value; break;
      case ActuatorFaultKind::bypass_stuck: c.bypass_command = f.value; break;
    }
  }
  return c;
}

std::uint32_t ActuatorFaults::active_mask(double t_s) const noexcept {
  std::uint32_t m = 0;
  for (std::size_t i = 0; i < faults_.size() && i < 32; ++i) {
    if (faults_[i].active(t_s)) m |= 1U << i;
  }
  return m;
}

}  // namespace hil::model
