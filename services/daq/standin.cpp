// hil-daq-standin: a stand-in for the rig's data-acquisition unit. It runs
// the simulated plant (hil::sim::PlantStep: the road, QuarterCarPlant and
// SensorModel of `hil sim` and hil-plant, with the same safe state) behind
// the DAQ's UDP protocol (deploy/daq-protocol.md) instead of DDS, so the
// rig can be run exactly as it would be with real hardware: hil-bridge maps
// the protocol onto the rig's topics.
//
//   hil-daq-standin --rig deploy/rigs/bridge_daq.yaml --listen 127.0.0.1:6600 --host 127.0.0.1:6601
//
// lockstep  step k: send truth_k (+ road) and frame_k; wait (at most
//           timing.command_timeout_s) for the command answering frame k,
//           dropping older ones; a timeout is a miss; advance.
// realtime  tick k on an absolute CLOCK_MONOTONIC schedule: the newest
//           command (it should answer frame k-1; else a miss, zero-order
//           hold), advance, send frame k stamped with CLOCK_REALTIME.
// The same rules as hil-plant, so a lockstep bridge + DAQ rig gives the
// numbers of the plain rig (and of hil sim) bit for bit.
//
// Start: sends STATUS ready every 100 ms until CONTROL start arrives. End:
// STATUS finished every 100 ms until CONTROL stop arrives (at most 2 s).
// SIGINT / SIGTERM / CONTROL stop end it early (STATUS stopped). It is not
// a DDS participant (hardware is not): it reads the rig file only for the
// scenario, the timing mode, the command timeout, the safe state and the
// real-time settings.
#include <time.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <iostream>

#include "hil/app/app.h"
#include "hil/daq/protocol.h"
#include "hil/daq/udp.h"
#include "hil/rig/realtime.h"
#include "hil/rig/rig_config.h"
#include "hil/sim/plant_step.h"
#include "hil/rig/command_intake.h"
#include "hil/rig/stats.h"

namespace {

using hil::daq::Datagram;
using hil::rig::monotonic_ns;

void sleep_until(std::int64_t t_ns) noexcept {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (hil::app::stop_requested()) return;
  }
}

class Standin {
 public:
  Standin(const hil::rig::RigConfig& rig, hil::daq::UdpSocket& sock, bool send_truth, bool lockstep)
      : rig_(rig),
        sock_(sock),
        send_truth_(send_truth),
        lockstep_(lockstep),
        plant_(rig.scenario, rig.safe_state),
        intake_(rig.scenario.plant.actuator.spool_stroke_m, static_cast<std::uint64_t>(rig.timing.frame_window)) {}

  int run() {
    if (!wait_for_start()) {
      send_status(hil::daq::DaqState::stopped);
      return 0;
    }
    spdlog::info("start: {} {} steps at {} Hz", lockstep_ ? "lockstep" : "realtime", plant_.step_count(),
                 rig_.scenario.sim.rate_hz);
    state_ = hil::daq::DaqState::running;
    send_status(state_);
    const bool done = lockstep_ ? lockstep() : realtime();
    const auto& s = plant_.safe();
    spdlog::info(
        "{} {} steps: {} commands missed, {} late, {} rejected, {} bad datagrams, {} from another address, safe "
        "state entered {} times",
        done ? "finished" : "stopped after", steps_, s.missed_total(), late_, rejected_, bad_,
        sock_.foreign_datagrams(), s.safe_entries());
    if (rejected_ > 0) hil::rig::warn_new_rejections(intake_.rejections(), "the last accepted valve command");
    if (!done) {
      send_status(hil::daq::DaqState::stopped);
      return 0;
    }
    state_ = hil::daq::DaqState::finished;
    // Until the host acknowledges (CONTROL stop), at most 2 s.
    const std::int64_t until = monotonic_ns() + 2'000'000'000;
    while (!stop_ && !hil::app::stop_requested() && monotonic_ns() < until) {
      send_status(state_);
      receive_for(100'000'000, nullptr);
    }
    return 0;
  }

