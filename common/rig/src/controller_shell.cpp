#include "hil/rig/controller_shell.h"

#include <spdlog/spdlog.h>

#include "hil/transport/convert.h"

namespace hil::rig {

ControllerShell::ControllerShell(ServiceRuntime& rt, GainsInput gains)
    : rt_(rt),
      guard_(rt.scenario().controller.gains),
      inbox_(guard_),
      gate_(gains == GainsInput::read && rt.scenario().controller.uses_tuner() &&
                rt.rig().mode == TimingMode::lockstep,
            static_cast<std::int64_t>(rt.rig().timing.gains_timeout_s * 1e9)),
      gains_r_(gains == GainsInput::read ? &rt.reader<Topic::gains>() : nullptr) {
  if (gains_r_) waiter_.add(*gains_r_);
  rt_.watch_commands(waiter_);
  rt_.on_report([this] { report(); });
}

void ControllerShell::take_gains() noexcept {
  if (!gains_r_) return;
  while (gains_r_->take(gains_idl_)) {
    transport::from_idl(gains_idl_, gains_);
    inbox_.push(gains_);
  }
}

void ControllerShell::report() {
  if (guard_.rejected_count() != reported_gain_rejects_) {
    spdlog::warn("refused {} gain set(s) in total: {}", guard_.rejected_count(), guard_.last_rejection_message());
    reported_gain_rejects_ = guard_.rejected_count();
  }
  if (join_.stale != reported_stale_ || join_.skipped != reported_skipped_ || join_.future != reported_future_ ||
      gains_timeouts_ != reported_timeouts_) {
    spdlog::warn("inputs: {} stale (older than expected, dropped), {} frames skipped, {} beyond the frame window "
                 "of {} (rejected){} (totals)",
                 join_.stale, join_.skipped, join_.future, frame_window(),
                 gains_r_ ? fmt::format(", {} steps without the expected gains", gains_timeouts_) : std::string());
    reported_stale_ = join_.stale;
    reported_skipped_ = join_.skipped;
    reported_future_ = join_.future;
    reported_timeouts_ = gains_timeouts_;
  }
}

}  // namespace hil::rig
