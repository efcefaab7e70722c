// hil-tuner: the gain tuner of the rig.
//   type1 / type2  hil::fuzzy::TunerStage (the object hil sim runs): per frame k,
//                  once hil/plant_state k, hil/force_demand k and
//                  hil/valve_command k are in, it publishes hil/gains stamped
//                  k; the controllers use it from step k+1 on.
//   fixed          publishes the scenario's controller.gains once
//                  (TRANSIENT_LOCAL: a late joiner gets it too).
//   passive / open_loop  no gains in play: publishes nothing.
// In every mode it stays up until the rig shuts down. Its inputs pass the
// frame window (timing.frame_window, hil::rig::offer_input) as the
// controllers' do: a sample of a frame far ahead is rejected, counted per
// reason on Health and logged, and cannot make the genuine ones stale.
#include <spdlog/spdlog.h>

#include <memory>

#include "hil/rig/rig.h"
#include "hil/sim/tuner_loading.h"
#include "hil/transport/convert.h"

namespace {

using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

class TunerService {
 public:
  explicit TunerService(ServiceRuntime& rt)
      : rt_(rt),
        gains_w_(rt.writer<Topic::gains>()),
        state_(static_cast<std::uint64_t>(rt.rig().timing.frame_window)),
        demand_(static_cast<std::uint64_t>(rt.rig().timing.frame_window)),
        command_(static_cast<std::uint64_t>(rt.rig().timing.frame_window)) {
    const auto& c = rt.scenario().controller;
    if (c.uses_tuner()) {
      tuner_ = std::make_unique<hil::fuzzy::TunerStage>(hil::sim::make_tuner_stage(c.tuner, c.mode));
      tuner_->reset();
      state_r_ = &rt.reader<Topic::plant_state>();
      demand_r_ = &rt.reader<Topic::force_demand>();
      command_r_ = &rt.reader<Topic::valve_command>();
      waiter_.add(*state_r_);
      waiter_.add(*demand_r_);
      waiter_.add(*command_r_);
    }
    rt_.watch_commands(waiter_);
    rt_.on_report([this] { report(); });
  }

  int run() {
    rt_.announce_ready();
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
    rt_.enter_realtime();
    while (rt_.running()) {
      if (tuner_) {
        take_inputs();
        if (hil::rig::aligned(join_, state_, demand_, command_)) {
          step();
          rt_.housekeeping();
          continue;
        }
      }
      waiter_.wait(std::chrono::milliseconds(100));
      rt_.housekeeping();
    }
    return 0;
  }

 private:
  void take_inputs() noexcept {
    while (state_r_->take(state_idl_)) {
      tr::from_idl(state_idl_, state_in_);
      hil::rig::offer_input(state_, state_in_, cursor_, join_, reject_, "plant_state", rt_.stats());
    }
    while (demand_r_->take(demand_idl_)) {
      tr::from_idl(demand_idl_, demand_in_);
      hil::rig::offer_input(demand_, demand_in_, cursor_, join_, reject_, "force_demand", rt_.stats());
    }
    while (command_r_->take(command_idl_)) {
      tr::from_idl(command_idl_, command_in_);
      hil::rig::offer_input(command_, command_in_, cursor_, join_, reject_, "valve_command", rt_.stats());
    }
    auto& st = rt_.stats();
    st.stale_inputs = join_.stale;
    st.skipped_frames = join_.skipped;
  }

  void step() noexcept {
    const std::int64_t t0 = hil::rig::monotonic_ns();
    const hil::Gains g = tuner_->update(state_.front(), demand_.front(), command_.front());
    tr::to_idl(g, gains_idl_);
    gains_w_.write(gains_idl_);
    auto& st = rt_.stats();
    st.reject(hil::rig::check_state(state_.front()));
    ++st.cycles;
    st.last = state_.front().stamp;
    st.compute.record(hil::rig::monotonic_ns() - t0);
    cursor_.done(state_.seq());
    hil::rig::pop_fronts(state_, demand_, command_);
  }

  void report() {
    hil::rig::warn_new_rejections(reject_, "nothing");
    if (tuner_ && tuner_->tuner().rejected_count() != reported_rejects_) {
      reported_rejects_ = tuner_->tuner().rejected_count();
      spdlog::warn("tuner held its gains on {} non-finite input/output(s) in total", reported_rejects_);
    }
    if (join_.stale != reported_stale_ || join_.skipped != reported_skipped_) {
      spdlog::warn("inputs: {} stale (older than expected, dropped), {} frames skipped (totals)", join_.stale,
                   join_.skipped);
      reported_stale_ = join_.stale;
      reported_skipped_ = join_.skipped;
    }
  }

  ServiceRuntime& rt_;
  tr::Writer<hil_idl::Gains>& gains_w_;
  std::unique_ptr<hil::fuzzy::TunerStage> tuner_;
  tr::Reader<hil_idl::PlantState>* state_r_ = nullptr;
  tr::Reader<hil_idl::ForceDemand>* demand_r_ = nullptr;
  tr::Reader<hil_idl::ValveCommand>* command_r_ = nullptr;
  tr::Waiter waiter_;
  hil::rig::FrameCursor cursor_;
  hil::rig::JoinCounters join_;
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
  std::uint64_t reported_stale_ = 0;
  std::uint64_t reported_skipped_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::tuner,
                    "hil-tuner: plant state + force demand + valve command -> gains (type-2 / type-1 fuzzy "
                    "tuner), or the fixed gains once");
  return rt.main(argc, argv, [](ServiceRuntime& r) { return TunerService(r).run(); });
}
