// hil-force-controller: step 1 of the cascade (hil::control::ForceLoop with
// a GainGuard, the objects hil sim's ControlStack runs). Per hil/plant_state
// k it publishes hil/force_demand k, using the gains in force: the
// scenario's controller.gains, then every hil/gains set stamped before k
// (type1/type2 in lockstep: it waits for the set stamped k-1 first).
// passive / open_loop: a zero demand with the frame's stamp (the valve
// controller needs it to answer the frame).
//
// Rejected input (PlantState invalid or non-finite): the force loop holds
// f_d; the service counts it and logs the reason once per status period. A
// state beyond timing.frame_window is rejected before it is queued.
// The gains, the lockstep gains gate and the loop: hil::rig::ControllerShell.

#include <optional>

#include "hil/control/force_loop.h"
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
        shell_(rt),
        cascade_(rt.scenario().controller.uses_cascade()),
        state_r_(rt.reader<Topic::plant_state>()),
        demand_w_(rt.writer<Topic::force_demand>()),
        state_(shell_.frame_window()) {
    if (cascade_) {
      force_.emplace(rt.scenario().controller.control.force);
      force_->reset();
    }
    shell_.waiter().add(state_r_);
    rt_.on_report([this] { report(); });
  }

  int run() {
    return shell_.run([this] { take_inputs(); },
                      [this]() -> std::optional<std::uint64_t> {
                        if (!hil::rig::aligned(shell_.join(), state_)) return std::nullopt;
                        return state_.seq();
                      },
                      [this] { step(); });
  }

 private:
  void take_inputs() noexcept {
    while (state_r_.take(state_idl_)) {
      tr::from_idl(state_idl_, state_in_);
      shell_.offer(state_, state_in_, reject_, "plant_state");
    }
  }

  void step() noexcept {
    const std::int64_t t0 = hil::rig::monotonic_ns();
    const hil::PlantState& s = state_.front();
    const std::uint64_t k = s.stamp.frame_seq;
    hil::ForceDemand demand;
    demand.stamp = s.stamp;
    if (cascade_) demand = force_->update(s, shell_.gains_for(k));
    shell_.note_rejection(reject_, hil::rig::check_state(s), k, s.reject_mask);
    tr::to_idl(demand, demand_idl_);
    shell_.publish(demand_w_, demand_idl_, k, s.stamp, t0, delay_);
    state_.pop();
  }

  void report() { hil::rig::warn_new_rejections(reject_, "force demand"); }

  ServiceRuntime& rt_;
  const hil::rig::InjectedDelay& delay_;
  hil::rig::ControllerShell shell_;
  bool cascade_;
  std::optional<hil::control::ForceLoop> force_;
  tr::Reader<hil_idl::PlantState>& state_r_;
  tr::Writer<hil_idl::ForceDemand>& demand_w_;
  hil::rig::InputQueue<hil::PlantState> state_;
  hil::PlantState state_in_;
  hil_idl::PlantState state_idl_;
  hil_idl::ForceDemand demand_idl_;
  hil::rig::RejectLog reject_{"plant_state"};
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::force_controller,
                    "hil-force-controller: plant state + gains -> force demand (dynamic sliding-mode force loop)");
  hil::rig::InjectedDelay delay;
  delay.add_options(rt.cli());
  return rt.main(argc, argv, [&](ServiceRuntime& r) { return ForceService(r, delay).run(); });
}
