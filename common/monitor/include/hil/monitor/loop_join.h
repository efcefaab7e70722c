#pragma once
/// @file loop_join.h
/// The monitor's loop latency: each sensor frame k joined with the first
/// valve command that answers it (its stamp carries frame_seq k), in either
/// arrival order. Loop latency = the command's source stamp - the frame's;
/// rx latency = the command's reception at the monitor - the frame's stamp.
/// A ring of kSlots frames: a frame overwritten unanswered counts as
/// unanswered. No DDS, no locking (the caller's).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hil/monitor/histogram.h"

namespace hil::monitor {

class LoopJoin {
 public:
  static constexpr std::size_t kSlots = 2048;

  void on_frame(std::uint64_t seq, std::int64_t src_ns);
  void on_command(std::uint64_t seq, std::int64_t src_ns, std::int64_t rx_ns);

  std::uint64_t frames() const noexcept { return frames_seen_; }
  std::uint64_t answered() const noexcept { return answered_; }
  std::uint64_t unanswered() const noexcept { return unanswered_; }
  /// Latencies [ns] joined since the last clear_window(), in join order.
  const std::vector<std::int64_t>& window_ns() const noexcept { return window_; }
  const std::vector<std::int64_t>& rx_window_ns() const noexcept { return rx_window_; }
  /// Every latency joined.
  const Histogram& total() const noexcept { return total_; }
  const Histogram& rx_total() const noexcept { return rx_total_; }
  void clear_window() noexcept {
    window_.clear();
    rx_window_.clear();
  }

 private:
  struct FrameSlot {
    std::uint64_t seq = 0;
    std::int64_t src_ns = 0;
    bool used = false;
    bool answered = false;
  };
  struct CommandSlot {
    std::uint64_t seq = 0;
    std::int64_t src_ns = 0;
    std::int64_t rx_ns = 0;
    bool used = false;
  };
  std::vector<FrameSlot> frames_ = std::vector<FrameSlot>(kSlots);
  std::vector<CommandSlot> pending_ = std::vector<CommandSlot>(kSlots);  // commands before their frame
  std::uint64_t frames_seen_ = 0;
  std::uint64_t answered_ = 0;
  std::uint64_t unanswered_ = 0;
  std::vector<std::int64_t> window_, rx_window_;
  Histogram total_, rx_total_;
};

}  // namespace hil::monitor
