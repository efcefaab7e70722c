#include "hil/rig/inputs.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "hil/ingest/ingest.h"

namespace hil::rig {

const char* to_string(InputFault f) noexcept {
  switch (f) {
    case InputFault::none: return "ok";
    case InputFault::invalid: return "marked invalid by ingest";
    case InputFault::non_finite: return "non-finite value";
    case InputFault::out_of_range: return "out of range";
    case InputFault::future_frame: return "frame beyond the window";
    case InputFault::foreign_writer: return "from a second writer";
  }
  return "?";
}

const char* key_of(InputFault f) noexcept {
  switch (f) {
    case InputFault::none: return "none";
    case InputFault::invalid: return "invalid";
    case InputFault::non_finite: return "non_finite";
    case InputFault::out_of_range: return "out_of_range";
    case InputFault::future_frame: return "future_frame";
    case InputFault::foreign_writer: return "foreign_writer";
  }
  return "unknown";
}

std::string describe_totals(const FaultCounts& by_fault) {
  std::string out;
  for (std::size_t i = 1; i < by_fault.size(); ++i) {
    if (by_fault[i] == 0) continue;
    if (!out.empty()) out += ", ";
    out += std::to_string(by_fault[i]) + " " + to_string(static_cast<InputFault>(i));
  }
  return out.empty() ? "none" : out;
}

void warn_new_rejections(RejectLog& log, const char* what_held) {
  const std::uint64_t n = log.take_unreported();
  if (n == 0) return;
  spdlog::warn("rejected {} input(s) since the last report ({} in total: {}; {} held); last: frame {}: {} {}{}", n,
               log.count, describe_totals(log.by_fault), what_held, log.last_seq, log.input, to_string(log.last_fault),
               log.last_mask != 0 ? " (" + ingest::Ingest::describe_rejection(log.last_mask) + ")" : std::string());
}

InputFault check_state(const PlantState& s) noexcept {
  if (!s.valid) return InputFault::invalid;
  const double v[] = {s.t_s, s.z_s_m, s.dz_s_mps, s.ddz_s_mps2, s.z_u_m, s.dz_u_mps, s.ddz_u_mps2, s.f_a_n, s.x_sp_m};
  for (double x : v) {
    if (!std::isfinite(x)) return InputFault::non_finite;
  }
  return InputFault::none;
}

InputFault check_demand(const ForceDemand& d) noexcept {
  if (!std::isfinite(d.f_d_n) || !std::isfinite(d.df_d_nps) || !std::isfinite(d.ddf_d_nps2) || !std::isfinite(d.s)) {
    return InputFault::non_finite;
  }
  return InputFault::none;
}

InputFault check_command(const ValveCommand& c, double i_sv_limit_m) noexcept {
  if (!std::isfinite(c.i_sv_m) || !std::isfinite(c.s_f_nps) || !std::isfinite(c.bypass_cmd)) {
    return InputFault::non_finite;
  }
  if (std::abs(c.i_sv_m) > i_sv_limit_m) return InputFault::out_of_range;
  if (c.bypass_cmd < 0.0 || c.bypass_cmd > 1.0) return InputFault::out_of_range;
  return InputFault::none;
}

void GainsInbox::push(const Gains& g) noexcept {
  const std::size_t cap = ring_.size();
  if (size_ == cap) {
    guard_->offer(ring_[head_]);
    head_ = (head_ + 1) % cap;
    --size_;
  }
  ring_[(head_ + size_) % cap] = g;
  ++size_;
  if (received_ == 0 || g.stamp.frame_seq > newest_seq_) newest_seq_ = g.stamp.frame_seq;
  ++received_;
}

void GainsInbox::apply_before(std::uint64_t k) noexcept {
  while (size_ > 0 && ring_[head_].stamp.frame_seq < k) {
    guard_->offer(ring_[head_]);
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }
}

}  // namespace hil::rig
