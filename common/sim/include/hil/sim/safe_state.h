#pragma once
/// @file safe_state.h
/// The plant's reaction to missing valve commands, as a plain state machine
/// (no DDS, no clock: the plant feeds it one decision per control step).
///
///   normal ──(max_missed_commands consecutive misses)──► hold
///   hold   ──(hold_s elapsed)──────────────────────────► passive
///   hold | passive ──(resume_after consecutive fresh commands)──► normal
///
///   normal:  a fresh command is applied; a miss keeps the last command in
///            force (zero-order hold) and is counted.
///   hold:    the valve is commanded to safe_i_sv_m (a defined spool
///            position, e.g. 0 = closed: the oil column locks the suspension).
///   passive: the actuator is disabled (the bypass opened, or without one
///            the plant's passive twin, f_a -> 0; plant_step.h): a plain
///            spring-damper suspension that needs no controller.
///
/// "Fresh" means the command answers the frame the plant expects (lockstep:
/// frame k before advancing from k; real-time: the previous frame at the
/// tick). Real-time safe: step() does not allocate, log or throw.

#include <cstdint>
#include <string>

#include "hil/core/problems.h"

namespace hil::sim {

/// The plant's reaction to missing commands (the rig file's `safe_state:`).
struct SafeStateConfig {
  int max_missed_commands = 10;
  double safe_i_sv_m = 0.0;
  double hold_s = 0.5;
  int resume_after = 3;

  /// @param spool_stroke_m  |safe_i_sv_m| must not exceed it
  Problems validate(double spool_stroke_m, const std::string& prefix = "safe_state") const;
};

enum class SafeMode : std::uint8_t { normal, hold, passive };
const char* to_string(SafeMode m) noexcept;

struct SafeDecision {
  double i_sv_m = 0.0;   ///< the command to apply this step
  bool passive = false;  ///< advance the passive twin (actuator disabled)
};

class SafeStateMachine {
 public:
  explicit SafeStateMachine(const SafeStateConfig& config) noexcept : config_(config) {}

  /// One control step at scenario time t_s. `fresh`: the expected command
  /// arrived, with value `i_sv_m` (ignored otherwise).
  SafeDecision step(bool fresh, double i_sv_m, double t_s) noexcept;
  void reset() noexcept;

  SafeMode mode() const noexcept { return mode_; }
  bool in_safe_state() const noexcept { return mode_ != SafeMode::normal; }
  std::uint64_t missed_total() const noexcept { return missed_total_; }
  std::uint64_t fresh_total() const noexcept { return fresh_total_; }
  int consecutive_misses() const noexcept { return consecutive_misses_; }
  /// Steps run on a held (older) command in normal mode.
  std::uint64_t held_cycles() const noexcept { return held_cycles_; }
  /// Times the safe state was entered.
  std::uint64_t safe_entries() const noexcept { return safe_entries_; }
  double last_command_m() const noexcept { return last_command_m_; }
  const SafeStateConfig& config() const noexcept { return config_; }

 private:
  SafeStateConfig config_;
  SafeMode mode_ = SafeMode::normal;
  int consecutive_misses_ = 0;
  int consecutive_fresh_ = 0;
  double last_command_m_ = 0.0;
  double entered_t_s_ = 0.0;
  std::uint64_t missed_total_ = 0;
  std::uint64_t fresh_total_ = 0;
  std::uint64_t held_cycles_ = 0;
  std::uint64_t safe_entries_ = 0;
};

}  // namespace hil::sim
