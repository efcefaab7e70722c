// bench_monitor: what `hil monitor` costs the rig it watches.
//
// One run of the real-time rig (tests/monitor/rigs/realtime_loopback.yaml,
// five services, 1 kHz, loopback). A probe (this process: two best-effort
// readers, hil/sensor_frame and hil/valve_command, joined by frame_seq, loop
// latency = source timestamp of command k - source timestamp of frame k)
// measures every cycle throughout. The monitor (a hil-monitor process) is
// attached and detached in alternating phases of the SAME run:
//
//   off, on, off, on, ...   (each --phase-s long; the first --settle-s after
//                            attaching / detaching are not counted)
//
// and the loop latency p50 / p99 / max with the monitor attached is compared
// with the phases without it. Target: p99 increase <= 5 %.
//
//   bench_monitor [--cycles 3] [--phase-s 6] [--settle-s 1] [--domain 175] [--out bench_monitor.json]
//                 [--monitor-args "--http 127.0.0.1:0"] [--set realtime.sched_fifo_priority=50 ...]
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "hil/monitor/histogram.h"
#include "hil/monitor/monitor.h"
#include "hil/rig/rig.h"
#include "hil/transport/transport.h"
#include "rig_fixture.h"

namespace {

using hil::monitor::test::Child;
using hil::monitor::test::Rig;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// The loop latency of every cycle, tagged with the phase it fell in.
class Probe {
 public:
  explicit Probe(const hil::rig::RigConfig& rig) : participant_(participant_config(rig)) {
    auto q = [&](hil::rig::Topic t) {
      auto c = rig.qos_of(t);
      c.reliability = hil::transport::Reliability::best_effort;
      c.deadline_s.reset();
      c.depth = 64;
      c.data_sharing = hil::transport::DataSharing::off;
      return c;
    };
    frames_ = std::make_unique<hil::transport::Reader<hil_idl::SensorFrame>>(
        participant_, "hil/sensor_frame", q(hil::rig::Topic::sensor_frame),
        [this](const hil_idl::SensorFrame& s, const hil::transport::SampleMeta& m) {
          std::lock_guard<std::mutex> l(mu_);
          auto& slot = slots_[s.stamp().frame_seq() % kSlots];
          slot = {s.stamp().frame_seq(), m.source_timestamp_ns};
        });
    commands_ = std::make_unique<hil::transport::Reader<hil_idl::ValveCommand>>(
        participant_, "hil/valve_command", q(hil::rig::Topic::valve_command),
        [this](const hil_idl::ValveCommand& c, const hil::transport::SampleMeta& m) {
          std::lock_guard<std::mutex> l(mu_);
          const auto seq = c.stamp().frame_seq();
          const auto& slot = slots_[seq % kSlots];
          ++commands_seen_;
          if (slot.seq != seq || phase_ < 0) return;
          phases_[static_cast<std::size_t>(phase_)].push_back(m.source_timestamp_ns - slot.src_ns);
        });
  }
  ~Probe() {
    frames_.reset();
    commands_.reset();
  }
  /// Samples from now on go to phase `p` (-1: none).
  void phase(int p) {
    std::lock_guard<std::mutex> l(mu_);
    phase_ = p;
    if (p >= 0 && static_cast<std::size_t>(p) >= phases_.size()) phases_.resize(static_cast<std::size_t>(p) + 1);
  }
  std::uint64_t commands_seen() {
    std::lock_guard<std::mutex> l(mu_);
    return commands_seen_;
  }
  std::vector<std::vector<std::int64_t>> take() {
    std::lock_guard<std::mutex> l(mu_);
    return phases_;
  }

 private:
  static hil::transport::ParticipantConfig participant_config(const hil::rig::RigConfig& rig) {
    return rig.participant("bench_probe");
  }
  static constexpr std::size_t kSlots = 4096;
  struct Slot {
    std::uint64_t seq = ~0ULL;
    std::int64_t src_ns = 0;
  };
  hil::transport::Participant participant_;
  std::unique_ptr<hil::transport::Reader<hil_idl::SensorFrame>> frames_;
  std::unique_ptr<hil::transport::Reader<hil_idl::ValveCommand>> commands_;
  std::mutex mu_;
  std::vector<Slot> slots_ = std::vector<Slot>(kSlots);
  int phase_ = -1;
  std::vector<std::vector<std::int64_t>> phases_;
  std::uint64_t commands_seen_ = 0;
};

double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream in(s.substr(close + 2));
  std::string field;
  double ut = 0, st = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) ut = std::stod(field);
    if (i == 15) st = std::stod(field);
  }
  return (ut + st) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

