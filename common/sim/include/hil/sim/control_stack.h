#pragma once
/// @file control_stack.h
/// Everything between a validated plant state and a valve command, composed
/// per controller mode. The stages are the very objects the rig's services
/// run one per process (force controller: ForceLoop + GainGuard; valve
/// controller: ValveLaw + GainGuard; tuner: TunerStage), called here in the
/// same order with the same data, which is why a lockstep rig reproduces
/// `hil sim`.
///
/// Step k:  demand_k = force(state_k, gains_k)
///          command_k = valve(state_k, demand_k, gains_k)
///          gains_{k+1} = tuner(state_k, demand_k, command_k)   (offered to the guard)
/// Gains computed from frame k take effect at k+1: in the rig they cannot
/// arrive earlier without the controllers waiting on the tuner.

#include <memory>
#include <optional>
#include <vector>

#include "hil/config/scenario.h"
#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/control/valve_loop.h"
#include "hil/control/open_loop_table.h"
#include "hil/sim/tuner_loading.h"

namespace hil::sim {

struct ControlOutput {
  ForceDemand demand;
  ValveCommand command;
  Gains gains_used;
};

class ControlStack {
 public:
  /// @throws ConfigError / std::invalid_argument on invalid configuration.
  explicit ControlStack(const config::Scenario& scenario);

  ControlOutput step(const PlantState& state);
  void reset();

  config::ControllerMode mode() const { return mode_; }
  const control::GainGuard* guard() const { return guard_ ? &*guard_ : nullptr; }
  const fuzzy::TunerStage* tuner() const { return tuner_.get(); }

 private:
  config::ControllerMode mode_;
  Gains initial_gains_;
  std::optional<control::ForceLoop> force_;
  std::unique_ptr<control::ValveLaw> valve_;
  std::optional<control::GainGuard> guard_;
  std::unique_ptr<fuzzy::TunerStage> tuner_;
  std::optional<control::OpenLoopTable> open_loop_;
};

}  // namespace hil::sim
