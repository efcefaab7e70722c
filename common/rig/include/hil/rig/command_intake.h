#pragma once
/// @file command_intake.h
/// Where a valve command enters the plant (hil-plant; DDS-free so that it is
/// tested without a rig). Every command offered is checked before it can
/// touch the actuator:
///
///  1. finite i_sv_m and s_f_nps, |i_sv_m| <= the spool stroke the plant
///     knows (check_command: non_finite / out_of_range);
///  2. its frame within timing.frame_window of the frame the plant expects
///     an answer to (beyond_window: future_frame). The plant owns the clock,
///     so a command for a frame it has not published yet cannot be genuine;
///  3. from the topic's one writer (foreign_writer): the first writer whose
///     command passed 1 and 2 owns hil/valve_command; commands of any other
///     writer are rejected. release_owner() (the plant calls it when it
///     enters its safe state: the owner has gone quiet) lets the next
///     accepted command's writer take over, so a restarted valve controller
///     is followed.
///
/// A rejected command is counted per reason (RejectLog: logged by the
/// plant's reporter) and never becomes latest(), the command the plant holds
/// (zero-order hold). An accepted one becomes latest() if its frame is not
/// older than latest()'s; an accepted command for a frame other than the one
/// expected is late (counted by the caller, as before).
///
/// Real-time safe: no allocation, no logging, no exception.

#include <array>
#include <cstdint>

#include "hil/core/signals.h"
#include "hil/rig/inputs.h"

namespace hil::rig {

/// The writer a sample came from (DDS: the writer's GUID, SampleMeta::writer_guid).
using WriterId = std::array<std::uint8_t, 16>;

class CommandIntake {
 public:
  /// @param i_sv_limit_m  largest |i_sv_m| accepted [m spool] (the plant: actuator.spool_stroke)
  /// @param frame_window  timing.frame_window [frames]
  CommandIntake(double i_sv_limit_m, std::uint64_t frame_window) noexcept
      : i_sv_limit_m_(i_sv_limit_m), frame_window_(frame_window) {}

  /// Checks command `c` from `writer` while the plant waits for the answer
  /// to frame `expected`. @return InputFault::none if accepted
  InputFault offer(const ValveCommand& c, const WriterId& writer, std::uint64_t expected) noexcept;

  /// The newest accepted command (valid once have()).
  const ValveCommand& latest() const noexcept { return latest_; }
  bool have() const noexcept { return have_; }
  /// The owner may change with the next accepted command.
  void release_owner() noexcept { owned_ = false; }
  bool owned() const noexcept { return owned_; }

  /// Rejections so far, per reason and the last one (for the reporter).
  RejectLog& rejections() noexcept { return log_; }
  const RejectLog& rejections() const noexcept { return log_; }
  /// How often a new writer took over after release_owner().
  std::uint64_t owner_changes() const noexcept { return owner_changes_; }

 private:
  double i_sv_limit_m_;
  std::uint64_t frame_window_;
  ValveCommand latest_{};
  bool have_ = false;
  WriterId owner_{};
  bool owned_ = false;
  bool ever_owned_ = false;
  std::uint64_t owner_changes_ = 0;
  RejectLog log_{"valve_command"};
};

}  // namespace hil::rig