 private:
  /// Handles one datagram. @return true if it is the command answering `expect`
  bool handle(std::span<const std::uint8_t> bytes, std::uint64_t expect) noexcept {
    hil::daq::Header h;
    const auto err = hil::daq::decode_header(bytes, h);
    if (err != hil::daq::DecodeError::none) {
      ++bad_;
      last_error_ = err;
      return false;
    }
    switch (h.type) {
      case hil::daq::MessageType::valve_command: {
        if (state_ != hil::daq::DaqState::running) return false;  // no frame sent yet: nothing to answer
        // The same check as the plant's (command_intake.h): finite, in range,
        // within the frame window; only the link's peer reaches here (udp.h).
        const auto body = hil::daq::decode_valve_command(bytes);
        hil::ValveCommand c;
        c.stamp = {h.frame_seq, h.stamp_ns};
        c.i_sv_m = body.i_sv_m;
        c.bypass_cmd = body.bypass_cmd;
        if (intake_.offer(c, kLinkPeer, expect) != hil::rig::InputFault::none) {
          ++rejected_;
          return false;
        }
        if (h.frame_seq == expect) return true;
        ++late_;
        return false;
      }
      case hil::daq::MessageType::control:
        if (hil::daq::decode_control(bytes) == hil::daq::ControlOp::stop) stop_ = true;
        if (hil::daq::decode_control(bytes) == hil::daq::ControlOp::start) start_ = true;
        return false;
      default:
        ++bad_;  // a DAQ receives commands and control only
        return false;
    }
  }

  /// Receives for up to `timeout_ns`; returns early when the command
  /// answering `*expect` arrived (true) or on stop.
  bool receive_for(std::int64_t timeout_ns, const std::uint64_t* expect) noexcept {
    const std::int64_t deadline = monotonic_ns() + timeout_ns;
    bool fresh = false;
    for (;;) {
      const std::int64_t left = deadline - monotonic_ns();
      if (left <= 0 || stop_ || hil::app::stop_requested()) break;
      const auto n = sock_.receive(buf_, std::chrono::nanoseconds(std::min<std::int64_t>(left, 50'000'000)));
      if (n < 0) {
        if (n != -3) ++bad_;  // -3: another address's datagram, counted by the socket
        continue;
      }
      if (n == 0) continue;
      if (handle(std::span<const std::uint8_t>(buf_.data(), static_cast<std::size_t>(n)), expect ? *expect : ~0ULL)) {
        fresh = true;
        break;
      }
      if (expect == nullptr && (start_ || stop_)) break;
    }
    return fresh;
  }

  /// Takes every queued datagram. @return true if the command answering `expect` was among them
  bool drain(std::uint64_t expect) noexcept {
    bool fresh = false;
    for (;;) {
      const auto n = sock_.try_receive(buf_);
      if (n == 0) break;
      if (n < 0) {
        if (n != -3) ++bad_;  // -3: another address's datagram, counted by the socket
        continue;
      }
      if (handle(std::span<const std::uint8_t>(buf_.data(), static_cast<std::size_t>(n)), expect)) fresh = true;
    }
    return fresh;
  }

  bool wait_for_start() {
    spdlog::info("waiting for the host (CONTROL start) on {}, reporting to {}", sock_.local().text, sock_.peer().text);
    while (!start_ && !stop_ && !hil::app::stop_requested()) {
      send_status(hil::daq::DaqState::ready);
      receive_for(100'000'000, nullptr);
    }
    return start_ && !stop_ && !hil::app::stop_requested();
  }

  void send_status(hil::daq::DaqState state) noexcept {
    hil::daq::StatusBody s;
    s.state = state;
    s.mode = lockstep_ ? 0 : 1;
    s.steps = steps_;
    s.step_count = plant_.step_count();
    s.missed_commands = plant_.safe().missed_total();
    s.safe_entries = plant_.safe().safe_entries();
    sock_.send(std::span<const std::uint8_t>(out_.data(), hil::daq::encode_status(s, out_)));
    last_status_ns_ = monotonic_ns();
  }

  /// Samples step k and sends truth (+ road) and the frame (in that order, as hil-plant publishes).
  void publish(std::uint64_t k, std::int64_t stamp_ns) noexcept {
    plant_.sample(k, stamp_ns, truth_, road_, frame_);
    if (send_truth_) sock_.send(std::span<const std::uint8_t>(out_.data(), hil::daq::encode_plant_truth(truth_, road_, out_)));
    sock_.send(std::span<const std::uint8_t>(out_.data(), hil::daq::encode_sensor_frame(frame_, out_)));
  }

  void finish_step(bool fresh) noexcept {
    const hil::sim::SafeMode before = plant_.mode();
    plant_.advance(fresh, intake_.latest().i_sv_m, intake_.latest().bypass_cmd);
    ++steps_;
    const hil::sim::SafeMode after = plant_.mode();
    if (after != before) {
      state_ = after == hil::sim::SafeMode::normal ? hil::daq::DaqState::running : hil::daq::DaqState::safe_state;
      send_status(state_);
    } else if (monotonic_ns() - last_status_ns_ > 500'000'000) {
      send_status(state_);
    }
  }

