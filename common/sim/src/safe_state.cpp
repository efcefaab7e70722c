#include "hil/sim/safe_state.h"

#include <cmath>
#include <sstream>

namespace hil::sim {

Problems SafeStateConfig::validate(double spool_stroke_m, const std::string& k) const {
  Problems p;
  std::ostringstream stroke;
  stroke << spool_stroke_m;
  require(p, max_missed_commands >= 1 && max_missed_commands <= 1000000, k + ".max_missed_commands",
          max_missed_commands, "must be in [1, 1e6]");
  require(p, std::isfinite(safe_i_sv_m) && std::abs(safe_i_sv_m) <= spool_stroke_m, k + ".safe_i_sv_m", safe_i_sv_m,
          "must be finite and within the spool stroke (actuator.spool_stroke = " + stroke.str() + " m)");
  require(p, std::isfinite(hold_s) && hold_s >= 0.0 && hold_s <= 3600.0, k + ".hold_s", hold_s, "must be in [0, 3600] s");
  require(p, resume_after >= 1 && resume_after <= 1000000, k + ".resume_after", resume_after, "must be in [1, 1e6]");
  return p;
}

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

}  // namespace hil::sim
