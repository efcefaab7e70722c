#include "hil/rig/safe_state.h"

namespace hil::rig {

const char* to_string(SafeMode m) noexcept {
  switch (m) {
    case SafeMode::normal: return "normal";
    case SafeMode::hold: return "hold";
    case SafeMode::passive: return "passive";
  }
  return "?";
}

void SafeStateMachine::reset() noexcept {
  mode_ = SafeMode::normal;
  consecutive_misses_ = 0;
  consecutive_fresh_ = 0;
  last_command_m_ = 0.0;
  entered_t_s_ = 0.0;
  missed_total_ = fresh_total_ = held_cycles_ = safe_entries_ = 0;
}

SafeDecision SafeStateMachine::step(bool fresh, double i_sv_m, double t_s) noexcept {
  if (fresh) {
    ++fresh_total_;
  } else {
    ++missed_total_;
  }
  if (mode_ == SafeMode::normal) {
    if (fresh) {
      consecutive_misses_ = 0;
      last_command_m_ = i_sv_m;
      return {i_sv_m, false};
    }
    if (++consecutive_misses_ < config_.max_missed_commands) {
      ++held_cycles_;
      return {last_command_m_, false};
    }
    mode_ = SafeMode::hold;
    ++safe_entries_;
    entered_t_s_ = t_s;
    consecutive_fresh_ = 0;
  } else if (fresh) {
    if (++consecutive_fresh_ >= config_.resume_after) {
      mode_ = SafeMode::normal;
      consecutive_misses_ = 0;
      last_command_m_ = i_sv_m;
      return {i_sv_m, false};
    }
  } else {
    consecutive_fresh_ = 0;
  }
  if (mode_ == SafeMode::hold && t_s - entered_t_s_ >= config_.hold_s) mode_ = SafeMode::passive;
  return {config_.safe_i_sv_m, mode_ == SafeMode::passive};
}

}  // namespace hil::rig
