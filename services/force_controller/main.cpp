// hil-force-controller: step 1 of the cascade (hil::control::ForceLoop with
// a GainGuard, the objects hil sim's ControlStack runs). Per hil/plant_state
// k it publishes hil/force_demand k, using the gains in force: the
// scenario's controller.gains, then every hil/gains set stamped before k
// (type1/type2 in lockstep: it waits for the set stamped k-1 first).
// passive / open_loop: a zero demand with the frame's stamp (the valve
// controller needs it to answer the frame).
//
// Rejected input (PlantState invalid or non-finite): the force loop holds
// f_d; the service counts it and logs the reason once per status period.
#include <spdlog/spdlog.h>

#include <optional>

#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/ingest/ingest.h"
#include "hil/rig/rig.h"
#include "hil/transport/convert.h"

namespace {

using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

class ForceService {
 public:
  ForceService(ServiceRuntime& rt, const hil::rig::InjectedDelay& delay)
      : rt_(rt),
        delay_(delay),
        cascade_(rt.scenario().controller.uses_cascade()),
        guard_(rt.scenario().controller.gains),
        inbox_(guard_),
        gate_(rt.scenario().controller.uses_tuner() && rt.rig().mode == hil::rig::TimingMode::lockstep,
              static_cast<std::int64_t>(rt.rig().timing.gains_timeout_s * 1e9)),
        state_r_(rt.reader<Topic::plant_state>()),
        gains_r_(rt.reader<Topic::gains>()),
        demand_w_(rt.writer<Topic::force_demand>()) {
    if (cascade_) {
      force_.emplace(rt.scenario().controller.control.force);
      force_->reset();
    }
    waiter_.add(state_r_);
    waiter_.add(gains_r_);
    rt_.watch_commands(waiter_);
    rt_.on_report([this] { report(); });
  }

  int run() {
    rt_.announce_ready();
    rt_.enter_realtime();
    while (rt_.running()) {
      take_inputs();
      if (hil::rig::aligned(join_, state_)) {
        bool timed_out = false;
        const std::uint64_t k = state_.seq();
        if (gate_.ready(k, inbox_, hil::rig::monotonic_ns(), timed_out)) {
          if (timed_out) ++gains_timeouts_;
          step();
          rt_.housekeeping();
          continue;
        }
        waiter_.wait(std::chrono::nanoseconds(std::min<std::int64_t>(gate_.remaining_ns(hil::rig::monotonic_ns()),
                                                                     10'000'000)));
      } else {
        waiter_.wait(std::chrono::milliseconds(100));
      }
      rt_.housekeeping();
    }
    return 0;
  }

 private:
  void take_inputs() noexcept {
    while (gains_r_.take(gains_idl_)) {
      tr::from_idl(gains_idl_, gains_);
      inbox_.push(gains_);
    }
    while (state_r_.take(state_idl_)) {
      tr::from_idl(state_idl_, state_in_);
      state_.offer(state_in_, cursor_, join_);
    }
    auto& st = rt_.stats();
    st.stale_inputs = join_.stale;
    st.skipped_frames = join_.skipped;
  }

  void step() noexcept {
    const std::int64_t t0 = hil::rig::monotonic_ns();
    const hil::PlantState& s = state_.front();
    const std::uint64_t k = s.stamp.frame_seq;
    hil::ForceDemand demand;
    demand.stamp = s.stamp;
    if (cascade_) {
      inbox_.apply_before(k);
      demand = force_->update(s, guard_.gains());
    }
    const hil::rig::InputFault fault = hil::rig::check_state(s);
    auto& st = rt_.stats();
    if (fault != hil::rig::InputFault::none) {
      reject_.note(fault, k, s.reject_mask);
      ++st.rejected_inputs;
      ++st.held_cycles;
    }
    tr::to_idl(demand, demand_idl_);
    st.compute.record(hil::rig::monotonic_ns() - t0);
    delay_.apply(st.cycles);
    demand_w_.write(demand_idl_);
    ++st.cycles;
    st.last = s.stamp;
    cursor_.done(k);
    state_.pop();
  }

  void report() {
    const std::uint64_t n = reject_.take_unreported();
    if (n > 0) {
      spdlog::warn("rejected {} plant state(s) since the last report ({} in total: {}; force demand held); last: frame "
                   "{}: {}{}",
                   n, reject_.count, hil::rig::describe_totals(reject_.by_fault), reject_.last_seq, hil::rig::to_string(reject_.last_fault),
                   reject_.last_mask != 0 ? " (" + hil::ingest::Ingest::describe_rejection(reject_.last_mask) + ")"
                                          : std::string());
    }
    if (guard_.rejected_count() != reported_gain_rejects_) {
      spdlog::warn("refused {} gain set(s) in total: {}", guard_.rejected_count(), guard_.last_rejection_message());
      reported_gain_rejects_ = guard_.rejected_count();
    }
    if (join_.stale != reported_stale_ || join_.skipped != reported_skipped_ || gains_timeouts_ != reported_gt_) {
      spdlog::warn("inputs: {} stale (older than expected, dropped), {} frames skipped, {} steps without the "
                   "expected gains (totals)",
                   join_.stale, join_.skipped, gains_timeouts_);
      reported_stale_ = join_.stale;
      reported_skipped_ = join_.skipped;
      reported_gt_ = gains_timeouts_;
    }
  }

  ServiceRuntime& rt_;
  const hil::rig::InjectedDelay& delay_;
  bool cascade_;
  std::optional<hil::control::ForceLoop> force_;
  hil::control::GainGuard guard_;
  hil::rig::GainsInbox inbox_;
  hil::rig::GainsGate gate_;
  tr::Reader<hil_idl::PlantState>& state_r_;
  tr::Reader<hil_idl::Gains>& gains_r_;
  tr::Writer<hil_idl::ForceDemand>& demand_w_;
  tr::Waiter waiter_;
  hil::rig::FrameCursor cursor_;
  hil::rig::JoinCounters join_;
  hil::rig::InputQueue<hil::PlantState> state_;
  hil::PlantState state_in_;
  hil::Gains gains_;
  hil_idl::PlantState state_idl_;
  hil_idl::Gains gains_idl_;
  hil_idl::ForceDemand demand_idl_;
  hil::rig::RejectLog reject_{"plant_state"};
  std::uint64_t gains_timeouts_ = 0;
  std::uint64_t reported_gain_rejects_ = 0;
  std::uint64_t reported_stale_ = 0;
  std::uint64_t reported_skipped_ = 0;
  std::uint64_t reported_gt_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::force_controller,
                    "hil-force-controller: plant state + gains -> force demand (dynamic sliding-mode force loop)");
  hil::rig::InjectedDelay delay;
  delay.add_options(rt.cli());
  return rt.main(argc, argv, [&](ServiceRuntime& r) { return ForceService(r, delay).run(); });
}
