// hil-plant: the road, the quarter car, the servo valve and the actuator
// (hil::sim::PlantStep: the QuarterCarPlant, road and SensorModel `hil sim`
// composes). Publishes hil/plant_truth, hil/road_sample and hil/sensor_frame
// for every step and applies hil/valve_command.
//
// lockstep  step k: sample + publish truth_k, road_k, frame_k; wait (at most
//           timing.command_timeout_s) for the command stamped k, dropping
//           older ones; a timeout is a miss; advance. Same numbers as hil sim.
// realtime  tick k on an absolute CLOCK_MONOTONIC schedule: the newest
//           command (it should answer frame k-1; older = missed, zero-order
//           hold), advance, publish frame k.
// Every command enters through hil::rig::CommandIntake: a non-finite or
// out-of-stroke command, one for a frame beyond timing.frame_window of the
// expected one, or one of a second writer is rejected (counted per reason on
// Health, logged once per status period) and never applied.
// A non-finite plant state after a step (the integration diverged) ends the
// run at once: logged as an error naming the step, time and state
// component, RigStatus STOPPED with that detail, a shutdown "plant
// diverged" to every process, exit code 1 (like hil sim).
// Either: safe_state.max_missed_commands consecutive misses -> safe state
// (valve at safe_i_sv_m for hold_s, then passive), left after
// safe_state.resume_after fresh commands. After sim.step_count() steps a
// RigCommand shutdown "finished" ends every process.
#include <time.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <string>

#include "hil/rig/rig.h"
#include "hil/sim/plant_step.h"
#include "hil/transport/convert.h"

