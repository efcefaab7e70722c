#pragma once
/// @file controller_shell.h
/// What the loop's services (the force and the valve controller, the tuner)
/// share, so that each is only its own inputs and its own step (ros2_control's
/// split: the shell is the controller manager's part, the step is the
/// controller):
///
///  - for the controllers (GainsInput::read), the gains in force: a GainGuard
///    (refuses non-Hurwitz or non-finite sets) fed by hil/gains through a
///    GainsInbox, applied per frame k to every set stamped before k, exactly
///    as hil sim's ControlStack does; in lockstep with a tuner (type1/type2),
///    the GainsGate: step k waits (at most timing.gains_timeout_s) for the set
///    the tuner made at k-1. The tuner makes the gains and reads none
///    (GainsInput::none);
///  - the frame-join bookkeeping (FrameCursor, JoinCounters) into the
///    process's CycleStats, and where every input enters: offer() (the
///    frame window of timing.frame_window, a rejection counted per reason);
///  - the cyclic loop: take inputs; when frame k is complete and its gains
///    are in, step; otherwise wait on every reader (and rig_command);
///  - the periodic report of refused gain sets, stale or skipped inputs and
///    steps run without the expected gains.
/// Real-time: run()'s loop and take_gains() allocate nothing.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>

#include "hil/control/gains.h"
#include "hil/core/signals.h"
#include "hil/rig/fault_injection.h"
#include "hil/rig/frame_join.h"
#include "hil/rig/inputs.h"
#include "hil/rig/realtime.h"
#include "hil/rig/service_runtime.h"
#include "hil/rig/stats.h"
#include "hil/transport/waiter.h"

namespace hil::rig {

/// Where an input sample of a controller (or the tuner) enters: offered to
/// its queue against the cursor; one beyond the frame window is rejected,
/// noted in `log` (as input `input`) and counted per reason in `stats`.
/// Real-time safe.
template <class Sig, std::size_t N>
void offer_input(InputQueue<Sig, N>& queue, const Sig& v, const FrameCursor& cursor, JoinCounters& join,
                 RejectLog& log, const char* input, CycleStats& stats) noexcept {
  const InputFault fault = queue.offer(v, cursor, join);
  if (fault == InputFault::none) return;
  log.input = input;
  log.note(fault, v.stamp.frame_seq);
  stats.reject(fault);
}

/// Whether a loop service reads hil/gains: the controllers do; the tuner,
/// which publishes them, does not.
enum class GainsInput { read, none };

class ControllerShell {
 public:
  /// Creates the gains reader (GainsInput::read), watches it and
  /// rig_command, registers the report.
  explicit ControllerShell(ServiceRuntime& rt, GainsInput gains = GainsInput::read);
  ControllerShell(const ControllerShell&) = delete;
  ControllerShell& operator=(const ControllerShell&) = delete;

  /// The service's own readers are added here too.
  transport::Waiter& waiter() noexcept { return waiter_; }
  FrameCursor& cursor() noexcept { return cursor_; }
  JoinCounters& join() noexcept { return join_; }

  /// The gains for frame k: every set stamped before k applied.
  const hil::Gains& gains_for(std::uint64_t k) noexcept {
    inbox_.apply_before(k);
    return guard_.gains();
  }

  /// timing.frame_window, for the service's InputQueues.
  std::uint64_t frame_window() const noexcept { return static_cast<std::uint64_t>(rt_.rig().timing.frame_window); }

  /// Where an input sample enters: offered to its queue against the cursor;
  /// one beyond the frame window is rejected, noted in `log` (as input
  /// `input`) and counted per reason in the process's CycleStats.
  template <class Sig, std::size_t N>
  void offer(InputQueue<Sig, N>& queue, const Sig& v, RejectLog& log, const char* input) noexcept {
    offer_input(queue, v, cursor_, join_, log, input, rt_.stats());
  }

  /// A rejected input of frame k (fault none: nothing): logged in `log`,
  /// counted in the process's CycleStats as rejected (per reason) and as a
  /// held cycle.
  void note_rejection(RejectLog& log, InputFault fault, std::uint64_t k, std::uint32_t reject_mask) noexcept {
    if (fault == InputFault::none) return;
    log.note(fault, k, reject_mask);
    rt_.stats().reject(fault);
    ++rt_.stats().held_cycles;
  }

  /// The end of every step: the compute time since t0_ns recorded, the
  /// injected delay applied (fault injection), frame k's output `sample`
  /// (stamped `stamp`) published, the cycle counted and the cursor moved on.
  template <class IdlT>
  void publish(transport::Writer<IdlT>& writer, const IdlT& sample, std::uint64_t k, const hil::FrameStamp& stamp,
               std::int64_t t0_ns, const InjectedDelay& delay) {
    CycleStats& st = rt_.stats();
    st.compute.record(monotonic_ns() - t0_ns);
    delay.apply(st.cycles);
    writer.write(sample);
    ++st.cycles;
    st.last = stamp;
    cursor_.done(k);
  }

  /// The cyclic loop until the process is told to stop.
  /// @param take_inputs  () -> void: take every new sample of the service's readers
  /// @param ready_frame  () -> std::optional<std::uint64_t>: frame k when all its inputs are in
  /// @param step         () -> void: compute and publish frame k
  /// @param on_ready     once every endpoint has matched, before the loop (the
  ///                     tuner's fixed gains); not on the real-time path
  /// @return the process's exit code (0)
  template <class TakeInputs, class ReadyFrame, class Step>
  int run(TakeInputs&& take_inputs, ReadyFrame&& ready_frame, Step&& step,
          const std::function<void()>& on_ready = {}) {
    rt_.announce_ready();
    if (on_ready) on_ready();
    rt_.enter_realtime();
    while (rt_.running()) {
      take_gains();
      take_inputs();
      rt_.stats().stale_inputs = join_.stale;
      rt_.stats().skipped_frames = join_.skipped;
      if (const std::optional<std::uint64_t> k = ready_frame()) {
        bool timed_out = false;
        if (gate_.ready(*k, inbox_, monotonic_ns(), timed_out)) {
          if (timed_out) ++gains_timeouts_;
          step();
          rt_.housekeeping();
          continue;
        }
        // Waiting for the tuner's set of k-1: never longer than the gate allows.
        waiter_.wait(std::chrono::nanoseconds(std::min<std::int64_t>(gate_.remaining_ns(monotonic_ns()), 10'000'000)));
      } else {
        waiter_.wait(std::chrono::milliseconds(100));
      }
      rt_.housekeeping();
    }
    return 0;
  }

 private:
  void take_gains() noexcept;
  void report();

  ServiceRuntime& rt_;
  hil::control::GainGuard guard_;
  GainsInbox inbox_;
  GainsGate gate_;
  transport::Reader<hil_idl::Gains>* gains_r_;  ///< null with GainsInput::none
  transport::Waiter waiter_;
  FrameCursor cursor_;
  JoinCounters join_;
  hil::Gains gains_;
  hil_idl::Gains gains_idl_;
  std::uint64_t gains_timeouts_ = 0;
  std::uint64_t reported_gain_rejects_ = 0;
  std::uint64_t reported_stale_ = 0;
  std::uint64_t reported_skipped_ = 0;
  std::uint64_t reported_future_ = 0;
  std::uint64_t reported_timeouts_ = 0;
};

}  // namespace hil::rig
