#pragma once
/// @file plant_step.h
/// The plant side of a control step, without DDS: the scenario's road, the
/// QuarterCarPlant, the SensorModel and the safe state. `hil sim` (Simulator)
/// and the plant service (services/plant, and the DAQ stand-in) run this very
/// object, so a lockstep rig and `hil sim` take the same step, safe state
/// included; the services only map topics to these calls.
///
/// Step k (t_k = k / rate, from the index, never accumulated):
///   sample(k, stamp_ns)            the actuator's condition at t_k (model::ActuatorFaults),
///                                  truth_k = plant.truth() with the faults active at t_k
///                                  (faults_active, bit i = item i of faults:), road_k,
///                                  frame_k = faults(sensors(truth_k), t_k)  (the scenario's faults:)
///   advance(fresh, i_sv, bypass)   the safe-state decision, then plant.advance_to(applied, (k+1) / rate)
///
/// The safe state's "actuator disabled" opens the actuator's bypass
/// (BypassParams: a physical valve across the piston, within 2 % of the
/// passive suspension fully open) with the spool at safe_i_sv_m. Without a
/// bypass (actuator.bypass.enabled: false) it is a passive twin of the plant
/// (the same parameters with actuator_active = false) that takes over the
/// state with f_a = 0, and hands it back (f_a = 0) when the safe state ends.
///
/// Real-time safe after construction: sample() and advance() do not
/// allocate, log or throw.

#include <cstdint>
#include <memory>
#include <vector>

#include "hil/config/scenario.h"
#include "hil/core/signals.h"
#include "hil/model/actuator_faults.h"
#include "hil/model/quarter_car_plant.h"
#include "hil/model/sensor_faults.h"
#include "hil/model/sensor_model.h"
#include "hil/road/road.h"
#include "hil/sim/safe_state.h"

namespace hil::sim {

class PlantStep {
 public:
  /// @throws ConfigError / std::invalid_argument on an invalid scenario
  PlantStep(const config::Scenario& scenario, const SafeStateConfig& safe);
  PlantStep(const PlantStep&) = delete;
  PlantStep& operator=(const PlantStep&) = delete;

  /// Step k's outputs (before its command). `stamp_ns`: the frame stamp
  /// (lockstep: llround(t_k * 1e9); real-time: the wall clock).
  void sample(std::uint64_t k, std::int64_t stamp_ns, PlantTruth& truth, RoadSample& road,
              SensorFrame& frame) noexcept;
  /// The same without the road sample (hil sim has no road topic).
  void sample(std::uint64_t k, std::int64_t stamp_ns, PlantTruth& truth, SensorFrame& frame) noexcept;

  /// Back to step 0: plant at rest, safe state normal.
  void reset() noexcept;

  /// Ends step k: `fresh` = the command for frame k arrived (values i_sv_m,
  /// bypass_cmd; on a miss the last command's, held).
  /// @return the command actually applied (after hold / safe state)
  double advance(bool fresh, double i_sv_m, double bypass_cmd = 0.0) noexcept;

  std::uint64_t step() const noexcept { return k_; }
  double period_s() const noexcept { return dt_; }
  std::size_t step_count() const noexcept { return n_; }
  const SafeStateMachine& safe() const noexcept { return safe_; }
  const model::SensorFaults& sensor_faults() const noexcept { return faults_; }
  const model::ActuatorFaults& actuator_faults() const noexcept { return actuator_faults_; }
  /// Bit i: item i of the scenario's faults: active at t_s (what sample() puts in the truth).
  std::uint64_t faults_active(double t_s) const noexcept;
  /// The actuator's condition at the last sample() (nominal without faults).
  const model::ActuatorCondition& actuator_condition() const noexcept { return condition_; }
  SafeMode mode() const noexcept { return safe_.mode(); }
  const model::QuarterCarPlant& active_plant() const noexcept { return active_; }
  /// The plant that integrates now (active, or its passive twin in the safe state).
  const model::QuarterCarPlant& stepping_plant() const noexcept { return on_passive_ ? passive_ : active_; }
  /// The first non-finite component of the stepping plant's state, or -1
  /// (model::first_non_finite): the plant diverged; real-time safe.
  Eigen::Index non_finite_component() const noexcept { return model::first_non_finite(stepping_plant().state()); }

 private:
  model::QuarterCarPlant& current() noexcept { return on_passive_ ? passive_ : active_; }
  static model::PlantParams passive_params(const model::PlantParams& p);
  /// condition_ for t_s, handed to both plants when it changes.
  void apply_actuator_faults(double t_s) noexcept;

  std::unique_ptr<road::Road> road_;
  model::QuarterCarPlant active_;
  model::QuarterCarPlant passive_;
  bool bypass_physical_;  ///< the safe state opens the bypass instead of switching to the twin
  model::SensorModel sensors_;
  model::SensorFaults faults_;
  model::ActuatorFaults actuator_faults_;
  model::ActuatorCondition nominal_;    ///< the actuator as built
  model::ActuatorCondition condition_;  ///< as the last sample() applied it
  /// The bit in PlantTruth::faults_active of each sensor / actuator fault (Scenario::*_fault_item).
  std::vector<std::uint64_t> sensor_fault_bits_, actuator_fault_bits_;
  SafeStateMachine safe_;
  double dt_;
  std::size_t n_;
  std::uint64_t k_ = 0;
  bool on_passive_ = false;
};

}  // namespace hil::sim
