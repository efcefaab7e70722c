#pragma once
/// @file actuator_faults.h
/// Faults of the servo valve, the hydraulics and the bypass (issue 17): what
/// wear, contamination or a failing power unit does to the actuator of
/// eq. (3)-(4). Each acts on the plant, not on a measurement:
///
///   spool_stuck      x_sp held at its value at the fault's first sample: the
///                    valve's command is replaced by that position, so eq. (3)
///                    gives ẋ_sp = 0 exactly (no value)
///   valve_gain       the valve passes `value` × its flow at every opening:
///                    γ' = value · γ in eq. (4)                     [1], [0, 1]
///   supply_pressure  the supply pressure is `value`                [Pa], (0, P_s]:
///                    the flow root sqrt(P_s' − sgn(x_v) f_a / A_p) and the
///                    limit |f_a| ≤ P_s' A_p (f_a is clamped onto it at once)
///   leakage          the internal leakage β of eq. (4) is `value`  [1/s], [0, 1e4]
///   bypass_stuck     the bypass is commanded `value`, whatever the controller
///                    or the safe state ask (0: stuck closed, 1: stuck open; it
///                    moves there with its lag)                  [1], [0, 1]
///
/// A fault is active for start_s <= t < start_s + duration_s, edges to within
/// 1 ns (as SensorFault). Faults of different kinds combine; two of one kind
/// may not overlap in time (which one the actuator shows would depend on list
/// order). The relief (blow-off) keeps its nominal crack pressure: it is a
/// valve of its own, set in absolute terms. A passive plant (no actuator:
/// the reference a campaign compares against) takes them and is unchanged. Pure and deterministic; at()
/// allocates nothing.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hil/core/problems.h"
#include "hil/model/fault_window.h"
#include "hil/model/plant_params.h"

namespace hil::model {

enum class ActuatorFaultKind : std::uint8_t { spool_stuck, valve_gain, supply_pressure, leakage, bypass_stuck };
inline constexpr std::size_t kActuatorFaultKindCount = 5;

/// Config spelling ("spool_stuck", ...).
std::string_view to_string(ActuatorFaultKind kind) noexcept;
std::optional<ActuatorFaultKind> actuator_fault_kind(std::string_view name) noexcept;

struct ActuatorFault {
  ActuatorFaultKind kind = ActuatorFaultKind::valve_gain;
  double start_s = 0.0;                                         ///< >= 0
  double duration_s = std::numeric_limits<double>::infinity();  ///< > 0; infinite: to the end
  double value = 1.0;  ///< per kind (see the file comment); unused by spool_stuck

  bool active(double t_s) const noexcept {
    return t_s >= start_s - kTimeTolerance_s && t_s < start_s + duration_s - kTimeTolerance_s;
  }
  static constexpr double kTimeTolerance_s = kFaultTimeTolerance_s;
};

/// Problems of a list of actuator faults for the plant `plant`, keyed
/// `keys[i].value` etc. (keys[i]: the item's place in its file, "faults[3]";
/// missing: prefix[i]): ranges per kind (the supply pressure at most the
/// nominal P_s), a bypass_stuck fault without a bypass, two faults of one
/// kind overlapping in time.
Problems validate_actuator_faults(const std::vector<ActuatorFault>& faults, const PlantParams& plant,
                                  const std::vector<std::string>& keys = {}, const std::string& prefix = "faults");

/// What the actuator is at one instant: nominal, or degraded by the active faults.
struct ActuatorCondition {
  double flow_gain = 1.0;        ///< × γ
  double supply_pressure_pa = 0.0;
  double beta_per_s = 0.0;
  bool spool_stuck = false;      ///< the spool does not move (PlantStep holds its position)
  std::optional<double> bypass_command;  ///< the bypass's command, overriding the controller's

  static ActuatorCondition nominal(const ActuatorParams& a) noexcept {
    ActuatorCondition c;
    c.supply_pressure_pa = a.P_s_pa;
    c.beta_per_s = a.beta_per_s;
    return c;
  }
  /// The valve's and the oil's parameters are nominal (the spool and the
  /// bypass may still be stuck).
  bool hydraulics_nominal(const ActuatorParams& a) const noexcept {
    return flow_gain == 1.0 && supply_pressure_pa == a.P_s_pa && beta_per_s == a.beta_per_s;
  }
  bool operator==(const ActuatorCondition&) const = default;
};

class ActuatorFaults {
 public:
  /// @throws ConfigError if validate_actuator_faults(faults, plant) finds a problem
  ActuatorFaults(std::vector<ActuatorFault> faults, const PlantParams& plant);

  /// The condition at t_s: every active fault applied to the nominal actuator.
  ActuatorCondition at(double t_s) const noexcept;
  /// Bit i set: faults()[i] is active at t_s (the first 32).
  std::uint32_t active_mask(double t_s) const noexcept;

  const std::vector<ActuatorFault>& faults() const noexcept { return faults_; }
  bool empty() const noexcept { return faults_.empty(); }

 private:
  std::vector<ActuatorFault> faults_;
  ActuatorCondition nominal_;
};

}  // namespace hil::model
