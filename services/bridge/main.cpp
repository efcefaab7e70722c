// hil-bridge: the rig's end of the link to a data-acquisition unit (DAQ):
// it takes the plant's place on the DDS side and maps the DAQ's UDP protocol
// (deploy/daq-protocol.md) onto the rig's topics, so that the simulated
// plant (hil-plant) can be swapped for hardware by changing the rig file only.
//
//   DAQ --SENSOR_FRAME k--> bridge --hil/sensor_frame--> ingest ...
//   DAQ --PLANT_TRUTH k---> bridge --hil/plant_truth, hil/road_sample  (simulated DAQ only)
//   DAQ <-VALVE_COMMAND k-- bridge <--hil/valve_command-- valve controller
//
// Start: the bridge does the plant's start handshake (every endpoint
// matched, every process of timing.wait_for ready), then sends CONTROL start
// to the DAQ until its first datagram of the run arrives. End: when the DAQ
// reports STATUS finished, the bridge broadcasts RigCommand SHUTDOWN
// "finished" (as hil-plant does) and acknowledges with CONTROL stop. A stop
// (signal, RigCommand) sends CONTROL stop to the DAQ too.
//
// Threads: the main thread receives datagrams and publishes them (and runs
// the runtime's housekeeping); a second thread waits on hil/valve_command
// and sends each command as one datagram (no queue in between). The bridge
// is the rig's plant side, so every command passes the plant's checks first
// (hil::rig::CommandIntake: finite, in range, within the frame window of the
// newest frame relayed, from the topic's one writer); a rejected one is
// counted in Health and never reaches the unit.
#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <cmath>
#include <thread>

#include "hil/daq/protocol.h"
#include "hil/daq/udp.h"
#include "hil/rig/command_intake.h"
#include "hil/rig/rig.h"
#include "hil/transport/convert.h"

namespace {

using hil::daq::Datagram;
using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

class Bridge {
 public:
  Bridge(ServiceRuntime& rt, hil::daq::UdpSocket& sock, double silence_s)
      : rt_(rt),
        sock_(sock),
        silence_ns_(static_cast<std::int64_t>(silence_s * 1e9)),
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
    std::thread commands([this] { forward_commands(); });
    const int rc = relay();
    stop_.store(true);
    cmd_r_.interrupt();
    commands.join();
    send_control(hil::daq::ControlOp::stop);  // the unit's acknowledgement first: it exits at once
    if (rc == 0 && finished_) {
      spdlog::info("DAQ finished {} steps: {} frames relayed, {} commands sent, {} missed at the DAQ, {} bad datagrams",
                   daq_status_.steps, frames_, commands_.load(), daq_status_.missed_commands, bad_);
      rt_.set_state(hil_idl::PROCESS_STOPPED, "finished");
      rt_.broadcast_shutdown("finished");
    }
    return rc;
  }

 private:
  void send_control(hil::daq::ControlOp op) noexcept {
    Datagram d;
    sock_.send(std::span<const std::uint8_t>(d.data(), hil::daq::encode_control(op, d)));
  }

