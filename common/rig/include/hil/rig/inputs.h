#pragma once
/// @file inputs.h
/// What the controllers check about their inputs, and the bookkeeping that
/// lets them log why they rejected one without logging in the cyclic step.
///
/// Ingest validates raw frames (finite, in range: hil::ingest::Ingest) and
/// marks a rejected frame PlantState::valid = false; the control laws hold
/// their outputs on such a state (and on any non-finite input). The services
/// additionally classify each input here, count it, and remember the last
/// reason; a reporter outside the step turns that into one log line per
/// status period.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hil/control/gains.h"
#include "hil/core/signals.h"

namespace hil::rig {

/// Why an input was rejected. The numeric value is the reason code of
/// Health::rejected_by_reason / Health::last_rejection (idl/Health.idl):
/// append new reasons, never renumber.
enum class InputFault : std::uint8_t {
  none = 0,
  invalid = 1,         ///< PlantState::valid == false (ingest rejected the frame)
  non_finite = 2,      ///< a NaN or infinite field
  out_of_range = 3,    ///< finite but outside its documented range (e.g. |i_sv| > the spool stroke)
  future_frame = 4,    ///< frame_seq beyond timing.frame_window of the expected frame (frame_window.h)
  foreign_writer = 5,  ///< from a second writer of a topic that has one (the plant's valve commands)
};
/// Reason codes 0..kInputFaultCount-1 (Health carries this many).
inline constexpr std::size_t kInputFaultCount = 6;
using FaultCounts = std::array<std::uint64_t, kInputFaultCount>;
const char* to_string(InputFault f) noexcept;
/// A stable identifier of the reason ("future_frame"), for JSON keys.
const char* key_of(InputFault f) noexcept;

/// "3 marked invalid by ingest, 1 non-finite value" (allocates: for reports).
std::string describe_totals(const FaultCounts& by_fault);

/// Real-time safe checks.
InputFault check_state(const PlantState& s) noexcept;
InputFault check_demand(const ForceDemand& d) noexcept;
/// A valve command as the plant receives it: i_sv_m, s_f_nps and bypass_cmd
/// finite (non_finite), bypass_cmd in [0, 1] and |i_sv_m| <= i_sv_limit_m (out_of_range; the plant passes
/// its actuator.spool_stroke: a genuine valve loop clips to i_sv_limit_m,
/// which validation keeps within the stroke). NaN limit: no range check.
InputFault check_command(const ValveCommand& c, double i_sv_limit_m) noexcept;

/// The last rejection of one input, counted in the cyclic step and
/// reported (allocating, logging) outside it.
struct RejectLog {
  const char* input = "";       ///< e.g. "plant_state"
  std::uint64_t count = 0;      ///< rejections so far
  std::uint64_t reported = 0;   ///< count at the last report
  std::uint64_t last_seq = 0;   ///< frame of the last rejection
  InputFault last_fault = InputFault::none;
  std::uint32_t last_mask = 0;  ///< PlantState::reject_mask of the last rejection
  FaultCounts by_fault{};       ///< rejections per InputFault

  void note(InputFault f, std::uint64_t seq, std::uint32_t mask = 0) noexcept {
    ++count;
    ++by_fault[static_cast<std::size_t>(f) % by_fault.size()];
    last_fault = f;
    last_seq = seq;
    last_mask = mask;
  }
  /// New rejections since the last report (and marks them reported).
  std::uint64_t take_unreported() noexcept {
    const std::uint64_t n = count - reported;
    reported = count;
    return n;
  }
};

/// Logs (warning) the rejections `log` counted since the last call, if any:
/// how many, the totals per fault, what the service held instead, and the
/// last one with its reason. For a service's periodic report, never the cycle.
void warn_new_rejections(RejectLog& log, const char* what_held);

/// Gains that arrived on hil/gains, waiting to take effect: a set stamped
/// with frame j is in force from step j + 1 on (the rule of hil sim's
/// ControlStack: gains computed from frame k take effect at k + 1). Config
/// gains (stamp 0) thus apply from step 1, identical to the initial set.
/// Capacity fixed at construction (the only allocation); on overflow the
/// oldest set is offered at once.
class GainsInbox {
 public:
  static constexpr std::size_t kDefaultCapacity = 64;

  explicit GainsInbox(control::GainGuard& guard, std::size_t capacity = kDefaultCapacity)
      : guard_(&guard), ring_(capacity > 0 ? capacity : 1) {}

  /// A set as it arrived (arrival order = stamp order from one tuner).
  void push(const Gains& g) noexcept;
  /// Offers the guard every pending set stamped before frame k, in order.
  void apply_before(std::uint64_t k) noexcept;
  /// True once a set stamped >= seq has arrived.
  bool have_through(std::uint64_t seq) const noexcept { return received_ > 0 && newest_seq_ >= seq; }
  std::uint64_t received() const noexcept { return received_; }
  std::size_t pending() const noexcept { return size_; }
  const control::GainGuard& guard() const noexcept { return *guard_; }

 private:
  control::GainGuard* guard_;
  std::vector<Gains> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t newest_seq_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace hil::rig