  bool lockstep() {
    const double dt = plant_.period_s();
    const auto timeout_ns = static_cast<std::int64_t>(rig_.timing.command_timeout_s * 1e9);
    for (std::uint64_t k = 0; k < plant_.step_count(); ++k) {
      if (stop_ || hil::app::stop_requested()) return false;
      const double t = static_cast<double>(k) * dt;
      publish(k, static_cast<std::int64_t>(std::llround(t * 1e9)));
      const bool fresh = receive_for(timeout_ns, &k);
      finish_step(fresh);
    }
    return !stop_ && !hil::app::stop_requested();
  }

  bool realtime() {
    const auto period_ns = static_cast<std::int64_t>(std::llround(plant_.period_s() * 1e9));
    const std::uint64_t n = plant_.step_count();
    const std::int64_t start = monotonic_ns() + 20'000'000;  // 20 ms to settle
    sleep_until(start);
    publish(0, hil::rig::realtime_ns());
    for (std::uint64_t k = 1; k <= n; ++k) {
      if (stop_ || hil::app::stop_requested()) return false;
      sleep_until(start + static_cast<std::int64_t>(k) * period_ns);
      drain(k - 1);
      const bool fresh = intake_.have() && intake_.latest().stamp.frame_seq == k - 1;
      finish_step(fresh);
      if (k < n) publish(k, hil::rig::realtime_ns());
    }
    return !stop_ && !hil::app::stop_requested();
  }

  const hil::rig::RigConfig& rig_;
  hil::daq::UdpSocket& sock_;
  bool send_truth_;
  bool lockstep_;
  hil::sim::PlantStep plant_;
  hil::PlantTruth truth_;
  hil::RoadSample road_;
  hil::SensorFrame frame_;
  Datagram buf_{};
  Datagram out_{};
  /// Every command's writer is the link's one peer.
  static constexpr hil::rig::WriterId kLinkPeer{1};
  hil::rig::CommandIntake intake_;
  std::uint64_t rejected_ = 0;
  bool start_ = false;
  bool stop_ = false;
  std::uint64_t steps_ = 0;
  std::uint64_t late_ = 0;
  std::uint64_t bad_ = 0;
  hil::daq::DecodeError last_error_ = hil::daq::DecodeError::none;
  hil::daq::DaqState state_ = hil::daq::DaqState::ready;
  std::int64_t last_status_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "hil-daq-standin: a stand-in data-acquisition unit: the simulated plant behind the DAQ's UDP protocol "
      "(deploy/daq-protocol.md)"};
  std::string rig_path;
  std::vector<std::string> sets;
  std::string name = "daq";
  std::string log_level = "info";
  std::string listen = "127.0.0.1:6600";
  std::string host = "127.0.0.1:6601";
  std::string mode = "rig";
  bool no_truth = false;
  cli.add_option("--rig", rig_path, "rig file (YAML): scenario, mode, timing, safe state, realtime")->required();
  cli.add_option("--set", sets, "override a rig key or a scenario key (scenario.duration=2); repeatable");
  cli.add_option("--name", name, "process name (log prefix; processes.<name>.cpu pins it)")->capture_default_str();
  cli.add_option("--log-level", log_level, hil::app::kLogLevels)->capture_default_str();
  cli.add_option("--listen", listen, "this unit's UDP address (commands and control arrive here)")
      ->capture_default_str();
  cli.add_option("--host", host, "the host's UDP address (hil-bridge --listen): frames and status go there")
      ->capture_default_str();
  cli.add_option("--mode", mode, "lockstep | realtime | rig (the rig file's mode)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rig", "lockstep", "realtime"}));
  cli.add_flag("--no-truth", no_truth, "send no PLANT_TRUTH datagrams (as real hardware, which has no ground truth)");
  CLI11_PARSE(cli, argc, argv);

  hil::rig::RigConfig rig;
  std::unique_ptr<hil::daq::UdpSocket> sock;
  try {
    hil::app::setup_logging(name, log_level);
    hil::app::install_stop_handlers();
    rig = hil::rig::load_rig(rig_path, sets);
    sock = std::make_unique<hil::daq::UdpSocket>(hil::daq::UdpAddress::parse(listen, "--listen"),
                                                 hil::daq::UdpAddress::parse(host, "--host"));
  } catch (const std::exception& e) {
    std::cerr << "hil-daq-standin: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
  const bool lockstep = mode == "rig" ? rig.mode == hil::rig::TimingMode::lockstep : mode == "lockstep";
  try {
    int cpu = rig.realtime.cpu;
    if (const auto* p = rig.process(name); p != nullptr && p->cpu >= 0) cpu = p->cpu;
    const auto r = hil::rig::apply_realtime(rig.realtime, cpu);  // as every rig process (hil-plant too)
    for (const auto& l : r.applied) spdlog::info("real-time: {}", l);
    for (const auto& l : r.warnings) spdlog::warn("real-time: {}", l);
    Standin standin(rig, *sock, !no_truth, lockstep);
    return standin.run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
