#include "hil/monitor/loop_join.h"

namespace hil::monitor {

void LoopJoin::on_frame(std::uint64_t seq, std::int64_t src_ns) {
  ++frames_seen_;
  auto& f = frames_[seq % kSlots];
  if (f.used && !f.answered && f.seq != seq) ++unanswered_;
  f = {seq, src_ns, true, false};
  auto& c = pending_[seq % kSlots];
  if (c.used && c.seq == seq) {
    c.used = false;
    on_command(seq, c.src_ns, c.rx_ns);
  }
}

void LoopJoin::on_command(std::uint64_t seq, std::int64_t src_ns, std::int64_t rx_ns) {
  auto& f = frames_[seq % kSlots];
  if (f.used && f.seq == seq) {
    if (f.answered) return;  // a second command for the same frame: the first one counts
    f.answered = true;
    ++answered_;
    const std::int64_t loop = src_ns - f.src_ns;
    const std::int64_t rx = rx_ns - f.src_ns;
    window_.push_back(loop);
    rx_window_.push_back(rx);
    total_.record(loop);
    rx_total_.record(rx);
    return;
  }
  pending_[seq % kSlots] = {seq, src_ns, rx_ns, true};
}

}  // namespace hil::monitor