  /// valve command k -> VALVE_COMMAND k (the DDS thread hands it over, this one sends).
  void forward_commands() noexcept {
    hil_idl::ValveCommand c;
    tr::SampleMeta meta;
    Datagram d;
    const double dt = rt_.rig().period_s();
    while (!stop_.load(std::memory_order_relaxed)) {
      if (!cmd_r_.wait_take(c, meta, std::chrono::milliseconds(100))) continue;
      tr::from_idl(c, cmd_);
      const hil::rig::InputFault fault = intake_.offer(cmd_, meta.writer_guid, newest_frame_.load(std::memory_order_acquire));
      if (fault != hil::rig::InputFault::none) {
        rejected_[static_cast<std::size_t>(fault) % hil::rig::kInputFaultCount].fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      const hil::FrameStamp answers = cmd_.stamp;
      const std::size_t n = hil::daq::encode_valve_command(
          answers, static_cast<double>(answers.frame_seq) * dt, {cmd_.i_sv_m, cmd_.bypass_cmd}, d);
      if (sock_.send(std::span<const std::uint8_t>(d.data(), n))) commands_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  /// DAQ datagrams -> topics, until the DAQ finishes, goes silent or the rig stops.
  int relay() {
    // Start: CONTROL start every 100 ms until the DAQ's first datagram of the run.
    bool started = false;
    std::int64_t last_rx = hil::rig::monotonic_ns();
    std::int64_t last_start = 0;
    const std::int64_t start_deadline =
        last_rx + static_cast<std::int64_t>(rt_.rig().timing.match_timeout_s * 1e9);
    rt_.set_state(hil_idl::PROCESS_RUNNING, "starting the DAQ");
    while (rt_.running()) {
      const std::int64_t now = hil::rig::monotonic_ns();
      if (!started) {
        if (now - last_start > 100'000'000) {
          send_control(hil::daq::ControlOp::start);
          last_start = now;
        }
        if (now > start_deadline) {
          spdlog::error("no answer from the DAQ at {} within {} s (timing.match_timeout_s)", sock_.peer().text,
                        rt_.rig().timing.match_timeout_s);
          return 3;
        }
      } else if (now - last_rx > silence_ns_) {
        spdlog::error("the DAQ at {} is silent for {} s: giving up", sock_.peer().text, 1e-9 * static_cast<double>(silence_ns_));
        return 1;
      }
      const auto n = sock_.receive(buf_, std::chrono::milliseconds(50));
      take_rejections();
      if (n < 0) {
        if (n != -3) ++bad_;  // -3: another address's datagram, counted by the socket
      } else if (n > 0) {
        last_rx = hil::rig::monotonic_ns();
        const auto kind = handle(std::span<const std::uint8_t>(buf_.data(), static_cast<std::size_t>(n)));
        if (!started && kind != hil::daq::MessageType::control) {
          const bool ready_only = kind == hil::daq::MessageType::status && daq_status_.state == hil::daq::DaqState::ready;
          if (!ready_only) {
            started = true;
            spdlog::info("DAQ at {} running ({} mode, {} steps)", sock_.peer().text,
                         daq_status_.mode == 0 ? "lockstep" : "realtime", daq_status_.step_count);
            rt_.set_state(hil_idl::PROCESS_RUNNING, "relaying");
          }
        }
        if (finished_) return 0;
        if (daq_stopped_) {
          spdlog::warn("the DAQ stopped before the end of the scenario");
          return 1;
        }
      }
      rt_.housekeeping();
    }
    return 0;
  }

  /// The command thread's rejections into the runtime's counters (this thread owns them).
  void take_rejections() noexcept {
    for (std::size_t f = 1; f < hil::rig::kInputFaultCount; ++f) {
      for (auto n = rejected_[f].exchange(0, std::memory_order_relaxed); n > 0; --n) {
        rt_.stats().reject(static_cast<hil::rig::InputFault>(f));
      }
    }
  }

  /// One datagram. @return its type (control if it was rejected)
  hil::daq::MessageType handle(std::span<const std::uint8_t> bytes) noexcept {
    hil::daq::Header h;
    const auto err = hil::daq::decode_header(bytes, h);
    if (err != hil::daq::DecodeError::none) {
      ++bad_;
      last_error_ = err;
      return hil::daq::MessageType::control;
    }
    auto& st = rt_.stats();
    switch (h.type) {
      case hil::daq::MessageType::sensor_frame:
        hil::daq::decode_sensor_frame(bytes, h, frame_);
        tr::to_idl(frame_, frame_idl_);
        frame_w_.write(frame_idl_);
        newest_frame_.store(frame_.stamp.frame_seq, std::memory_order_release);
        ++frames_;
        ++st.cycles;
        st.last = frame_.stamp;
        break;
      case hil::daq::MessageType::plant_truth:
        hil::daq::decode_plant_truth(bytes, h, truth_, road_);
        tr::to_idl(truth_, truth_idl_);
        tr::to_idl(road_, road_idl_);
        truth_w_.write(truth_idl_);
        road_w_.write(road_idl_);
        break;
      case hil::daq::MessageType::status: {
        const hil::daq::DaqState before = daq_status_.state;
        daq_status_ = hil::daq::decode_status(bytes);
        st.missed = daq_status_.missed_commands;
        if (daq_status_.state != before) {
          switch (daq_status_.state) {
            case hil::daq::DaqState::safe_state:
              rt_.set_state(hil_idl::PROCESS_SAFE_STATE, "safe state at the DAQ: no fresh valve command");
              break;
            case hil::daq::DaqState::running:
              rt_.set_state(hil_idl::PROCESS_RUNNING, "relaying");
              break;
            case hil::daq::DaqState::finished:
              finished_ = true;
              break;
            case hil::daq::DaqState::stopped:
              daq_stopped_ = true;
              break;
            case hil::daq::DaqState::ready:
              break;
          }
        }
        break;
      }
      case hil::daq::MessageType::valve_command:
      case hil::daq::MessageType::control:
        ++bad_;  // the host sends these; it does not receive them
        return hil::daq::MessageType::control;
    }
    return h.type;
  }

  void report() {
    if (bad_ != reported_bad_) {
      spdlog::warn("{} bad datagrams from the DAQ since the last report (last: {})", bad_ - reported_bad_,
                   hil::daq::to_string(last_error_));
      reported_bad_ = bad_;
    }
    if (sock_.send_failures() != reported_send_failures_) {
      spdlog::warn("{} datagrams to the DAQ refused by the kernel", sock_.send_failures() - reported_send_failures_);
      reported_send_failures_ = sock_.send_failures();
    }
  }

  ServiceRuntime& rt_;
  hil::daq::UdpSocket& sock_;
  std::int64_t silence_ns_;
  tr::Writer<hil_idl::SensorFrame>& frame_w_;
  tr::Writer<hil_idl::PlantTruth>& truth_w_;
  tr::Writer<hil_idl::RoadSample>& road_w_;
  tr::Reader<hil_idl::ValveCommand>& cmd_r_;
  hil::rig::CommandIntake intake_;  ///< the command thread's
  hil::ValveCommand cmd_;           ///< the command thread's
  std::atomic<std::uint64_t> newest_frame_{0};  ///< the newest sensor frame relayed (the clock the window uses)
  std::array<std::atomic<std::uint64_t>, hil::rig::kInputFaultCount> rejected_{};  ///< per InputFault, not yet counted
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> commands_{0};
  Datagram buf_{};
  hil::SensorFrame frame_;
  hil::PlantTruth truth_;
  hil::RoadSample road_;
  hil_idl::SensorFrame frame_idl_;
  hil_idl::PlantTruth truth_idl_;
  hil_idl::RoadSample road_idl_;
  hil::daq::StatusBody daq_status_;
  bool finished_ = false;
  bool daq_stopped_ = false;
  std::uint64_t frames_ = 0;
  std::uint64_t bad_ = 0;
  std::uint64_t reported_bad_ = 0;
  std::uint64_t reported_send_failures_ = 0;
  hil::daq::DecodeError last_error_ = hil::daq::DecodeError::none;
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::plant,
                    "hil-bridge: the plant's place in the rig, mapped onto a data-acquisition unit's UDP protocol "
                    "(deploy/daq-protocol.md): sensor frames and truth in, valve commands out");
  std::string listen = "127.0.0.1:6601";
  std::string daq = "127.0.0.1:6600";
  double silence_s = 5.0;
  rt.cli().add_option("--listen", listen, "this bridge's UDP address (the DAQ sends here)")->capture_default_str();
  rt.cli().add_option("--daq", daq, "the DAQ's UDP address (commands and control go there)")->capture_default_str();
  rt.cli()
      .add_option("--silence", silence_s, "seconds without a datagram from a running DAQ before giving up")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return rt.main(argc, argv, [&](ServiceRuntime& r) {
    hil::daq::UdpSocket sock(hil::daq::UdpAddress::parse(listen, "--listen"), hil::daq::UdpAddress::parse(daq, "--daq"));
    spdlog::info("DAQ link: listening on {}, DAQ at {}", sock.local().text, sock.peer().text);
    // The scenario's faults act in the plant's step (hil::sim::PlantStep):
    // hil-daq-standin applies them, a real unit cannot, and the bridge relays.
    const auto& sc = r.scenario();
    if (!sc.sensor_faults.empty() || !sc.actuator_faults.empty()) {
      spdlog::warn("the scenario's faults: ({} sensor, {} actuator, {}) are applied by the plant's simulation "
                   "(hil-daq-standin), not by the bridge: on a real DAQ they do not happen",
                   sc.sensor_faults.size(), sc.actuator_faults.size(), sc.source);
    }
    return Bridge(r, sock, silence_s).run();
  });
}
