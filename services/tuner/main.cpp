// hil-tuner: the gain tuner of the rig.
//   type1 / type2  hil::fuzzy::TunerStage (the object hil sim runs): per frame k,
//                  once hil/plant_state k, hil/force_demand k and
//                  hil/valve_command k are in, it publishes hil/gains stamped
//                  k; the controllers use it from step k+1 on.
//   fixed          publishes the scenario's controller.gains once
//                  (TRANSIENT_LOCAL: a late joiner gets it too).
//   passive / open_loop  no gains in play: publishes nothing.
// In every mode it stays up until the rig shuts down. The frame join, the
// frame window (a sample of a frame far ahead is rejected, counted per
// reason on Health and logged, and cannot make the genuine ones stale), the
// loop and its report: hil::rig::ControllerShell, as for the controllers,
// without a gains input (the tuner makes them).
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>

#include "hil/rig/rig.h"
#include "hil/sim/tuner_loading.h"
#include "hil/transport/convert.h"

namespace {

using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

class TunerService {
 public:
  TunerService(ServiceRuntime& rt, const hil::rig::InjectedDelay& delay)
      : rt_(rt),
        delay_(delay),
        shell_(rt, hil::rig::GainsInput::none),
        gains_w_(rt.writer<Topic::gains>()),
        state_(shell_.frame_window()),
        demand_(shell_.frame_window()),
        command_(shell_.frame_window()) {
    const auto& c = rt.scenario().controller;
    if (c.uses_tuner()) {
      tuner_ = std::make_unique<hil::fuzzy::TunerStage>(hil::sim::make_tuner_stage(c.tuner, c.mode));
      tuner_->reset();
      state_r_ = &rt.reader<Topic::plant_state>();
      demand_r_ = &rt.reader<Topic::force_demand>();
      command_r_ = &rt.reader<Topic::valve_command>();
      shell_.waiter().add(*state_r_);
      shell_.waiter().add(*demand_r_);
      shell_.waiter().add(*command_r_);
    }
    rt_.on_report([this] { report(); });
  }

  int run() {
    return shell_.run([this] { take_inputs(); },
                      [this]() -> std::optional<std::uint64_t> {
                        if (!tuner_ || !hil::rig::aligned(shell_.join(), state_, demand_, command_)) {
                          return std::nullopt;
                        }
                        return state_.seq();
                      },
                      [this] { step(); }, [this] { publish_fixed_gains(); });
  }

 private:
  void publish_fixed_gains() {
    const auto& c = rt_.scenario().controller;
    if (c.mode == hil::config::ControllerMode::fixed) {
      hil::Gains g = c.gains;
      g.gains_seq = 0;
      g.stamp = {};
      tr::to_idl(g, gains_idl_);
      gains_w_.write(gains_idl_);
      spdlog::info("fixed gains published: lambda = ({}, {}, {}, {}, {})", g.lambda1, g.lambda2, g.lambda3,
                   g.lambda4, g.lambda5);
    } else if (!tuner_) {
      spdlog::info("controller mode {}: no gains in play", hil::config::to_string(c.mode));
    }
  }

  void take_inputs() noexcept {
    if (!tuner_) return;
    while (state_r_->take(state_idl_)) {
      tr::from_idl(state_idl_, state_in_);
      shell_.offer(state_, state_in_, reject_, "plant_state");
    }
    while (demand_r_->take(demand_idl_)) {
      tr::from_idl(demand_idl_, demand_in_);
      shell_.offer(demand_, demand_in_, reject_, "force_demand");
    }
    while (command_r_->take(command_idl_)) {
      tr::from_idl(command_idl_, command_in_);
      shell_.offer(command_, command_in_, reject_, "valve_command");
    }
  }

  void step() noexcept {
    const std::int64_t t0 = hil::rig::monotonic_ns();
    const hil::PlantState& s = state_.front();
    const std::uint64_t k = s.stamp.frame_seq;
    const hil::Gains g = tuner_->update(s, demand_.front(), command_.front());
    // Counted per reason, not as a held cycle: the tuner still steps on an
    // invalid state (TunerStage holds its gains on non-finite input itself).
    rt_.stats().reject(hil::rig::check_state(s));
    tr::to_idl(g, gains_idl_);
    shell_.publish(gains_w_, gains_idl_, k, s.stamp, t0, delay_);
    hil::rig::pop_fronts(state_, demand_, command_);
  }

  void report() {
    hil::rig::warn_new_rejections(reject_, "nothing");
    if (tuner_ && tuner_->tuner().rejected_count() != reported_rejects_) {
      reported_rejects_ = tuner_->tuner().rejected_count();
      spdlog::warn("tuner held its gains on {} non-finite input/output(s) in total", reported_rejects_);
    }
  }

  ServiceRuntime& rt_;
  const hil::rig::InjectedDelay& delay_;
  hil::rig::ControllerShell shell_;
  tr::Writer<hil_idl::Gains>& gains_w_;
  std::unique_ptr<hil::fuzzy::TunerStage> tuner_;
  tr::Reader<hil_idl::PlantState>* state_r_ = nullptr;
  tr::Reader<hil_idl::ForceDemand>* demand_r_ = nullptr;
  tr::Reader<hil_idl::ValveCommand>* command_r_ = nullptr;
  hil::rig::InputQueue<hil::PlantState> state_;
  hil::rig::InputQueue<hil::ForceDemand> demand_;
  hil::rig::InputQueue<hil::ValveCommand> command_;
  hil::PlantState state_in_;
  hil::ForceDemand demand_in_;
  hil::ValveCommand command_in_;
  hil_idl::PlantState state_idl_;
  hil_idl::ForceDemand demand_idl_;
  hil_idl::ValveCommand command_idl_;
  hil_idl::Gains gains_idl_;
  hil::rig::RejectLog reject_{"plant_state"};
  std::uint64_t reported_rejects_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::tuner,
                    "hil-tuner: plant state + force demand + valve command -> gains (type-2 / type-1 fuzzy "
                    "tuner), or the fixed gains once");
  hil::rig::InjectedDelay delay;
  delay.add_options(rt.cli());
  return rt.main(argc, argv, [&](ServiceRuntime& r) { return TunerService(r, delay).run(); });
}
