#include "hil/sim/control_stack.h"

namespace hil::sim {

ControlStack::ControlStack(const config::Scenario& sc)
    : mode_(sc.controller.mode), initial_gains_(sc.controller.gains) {
  using config::ControllerMode;
  if (sc.controller.uses_cascade()) {
    force_.emplace(sc.controller.control.force);
    valve_ = control::make_valve_law(sc.controller.control.valve);
    guard_.emplace(initial_gains_);
  }
  if (sc.controller.uses_tuner()) tuner_ = std::make_unique<fuzzy::TunerStage>(make_tuner_stage(sc.controller.tuner, mode_));
  if (mode_ == ControllerMode::open_loop) open_loop_.emplace(sc.controller.open_loop.file);
}

void ControlStack::reset() {
  if (force_) force_->reset();
  if (valve_) valve_->reset();
  if (guard_) guard_.emplace(initial_gains_);
  if (tuner_) tuner_->reset();
}

ControlOutput ControlStack::step(const PlantState& state) {
  ControlOutput out;
  out.demand.stamp = state.stamp;
  out.command.stamp = state.stamp;
  switch (mode_) {
    case config::ControllerMode::passive:
      break;
    case config::ControllerMode::open_loop:
      out.command.i_sv_m = open_loop_->i_sv_m(state.t_s);
      break;
    case config::ControllerMode::fixed:
    case config::ControllerMode::type1:
    case config::ControllerMode::type2: {
      out.gains_used = guard_->gains();
      out.demand = force_->update(state, out.gains_used);
      out.command = valve_->update(state, out.demand, out.gains_used);
      if (tuner_) guard_->offer(tuner_->update(state, out.demand, out.command));
      break;
    }
  }
  return out;
}

}  // namespace hil::sim
