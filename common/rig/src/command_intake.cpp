#include "hil/rig/command_intake.h"

#include "hil/rig/frame_window.h"

namespace hil::rig {

InputFault CommandIntake::offer(const ValveCommand& c, const WriterId& writer, std::uint64_t expected) noexcept {
  const std::uint64_t seq = c.stamp.frame_seq;
  InputFault fault = check_command(c, i_sv_limit_m_);
  if (fault == InputFault::none && beyond_window(seq, expected, frame_window_)) fault = InputFault::future_frame;
  if (fault == InputFault::none && owned_ && writer != owner_) fault = InputFault::foreign_writer;
  if (fault != InputFault::none) {
    log_.note(fault, seq);
    return fault;
  }
  if (!owned_) {
    if (ever_owned_ && writer != owner_) ++owner_changes_;
    owner_ = writer;
    owned_ = true;
    ever_owned_ = true;
  }
  if (!have_ || seq >= latest_.stamp.frame_seq) {
    latest_ = c;
    have_ = true;
  }
  return InputFault::none;
}

}  // namespace hil::rig
