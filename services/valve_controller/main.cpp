// hil-valve-controller: step 2 of the cascade (hil::control::ValveLaw from
// make_valve_law, with a GainGuard: the objects hil sim's ControlStack
// runs). Per frame k it waits for hil/plant_state k AND hil/force_demand k,
// then publishes hil/valve_command k using the gains in force (the same
// rule as the force controller). passive: a zero command; open_loop: the
// scenario's i_sv(t) table at the state's time.
//
// Rejected input (PlantState invalid or non-finite, a non-finite demand):
// the valve law holds its command; counted and logged once per status period.
// The gains, the lockstep gains gate and the loop: hil::rig::ControllerShell.

#include <memory>
#include <optional>

#include "hil/control/valve_loop.h"
#include "hil/rig/rig.h"
#include "hil/control/open_loop_table.h"
#include "hil/transport/convert.h"

namespace {

using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

class ValveService {
 public:
  ValveService(ServiceRuntime& rt, const hil::rig::InjectedDelay& delay)
      : rt_(rt),
        delay_(delay),
        shell_(rt),
        mode_(rt.scenario().controller.mode),
        state_r_(rt.reader<Topic::plant_state>()),
        demand_r_(rt.reader<Topic::force_demand>()),
        command_w_(rt.writer<Topic::valve_command>()),
        state_(shell_.frame_window()),
        demand_(shell_.frame_window()) {
    const auto& c = rt.scenario().controller;
    if (c.uses_cascade()) {
      valve_ = hil::control::make_valve_law(c.control.valve);
      valve_->reset();
    }
    if (mode_ == hil::config::ControllerMode::open_loop) open_loop_.emplace(c.open_loop.file);
    shell_.waiter().add(state_r_);
    shell_.waiter().add(demand_r_);
    rt_.on_report([this] { report(); });
  }

  int run() {
    return shell_.run([this] { take_inputs(); },
                      [this]() -> std::optional<std::uint64_t> {
                        if (!hil::rig::aligned(shell_.join(), state_, demand_)) return std::nullopt;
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
    while (demand_r_.take(demand_idl_)) {
      tr::from_idl(demand_idl_, demand_in_);
      shell_.offer(demand_, demand_in_, reject_, "force_demand");
    }
  }

  void step() noexcept {
    const std::int64_t t0 = hil::rig::monotonic_ns();
    const hil::PlantState& s = state_.front();
    const hil::ForceDemand& d = demand_.front();
    const std::uint64_t k = s.stamp.frame_seq;
    hil::ValveCommand cmd;
    cmd.stamp = s.stamp;
    if (valve_) {
      cmd = valve_->update(s, d, shell_.gains_for(k));
    } else if (open_loop_) {
      cmd.i_sv_m = open_loop_->i_sv_m(s.t_s);
    }
    hil::rig::InputFault fault = hil::rig::check_state(s);
    const char* input = "plant_state";
    if (fault == hil::rig::InputFault::none) {
      fault = hil::rig::check_demand(d);
      input = "force_demand";
    }
    if (fault != hil::rig::InputFault::none) reject_.input = input;  // the last rejection's input, for the report
    shell_.note_rejection(reject_, fault, k, s.reject_mask);
    tr::to_idl(cmd, command_idl_);
    shell_.publish(command_w_, command_idl_, k, s.stamp, t0, delay_);
    hil::rig::pop_fronts(state_, demand_);
  }

  void report() { hil::rig::warn_new_rejections(reject_, "valve command"); }

  ServiceRuntime& rt_;
  const hil::rig::InjectedDelay& delay_;
  hil::rig::ControllerShell shell_;
  hil::config::ControllerMode mode_;
  std::unique_ptr<hil::control::ValveLaw> valve_;
  std::optional<hil::control::OpenLoopTable> open_loop_;
  tr::Reader<hil_idl::PlantState>& state_r_;
  tr::Reader<hil_idl::ForceDemand>& demand_r_;
  tr::Writer<hil_idl::ValveCommand>& command_w_;
  hil::rig::InputQueue<hil::PlantState> state_;
  hil::rig::InputQueue<hil::ForceDemand> demand_;
  hil::PlantState state_in_;
  hil::ForceDemand demand_in_;
  hil_idl::PlantState state_idl_;
  hil_idl::ForceDemand demand_idl_;
  hil_idl::ValveCommand command_idl_;
  hil::rig::RejectLog reject_{"plant_state"};
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::valve_controller,
                    "hil-valve-controller: plant state + force demand + gains -> valve command (dynamic "
                    "sliding-mode valve loop)");
  hil::rig::InjectedDelay delay;
  delay.add_options(rt.cli());
  return rt.main(argc, argv, [&](ServiceRuntime& r) { return ValveService(r, delay).run(); });
}
