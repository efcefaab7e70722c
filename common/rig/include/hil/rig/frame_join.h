#pragma once
/// @file frame_join.h
/// How a controller joins its inputs per frame (shared by the force and
/// valve controllers and the tuner). Each input keeps its waiting samples in
/// an InputQueue; a step runs for the newest frame every queue holds.
///
///  - stale: a sample of a frame at or before the last one answered
///    (older than expected): dropped and counted;
///  - skipped: a frame never answered because a newer frame was complete
///    first (real-time overrun), or a queue overflowed: counted;
///  - future: a sample of a frame beyond timing.frame_window of the newest
///    one the queue accepted (FrameWindow, frame_window.h): rejected and
///    counted, never queued, so it cannot make the genuine frames after it
///    stale (InputFault::future_frame; ControllerShell::offer reports it);
///  - in lockstep neither stale nor skipped happens: the plant publishes
///    frame k+1 only after the command of frame k, so every frame is
///    answered in order.
///
/// GainsGate: in type1/type2, step k uses the gains the tuner computed from
/// frame k-1 (hil sim's order). In lockstep a controller waits for that set
/// (at most timing.gains_timeout_s, then runs with the set in force and
/// counts it); in real time it never waits.
///
/// Real-time safe: no allocation, no logging.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "hil/core/signals.h"
#include "hil/rig/frame_window.h"
#include "hil/rig/inputs.h"

namespace hil::rig {

/// The last frame a controller answered.
class FrameCursor {
 public:
  bool stale(std::uint64_t seq) const noexcept { return any_ && seq <= last_; }
  void done(std::uint64_t seq) noexcept {
    any_ = true;
    last_ = seq;
  }
  bool any() const noexcept { return any_; }
  std::uint64_t last() const noexcept { return last_; }

 private:
  bool any_ = false;
  std::uint64_t last_ = 0;
};

struct JoinCounters {
  std::uint64_t stale = 0;
  std::uint64_t skipped = 0;
  std::uint64_t future = 0;  ///< rejected: beyond the frame window
};

/// The waiting samples of one input (a hil:: signal struct with a stamp), in
/// frame order. Fixed capacity: on overflow the oldest is dropped (skipped).
template <class Sig, std::size_t N = 16>
class InputQueue {
 public:
  /// No window: every frame is admitted (for tests of the join alone).
  static constexpr std::uint64_t kNoWindow = ~std::uint64_t{0};

  /// @param frame_window  timing.frame_window [frames] (a service passes the rig's)
  explicit InputQueue(std::uint64_t frame_window = kNoWindow) noexcept : window_(frame_window) {}

  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }
  const Sig& at(std::size_t i) const noexcept { return ring_[(head_ + i) % N]; }
  std::uint64_t seq_at(std::size_t i) const noexcept { return at(i).stamp.frame_seq; }
  const Sig& front() const noexcept { return at(0); }
  std::uint64_t seq() const noexcept { return seq_at(0); }

  /// Appends `v` unless it is beyond the frame window (rejected: returns
  /// InputFault::future_frame) or stale: at or before the cursor, or not
  /// newer than the last waiting sample (a duplicate or out of order).
  InputFault offer(const Sig& v, const FrameCursor& cursor, JoinCounters& n) noexcept {
    const std::uint64_t s = v.stamp.frame_seq;
    if (!window_.admit(s)) {
      ++n.future;
      return InputFault::future_frame;
    }
    if (cursor.stale(s) || (size_ > 0 && s <= seq_at(size_ - 1))) {
      ++n.stale;
      return InputFault::none;
    }
    if (size_ == N) {
      pop();
      ++n.skipped;
    }
    ring_[(head_ + size_) % N] = v;
    ++size_;
    return InputFault::none;
  }
  void pop() noexcept {
    if (size_ == 0) return;
    head_ = (head_ + 1) % N;
    --size_;
  }
  /// Drops the samples of frames before `s`; @return how many
  std::size_t drop_before(std::uint64_t s) noexcept {
    std::size_t n = 0;
    while (size_ > 0 && seq() < s) {
      pop();
      ++n;
    }
    return n;
  }
  bool has(std::uint64_t s) const noexcept {
    for (std::size_t i = 0; i < size_; ++i) {
      if (seq_at(i) == s) return true;
    }
    return false;
  }
  const FrameWindow& window() const noexcept { return window_; }

 private:
  FrameWindow window_;
  std::array<Sig, N> ring_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

/// Picks the NEWEST frame every queue holds a sample of and drops the older
/// samples (counted skipped, once per frame of the first queue), so that
/// every queue's front() is that frame. @return false if there is none yet.
///
/// Lockstep answers every frame in order with this rule (frame k+1 cannot be
/// complete before frame k was answered), even when an input of k+1 arrives
/// before another input of k (the tuner: state k+1 may overtake command k);
/// in real time it answers the newest complete frame (lowest latency).
template <class First, class... Rest>
bool aligned(JoinCounters& n, First& first, Rest&... rest) noexcept {
  if (first.empty() || (rest.empty() || ...)) return false;
  for (std::size_t i = first.size(); i-- > 0;) {
    const std::uint64_t s = first.seq_at(i);
    if ((rest.has(s) && ...)) {
      n.skipped += first.drop_before(s);
      (rest.drop_before(s), ...);
      return true;
    }
  }
  return false;
}

/// Ends the step of the frame at every front().
template <class... Queues>
void pop_fronts(Queues&... q) noexcept {
  (q.pop(), ...);
}

class GainsGate {
 public:
  /// @param wait        wait for the set of frame k-1 (lockstep and type1/type2)
  /// @param timeout_ns  at most this long per step
  GainsGate(bool wait, std::int64_t timeout_ns) noexcept : wait_(wait), timeout_ns_(timeout_ns) {}

  /// May step k run now? Call again with the same k while it returns false.
  /// `timed_out` is set when it runs without the set it waited for.
  bool ready(std::uint64_t k, const GainsInbox& inbox, std::int64_t now_ns, bool& timed_out) noexcept {
    timed_out = false;
    if (!wait_ || k == 0 || inbox.have_through(k - 1)) {
      waiting_ = false;
      return true;
    }
    if (!waiting_ || waiting_for_ != k) {
      waiting_ = true;
      waiting_for_ = k;
      since_ns_ = now_ns;
    }
    if (now_ns - since_ns_ >= timeout_ns_) {
      waiting_ = false;
      timed_out = true;
      return true;
    }
    return false;
  }
  /// How much longer step k may wait [ns] (for a bounded wait).
  std::int64_t remaining_ns(std::int64_t now_ns) const noexcept {
    return waiting_ ? std::max<std::int64_t>(0, since_ns_ + timeout_ns_ - now_ns) : 0;
  }

 private:
  bool wait_;
  std::int64_t timeout_ns_;
  bool waiting_ = false;
  std::uint64_t waiting_for_ = 0;
  std::int64_t since_ns_ = 0;
};

}  // namespace hil::rig