std::vector<std::string> split_args(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"bench_monitor: loop latency of the real-time rig with and without hil monitor attached, same run"};
  int cycles = 3;
  double phase_s = 6.0;
  double settle_s = 1.0;
  std::uint32_t domain = 175;
  std::string out_path;
  std::string monitor_extra;
  std::vector<std::string> rig_sets;
  cli.add_option("--cycles", cycles, "off/on pairs")->capture_default_str();
  cli.add_option("--phase-s", phase_s, "length of each phase [s]")->capture_default_str();
  cli.add_option("--settle-s", settle_s, "not counted after each attach/detach [s]")->capture_default_str();
  cli.add_option("--domain", domain, "DDS domain")->capture_default_str();
  cli.add_option("--out", out_path, "write the figures as JSON");
  cli.add_option("--monitor-args", monitor_extra, "extra arguments for hil-monitor (e.g. \"--http 127.0.0.1:0\")");
  cli.add_option("--set", rig_sets,
                 "a rig key for every service (repeatable), e.g. --set realtime.sched_fifo_priority=50 as "
                 "configs/rigs/realtime.yaml (the test rig itself runs on normal scheduling)");
  CLI11_PARSE(cli, argc, argv);

  try {
    hil::transport::set_intraprocess_delivery(false);
    const fs::path dir = fs::temp_directory_path() / ("hil_bench_monitor_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const double duration = 30.0 + 2.0 * cycles * (phase_s + settle_s);
    const auto rig_cfg = hil::rig::load_rig(hil::monitor::test::rig_file(), {"domain_id=" + std::to_string(domain)});
    Probe probe(rig_cfg);
    std::map<std::string, std::vector<std::string>> extra;
    for (const auto& kv : rig_sets) extra["*"].insert(extra["*"].end(), {"--set", kv});
    Rig rig(domain, dir, extra, duration);
    // Wait for the loop.
    const auto until = std::chrono::steady_clock::now() + 40s;
    while (probe.commands_seen() < 2000 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
    if (probe.commands_seen() < 2000) {
      std::cerr << "bench_monitor: the rig did not start\n" << rig.logs();
      return 1;
    }
    const auto sleep_s = [](double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); };
    std::vector<double> monitor_cpu;
    int phase = 0;
    for (int c = 0; c < cycles; ++c) {
      // off
      probe.phase(-1);
      sleep_s(settle_s);
      probe.phase(phase++);
      sleep_s(phase_s);
      // on
      probe.phase(-1);
      std::vector<std::string> args = hil::monitor::test::monitor_args(
          domain, {"--quiet", "--json", "--period", "1", "--duration", std::to_string(phase_s + settle_s + 5.0)});
      for (auto& a : split_args(monitor_extra)) args.push_back(a);
      Child mon(args, dir / "monitor.out", dir / "monitor.err");
      sleep_s(settle_s);
      const double cpu0 = cpu_seconds(mon.pid());
      probe.phase(phase++);
      sleep_s(phase_s);
      const double cpu1 = cpu_seconds(mon.pid());
      monitor_cpu.push_back(100.0 * (cpu1 - cpu0) / phase_s);
      probe.phase(-1);
      rig.note_shm();
      mon.stop(5000ms);
    }
    probe.phase(-1);
    rig.stop();
    const auto phases = probe.take();

    std::vector<std::int64_t> off, on;
    std::printf("%-6s %-4s %8s %10s %10s %10s\n", "phase", "mon", "frames", "p50 us", "p99 us", "max us");
    nlohmann::json j;
    j["phases"] = nlohmann::json::array();
    for (std::size_t i = 0; i < phases.size(); ++i) {
      auto v = phases[i];
      const bool attached = i % 2 == 1;
      (attached ? on : off).insert((attached ? on : off).end(), v.begin(), v.end());
      const auto p = hil::monitor::exact_percentiles(v);
      std::printf("%-6zu %-4s %8llu %10.1f %10.1f %10.1f\n", i, attached ? "on" : "off",
                  static_cast<unsigned long long>(p.count), static_cast<double>(p.p50_ns) * 1e-3,
                  static_cast<double>(p.p99_ns) * 1e-3, static_cast<double>(p.max_ns) * 1e-3);
      j["phases"].push_back({{"monitor", attached}, {"frames", p.count}, {"p50_us", static_cast<double>(p.p50_ns) * 1e-3},
                             {"p99_us", static_cast<double>(p.p99_ns) * 1e-3},
                             {"max_us", static_cast<double>(p.max_ns) * 1e-3}});
    }
    const auto po = hil::monitor::exact_percentiles(off);
    const auto pn = hil::monitor::exact_percentiles(on);
    const double inc = 100.0 * (static_cast<double>(pn.p99_ns) / static_cast<double>(po.p99_ns) - 1.0);
    const double inc50 = 100.0 * (static_cast<double>(pn.p50_ns) / static_cast<double>(po.p50_ns) - 1.0);
    double cpu = 0;
    for (double x : monitor_cpu) cpu += x / static_cast<double>(monitor_cpu.size());
    std::printf("\nwithout monitor: %llu frames, p50 %.1f us, p99 %.1f us, max %.1f us\n",
                static_cast<unsigned long long>(po.count), static_cast<double>(po.p50_ns) * 1e-3,
                static_cast<double>(po.p99_ns) * 1e-3, static_cast<double>(po.max_ns) * 1e-3);
    std::printf("with monitor:    %llu frames, p50 %.1f us, p99 %.1f us, max %.1f us\n",
                static_cast<unsigned long long>(pn.count), static_cast<double>(pn.p50_ns) * 1e-3,
                static_cast<double>(pn.p99_ns) * 1e-3, static_cast<double>(pn.max_ns) * 1e-3);
    std::printf("p50 %+.1f %%, p99 %+.1f %% (target <= +5 %%): %s; the monitor used %.1f %% of one core\n", inc50, inc,
                inc <= 5.0 ? "met" : "NOT met", cpu);
    j["without"] = {{"frames", po.count}, {"p50_us", static_cast<double>(po.p50_ns) * 1e-3},
                    {"p99_us", static_cast<double>(po.p99_ns) * 1e-3}, {"max_us", static_cast<double>(po.max_ns) * 1e-3}};
    j["with"] = {{"frames", pn.count}, {"p50_us", static_cast<double>(pn.p50_ns) * 1e-3},
                 {"p99_us", static_cast<double>(pn.p99_ns) * 1e-3}, {"max_us", static_cast<double>(pn.max_ns) * 1e-3}};
    j["p99_increase_percent"] = inc;
    j["p50_increase_percent"] = inc50;
    j["monitor_cpu_percent"] = cpu;
    j["target_met"] = inc <= 5.0;
    if (!out_path.empty()) std::ofstream(out_path) << j.dump(2) << "\n";
    fs::remove_all(dir);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_monitor: " << e.what() << "\n";
    return 2;
  }
}
