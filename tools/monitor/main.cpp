// hil monitor: live rates, latency and deadline misses of a running rig.
//
//   hil monitor --rig configs/rigs/realtime.yaml                 # terminal view, refreshed every second
//   hil monitor --domain 1 --json --once                         # one JSON snapshot, then exit
//   hil monitor --rig R --duration 10 --json --summary-out out/monitor.json --fail-on 'deadline_miss>0,loop_p99_ms>2'
//   hil monitor --rig R --http 127.0.0.1:8080                    # the page with tables and live charts
//
// Exit codes: 0 fine; 1 a --fail-on condition held in the final snapshot
// (each printed on stderr); 2 configuration or command-line error.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "hil/app/app.h"
#include "hil/monitor/render.h"
#include "hil/monitor/run.h"
#include "hil/monitor/schema_check.h"
#include "hil/rig/rig_config.h"
#include "hil/transport/shm_sweep.h"
#include "http_server.h"

namespace {

std::atomic<bool> g_stop{false};

void parse_host_port(const std::string& text, std::string& host, int& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) {
    throw std::invalid_argument("--http " + text + ": expected HOST:PORT (PORT 0: any free port)");
  }
  host = text.substr(0, colon);
  std::size_t used = 0;
  int p = -1;
  try {
    p = std::stoi(text.substr(colon + 1), &used);
  } catch (const std::exception&) {
    p = -1;
  }
  if (used != text.size() - colon - 1 || p < 0 || p > 65535) {
    throw std::invalid_argument("--http " + text + ": bad port");
  }
  port = p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil monitor: live rates, transport and loop latency, deadline misses and process health of a running rig"};
  std::string rig_path;
  std::vector<std::string> sets;
  std::optional<std::uint32_t> domain;
  std::string transport_name;
  std::vector<std::string> interfaces;
  std::vector<std::string> peers;
  double period_s = 1.0;
  double duration_s = 0.0;
  double warmup_s = 1.0;
  bool once = false;
  bool json = false;
  bool quiet = false;
  bool plain = false;
  bool reliable = false;
  bool loop_only = false;
  double lease_s = 2.0;
  std::vector<std::string> fail_on;
  std::string summary_out;
  std::string http;
  std::string web_root = HIL_WEB_DIR;
  std::string name = "monitor";
  std::string log_level = "warn";
  cli.add_option("--rig", rig_path, "rig file: domain id, transport, QoS and configured rates");
  cli.add_option("--set", sets, "override a rig key, as for the services (--set domain_id=7); repeatable");
  cli.add_option("--domain", domain, "DDS domain id (without --rig; overrides the rig's with it)")
      ->check(CLI::Range(0, 232));
  cli.add_option("--transport", transport_name, "without --rig: default | udp | shm")
      ->check(CLI::IsMember({"default", "udp", "shm"}));
  cli.add_option("--interface", interfaces, "without --rig: UDPv4 interface whitelist (repeatable)");
  cli.add_option("--peer", peers, "without --rig: unicast discovery peer ip[:port] (repeatable)");
  cli.add_option("--lease", lease_s, "without --rig: liveliness lease to request [s] (>= the writers')")
      ->capture_default_str();
  cli.add_option("--period", period_s, "refresh period [s]")->capture_default_str()->check(CLI::Range(0.05, 60.0));
  cli.add_option("--duration", duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--once", once, "print one snapshot (after --warmup for discovery, then one --period) and exit");
  cli.add_option("--warmup", warmup_s, "with --once: seconds to discover the rig before the measured window")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--json", json, "machine-readable: one JSON snapshot per line (common/monitor/schema/snapshot.schema.json)");
  cli.add_flag("--quiet", quiet, "no periodic output (the final snapshot is still printed, and written with --summary-out)");
  cli.add_flag("--plain", plain, "terminal view without clearing the screen between refreshes");
  cli.add_option("--fail-on", fail_on,
                 "exit 1 if a condition holds in the final snapshot: METRIC OP NUMBER[,...], e.g. deadline_miss>0, "
                 "loop_p99_ms>2, liveliness_lost>0 (metrics: the snapshot's `metrics`); repeatable");
  cli.add_option("--summary-out", summary_out, "write the final snapshot (JSON) to this file");
  cli.add_option("--http", http, "serve the page on HOST:PORT, e.g. 127.0.0.1:8080 (PORT 0: any free port)");
  cli.add_option("--web-root", web_root, "directory with public/ and node_modules/ of the page")->capture_default_str();
  cli.add_option("--name", name, "participant name of the monitor")->capture_default_str();
  cli.add_flag("--reliable", reliable, "read RELIABLE instead of BEST_EFFORT (more load on the writers)");
  cli.add_flag("--loop-only", loop_only,
               "read only sensor_frame, valve_command and the supervision topics (cheaper; no rate/latency of the "
               "other data topics, no z_s/f_a/f_d charts)");
  // An observer must not perturb what it observes: by default the monitor
  // yields the CPU to the rig (measured: +6 % loop p99 at nice 0, -2 % at 19).
  int nice_level = 19;
  cli.add_option("--nice", nice_level,
                 "run at this nice level (0..19; set before any DDS thread starts, so they all inherit it): an "
                 "observer that yields the CPU to the rig, at the price of its own reception timestamps (topic "
                 "latency, not the loop's, which uses source timestamps) when every core is busy; 0: normal priority")
      ->capture_default_str()
      ->check(CLI::Range(0, 19));
  cli.add_option("--log-level", log_level, hil::app::kLogLevels)->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  if (nice_level > 0 && ::setpriority(PRIO_PROCESS, 0, nice_level) != 0) {
    std::fprintf(stderr, "hil monitor: warning: nice %d refused; normal priority\n", nice_level);
  }

  hil::monitor::MonitorOptions mo;
  std::vector<hil::monitor::Threshold> thresholds;
  std::string http_host;
  int http_port = -1;
  try {
    hil::app::setup_logging("monitor", log_level);
    hil::app::install_stop_handlers();
    thresholds = hil::monitor::parse_thresholds(fail_on);
    if (!http.empty()) parse_host_port(http, http_host, http_port);
    if (!rig_path.empty()) {
      if (domain) sets.push_back("domain_id=" + std::to_string(*domain));
      mo.rig = hil::rig::load_rig(rig_path, sets);
    } else {
      if (!sets.empty()) throw std::invalid_argument("--set needs --rig");
      if (!domain) throw std::invalid_argument("give --rig FILE or --domain N");
      mo.participant.domain_id = *domain;
      if (transport_name == "udp") mo.participant.transport = hil::transport::TransportKind::udp;
      if (transport_name == "shm") mo.participant.transport = hil::transport::TransportKind::shm;
      if (transport_name == "default") mo.participant.transport = hil::transport::TransportKind::builtin;
      mo.participant.interfaces = interfaces;
      mo.participant.initial_peers = peers;
      mo.lease_s = lease_s;
      if (auto problems = mo.participant.validate(); !problems.empty()) {
        throw hil::ConfigError(problems, "hil monitor options");
      }
    }
    mo.name = name;
    mo.reliable = reliable;
    mo.all_topics = !loop_only;
  } catch (const std::exception& e) {
    std::cerr << "hil monitor: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }

  // Leaving the domain: its dead port files go (hil/transport/shm_sweep.h).
  struct DeadPortSweep {
    std::uint32_t domain;
    ~DeadPortSweep() { (void)hil::transport::ShmSweep(domain).remove_dead_ports(); }
  } const sweep_on_exit{mo.rig ? mo.rig->domain_id : mo.participant.domain_id};
  try {
    hil::monitor::Monitor monitor(mo);
    std::unique_ptr<hil::monitor::HttpServer> server;
    if (http_port >= 0) {
      server = std::make_unique<hil::monitor::HttpServer>(monitor, http_host, http_port, web_root);
      std::cerr << "hil monitor: serving " << server->url()
                << (server->charts_available() ? "" : "  (charts unavailable: run tools/web/install.sh)") << std::endl;
    }
    // Ctrl-C / SIGTERM -> the run's stop flag.
    std::thread watcher([] {
      while (!g_stop.load()) {
        if (hil::app::stop_requested()) g_stop.store(true);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    const bool tty = ::isatty(STDOUT_FILENO) != 0 && !plain;
    auto print = [&](const hil::monitor::Json& s) {
      if (json) {
        std::cout << s.dump() << std::endl;
      } else {
        if (tty) std::cout << "\033[H\033[2J";
        std::cout << hil::monitor::render_text(s) << (tty ? "" : "\n") << std::flush;
      }
    };

    hil::monitor::RunOptions ro;
    ro.period_s = period_s;
    ro.fail_on = thresholds;
    ro.summary_out = summary_out;
    hil::monitor::RunResult result;
    if (once) {
      // Discover first, then measure exactly one period.
      hil::monitor::RunOptions warm;
      warm.duration_s = warmup_s;
      warm.period_s = period_s;
      (void)hil::monitor::run(monitor, warm, &g_stop);
      ro.duration_s = period_s + 1e-3;
      ro.period_s = period_s * 10;  // no intermediate tick: the final one covers the period
      ro.on_snapshot = [&](const hil::monitor::Json& s) {
        if (s.contains("final")) print(s);
      };
      result = hil::monitor::run(monitor, ro, &g_stop);
    } else {
      ro.duration_s = duration_s;
      ro.on_snapshot = [&](const hil::monitor::Json& s) {
        if (!quiet || s.contains("final")) print(s);
      };
      result = hil::monitor::run(monitor, ro, &g_stop);
    }
    g_stop.store(true);
    watcher.join();
    for (const auto& v : result.violations) {
      std::cerr << "hil monitor: FAIL " << v.threshold.text << " (actual "
                << (v.actual ? std::to_string(*v.actual) : std::string("none")) << ")\n";
    }
    if (!summary_out.empty()) spdlog::info("wrote {}", summary_out);
    return result.exit_code;
  } catch (const hil::ConfigError& e) {
    std::cerr << "hil monitor: error:\n" << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hil monitor: error: " << e.what() << "\n";
    return 2;
  }
}
