#pragma once
/// @file frame_window.h
/// The one rule every rig input obeys about its frame number (plant, ingest,
/// force and valve controller): a sample claiming a frame more than
/// `timing.frame_window` frames beyond the frame the receiver expects is
/// rejected and counted (InputFault::future_frame), and never becomes the
/// receiver's "newest" frame. Without it one forged or corrupted sample
/// (frame_seq 2^63) would make every later genuine sample look stale.
///
///  - beyond_window(seq, expected, window): for a receiver that owns the
///    clock (the plant: it published frame `expected` itself, nothing newer
///    can be genuine);
///  - FrameWindow: for a receiver that learns the frame from its inputs
///    (ingest, the controllers). Expected = newest accepted frame + 1 (frame
///    0 before the first). A real-time rig may legitimately jump further (a
///    stalled process, samples overwritten in a KEEP_LAST history, a process
///    restarted into a running rig): after kResyncRun samples beyond the
///    window that follow each other frame by frame (s, s+1, s+2, ...) the
///    window moves to them. A lone forged sample never moves it; a writer
///    forging a consistent stream of frames does (that is what writer
///    ownership, CommandIntake, is for at the plant).
///
/// Real-time safe: no allocation, no logging.

#include <cstdint>

namespace hil::rig {

/// True if `seq` is more than `window` frames after `expected` (wrap-safe:
/// seq = 2^64-1 with expected 0 is beyond, not before).
constexpr bool beyond_window(std::uint64_t seq, std::uint64_t expected, std::uint64_t window) noexcept {
  return seq > expected && seq - expected > window;
}

class FrameWindow {
 public:
  /// Consecutive out-of-window frames (s, s+1, ...) that move the window.
  static constexpr std::uint32_t kResyncRun = 8;

  /// @param window  timing.frame_window [frames], >= 1
  explicit FrameWindow(std::uint64_t window = 2) noexcept : window_(window) {}

  /// Classifies frame `seq`: true if it is within the window (or completes a
  /// resynchronising run) and is now the newest frame if newer; false if it
  /// is beyond the window (rejected: the caller counts it as future_frame).
  /// A frame at or before the newest is accepted here (being stale is the
  /// caller's rule).
  bool admit(std::uint64_t seq) noexcept {
    if (!beyond_window(seq, expected(), window_)) {
      run_ = 0;
      note(seq);
      return true;
    }
    run_ = (run_ > 0 && seq == run_last_ + 1) ? run_ + 1 : 1;
    run_last_ = seq;
    if (run_ < kResyncRun) return false;
    run_ = 0;
    note(seq);
    ++resyncs_;
    return true;
  }

  /// The frame a genuine sample is expected to carry next.
  std::uint64_t expected() const noexcept { return any_ ? newest_ + 1 : 0; }
  std::uint64_t window() const noexcept { return window_; }
  /// How often a run of frames beyond the window moved it.
  std::uint64_t resyncs() const noexcept { return resyncs_; }

 private:
  void note(std::uint64_t seq) noexcept {
    if (!any_ || seq > newest_) newest_ = seq;
    any_ = true;
  }

  std::uint64_t window_;
  bool any_ = false;
  std::uint64_t newest_ = 0;
  std::uint32_t run_ = 0;
  std::uint64_t run_last_ = 0;
  std::uint64_t resyncs_ = 0;
};

}  // namespace hil::rig