namespace {

using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

void sleep_until(std::int64_t t_ns) noexcept {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

class PlantService {
 public:
  explicit PlantService(ServiceRuntime& rt)
      : rt_(rt),
        plant_(rt.scenario(), rt.rig().safe_state),
        frame_w_(rt.writer<Topic::sensor_frame>()),
        truth_w_(rt.writer<Topic::plant_truth>()),
        road_w_(rt.writer<Topic::road_sample>()),
        cmd_r_(rt.reader<Topic::valve_command>()),
        intake_(rt.scenario().plant.actuator.spool_stroke_m, static_cast<std::uint64_t>(rt.rig().timing.frame_window)) {
    rt_.on_report([this] { report(); });
  }

  int run() {
    rt_.announce_ready();
    if (!rt_.wait_for_peers_ready()) return rt_.running() ? 3 : 0;
    rt_.enter_realtime();
    rt_.set_state(hil_idl::PROCESS_RUNNING, "stepping");
    spdlog::info("every peer ready: {} {} steps at {} Hz", hil::rig::to_string(rt_.rig().mode), plant_.step_count(),
                 rt_.scenario().sim.rate_hz);
    const bool done = rt_.rig().mode == hil::rig::TimingMode::lockstep ? lockstep() : realtime();
    if (diverged_at_ > 0) {
      const Eigen::Index bad = plant_.non_finite_component();
      const std::string why = fmt::format("plant state diverged at step {} (t = {} s): {} = {}", diverged_at_,
                                          static_cast<double>(diverged_at_) * plant_.period_s(),
                                          hil::model::plant_state_name(bad), plant_.stepping_plant().state()[bad]);
      spdlog::error("{}; stopping the rig", why);
      rt_.set_state(hil_idl::PROCESS_STOPPED, why.c_str());
      rt_.broadcast_shutdown("plant diverged");
      return 1;
    }
    if (done) {
      spdlog::info("finished {} steps: {} commands missed, {} late, safe state entered {} times", plant_.step_count(),
                   plant_.safe().missed_total(), late_, plant_.safe().safe_entries());
      rt_.set_state(hil_idl::PROCESS_STOPPED, "finished");
      rt_.broadcast_shutdown("finished");
    }
    return 0;
  }

 private:
  /// Samples step k and publishes frame, truth and road (in that order: the
  /// frame starts the loop, the other two only feed observers, so they are
  /// written while ingest works on the frame).
  void publish(std::uint64_t k, std::int64_t stamp_ns) noexcept {
    plant_.sample(k, stamp_ns, truth_, road_, frame_);
    tr::to_idl(frame_, frame_idl_);
    frame_w_.write(frame_idl_);
    tr::to_idl(truth_, truth_idl_);
    tr::to_idl(road_, road_idl_);
    truth_w_.write(truth_idl_);
    road_w_.write(road_idl_);
  }

  /// Ends step k: the safe-state decision, the plant's advance, the stats.
  void finish_step(std::uint64_t k, bool fresh, std::int64_t t0_ns) noexcept {
    const hil::sim::SafeMode before = plant_.mode();
    plant_.advance(fresh, intake_.latest().i_sv_m, intake_.latest().bypass_cmd);
    if (plant_.non_finite_component() >= 0) [[unlikely]] diverged_at_ = k + 1;  // the loops stop here
    auto& st = rt_.stats();
    ++st.cycles;
    st.last = truth_.stamp;
    if (!fresh) ++st.missed;
    st.held_cycles = plant_.safe().held_cycles();
    st.compute.record(hil::rig::monotonic_ns() - t0_ns);
    if (plant_.mode() != before) {
      switch (plant_.mode()) {
        case hil::sim::SafeMode::hold:
          intake_.release_owner();  // the owner went quiet: a restarted valve controller may take over
          rt_.set_state(hil_idl::PROCESS_SAFE_STATE, "safe state: no fresh valve command; valve at safe_i_sv_m");
          break;
        case hil::sim::SafeMode::passive:
          rt_.set_state(hil_idl::PROCESS_SAFE_STATE, "safe state: actuator disabled (passive)");
          break;
        case hil::sim::SafeMode::normal:
          rt_.set_state(hil_idl::PROCESS_RUNNING, "fresh commands again: safe state left");
          break;
      }
    }
  }

  /// Takes every command that arrived, each through the intake (rejected
  /// ones counted, never applied); the newest accepted is intake_.latest().
  /// @return true if an accepted command for frame `expect` is among them
  bool take_commands(std::uint64_t expect) noexcept {
    bool fresh = false;
    while (cmd_r_.take(cmd_idl_, cmd_meta_)) {
      tr::from_idl(cmd_idl_, cmd_);
      const hil::rig::InputFault fault = intake_.offer(cmd_, cmd_meta_.writer_guid, expect);
      if (fault != hil::rig::InputFault::none) {
        rt_.stats().reject(fault);
        continue;
      }
      if (cmd_.stamp.frame_seq == expect) {
        fresh = true;
      } else {
        ++late_;
        ++rt_.stats().stale_inputs;
      }
    }
    return fresh;
  }

  bool lockstep() {
    const double dt = plant_.period_s();
    const auto timeout_ns = static_cast<std::int64_t>(rt_.rig().timing.command_timeout_s * 1e9);
    for (std::uint64_t k = 0; k < plant_.step_count(); ++k) {
      if (!rt_.running()) return false;
      const std::int64_t t0 = hil::rig::monotonic_ns();
      const double t = static_cast<double>(k) * dt;
      publish(k, static_cast<std::int64_t>(std::llround(t * 1e9)));
      std::int64_t compute = hil::rig::monotonic_ns() - t0;
      // The command answering frame k; older ones are late and dropped.
      bool fresh = false;
      const std::int64_t deadline = hil::rig::monotonic_ns() + timeout_ns;
      while (!fresh && rt_.running()) {
        const std::int64_t left = deadline - hil::rig::monotonic_ns();
        if (left <= 0) break;
        if (cmd_r_.wait(std::chrono::nanoseconds(std::min<std::int64_t>(left, 100'000'000)))) {
          fresh = take_commands(k);
        } else {
          rt_.housekeeping();
        }
      }
      finish_step(k, fresh, hil::rig::monotonic_ns() - compute);
      if (diverged_at_ > 0) return false;
      rt_.housekeeping();
    }
    return rt_.running();
  }

  bool realtime() {
    const auto period_ns = static_cast<std::int64_t>(std::llround(plant_.period_s() * 1e9));
    const std::uint64_t n = plant_.step_count();
    const std::int64_t start = hil::rig::monotonic_ns() + 20'000'000;  // 20 ms to settle
    sleep_until(start);
    publish(0, hil::rig::realtime_ns());
    for (std::uint64_t k = 1; k <= n; ++k) {
      if (!rt_.running()) return false;
      const std::int64_t tick = start + static_cast<std::int64_t>(k) * period_ns;
      sleep_until(tick);
      const std::int64_t t0 = hil::rig::monotonic_ns();
      if (t0 - tick > period_ns) ++rt_.stats().skipped_frames;  // this tick started a period late
      // Fresh: the command answering the previous frame arrived (now or earlier).
      take_commands(k - 1);
      const bool fresh = intake_.have() && intake_.latest().stamp.frame_seq == k - 1;
      finish_step(k - 1, fresh, t0);
      if (diverged_at_ > 0) return false;
      if (k < n) publish(k, hil::rig::realtime_ns());
      rt_.housekeeping();
    }
    return rt_.running();
  }

  void report() {
    hil::rig::warn_new_rejections(intake_.rejections(), "the last accepted valve command");
    const auto& s = plant_.safe();
    const std::uint64_t missed = s.missed_total();
    if (missed != reported_missed_) {
      spdlog::warn("{} valve commands missed since the last report ({} in total, {} late; mode {}, {} consecutive)",
                   missed - reported_missed_, missed, late_, hil::sim::to_string(s.mode()), s.consecutive_misses());
      reported_missed_ = missed;
    }
  }

  ServiceRuntime& rt_;
  hil::sim::PlantStep plant_;
  tr::Writer<hil_idl::SensorFrame>& frame_w_;
  tr::Writer<hil_idl::PlantTruth>& truth_w_;
  tr::Writer<hil_idl::RoadSample>& road_w_;
  tr::Reader<hil_idl::ValveCommand>& cmd_r_;
  hil::PlantTruth truth_;
  hil::RoadSample road_;
  hil::SensorFrame frame_;
  hil_idl::PlantTruth truth_idl_;
  hil_idl::RoadSample road_idl_;
  hil_idl::SensorFrame frame_idl_;
  hil_idl::ValveCommand cmd_idl_;
  tr::SampleMeta cmd_meta_;
  hil::ValveCommand cmd_;
  hil::rig::CommandIntake intake_;
  std::uint64_t late_ = 0;
  std::uint64_t diverged_at_ = 0;  ///< the step whose state is not finite (0: none)
  std::uint64_t reported_missed_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::plant,
                    "hil-plant: road + quarter car + servo valve + actuator; publishes sensor frames, road and "
                    "truth, applies valve commands (lockstep or real-time, with a safe state)");
  return rt.main(argc, argv, [](ServiceRuntime& r) { return PlantService(r).run(); });
}
