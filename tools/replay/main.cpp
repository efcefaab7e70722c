// hil replay: publish a recorded session again, or compare a live controller
// with it.
//
//   hil replay run.db3 --rig configs/rigs/default.yaml                 # original timing
//   hil replay run.db3 --domain 5 --rate 2 --start 1.5 --end 3 --loop 3
//   hil replay run.db3 --rig rig.yaml --topics plant_state --remap hil/plant_state:=replay/plant_state
//   hil replay run.db3 --rig rig.yaml --paused        # then on stdin: r(esume) p(ause) s(tep)/Enter q(uit)
//   hil replay run.db3 --rig rig.yaml --fast          # as fast as possible
//   hil replay run.db3 --rig rig.yaml --compare force --tol f_d_n=1e-6   # regression comparison
//
// Replay publishes with each sample's original source timestamp
// (write_w_timestamp). Over hil/rig_command with target = --name (default
// "replay"): RIG_CMD_PAUSE, RIG_CMD_RESUME (argument "step": one message),
// RIG_CMD_STOP / SHUTDOWN (also untargeted) end it.
//
// --compare feeds the session's recorded inputs of a controller to the live
// controller under test (started separately, e.g. `hil-force-controller --rig
// rig.yaml`), frame by frame in lockstep, collects its outputs and compares
// them with the recorded ones under per-field tolerances (see
// hil/recording/compare.h). It prints a pass/fail report naming the first and
// the largest difference.
//
// Exit codes: 0 done / comparison passed; 1 comparison failed (or could not
// run: the controller did not answer); 2 command line, configuration or file
// error (message on stderr).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <thread>

#include "hil/app/app.h"
#include "hil/recording/compare.h"
#include "hil/recording/replayer.h"
#include "hil/rig/rig.h"

namespace {

namespace rec = hil::recording;
namespace tr = hil::transport;

std::map<std::string, std::string> parse_remaps(const std::vector<std::string>& v) {
  std::map<std::string, std::string> m;
  for (const auto& r : v) {
    const auto at = r.find(":=");
    if (at == std::string::npos || at == 0 || at + 2 >= r.size()) {
      throw std::invalid_argument("--remap " + r + ": expected FROM:=TO");
    }
    m[r.substr(0, at)] = r.substr(at + 2);
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil replay: publish a recorded session with its original timing, or compare a live controller with it"};
  std::string file, rig_path, name = "replay", transport = "default", log_level = "info";
  std::vector<std::string> sets, topics, remaps;
  int domain = -1;
  double rate = 1.0;
  bool fast = false, paused = false, step = false, loop_forever = false;
  int loops = 1;
  std::optional<double> start_s, end_s;
  double wait_readers_s = 0.0;
  int wait_readers = 0;
  std::string stats_json;
  std::string compare, target, tol_default, gains = "auto", report_json;
  std::vector<std::string> tols, ignore, inputs, outputs;
  std::uint64_t max_frames = 0;
  double ready_timeout_s = 30.0, output_timeout_s = 5.0;
  bool no_shutdown = false;
  int rt_priority = 0;

  cli.add_option("file", file, "session file")->required();
  cli.add_option("--rig", rig_path, "rig file: domain, transport and QoS (else --domain)");
  cli.add_option("--set", sets, "override a rig key (scenario.key=value for the scenario); repeatable");
  cli.add_option("--domain", domain, "DDS domain id (without --rig)");
  cli.add_option("--transport", transport, "without --rig: default | udp | shm")->capture_default_str();
  cli.add_option("--name", name, "participant / process name (RigCommand target)")->capture_default_str();
  cli.add_option("--rate", rate, "speed factor (2: twice as fast)")->capture_default_str();
  cli.add_flag("--fast", fast, "as fast as possible (no timing)");
  cli.add_option("--start", start_s, "window start [s after the first message]");
  cli.add_option("--end", end_s, "window end [s after the first message]");
  cli.add_option("--loop", loops, "passes through the window")->capture_default_str();
  cli.add_flag("--loop-forever", loop_forever, "loop until stopped");
  cli.add_option("--topics", topics, "only these topics (names or rig keys)")->delimiter(',');
  cli.add_option("--remap", remaps, "publish FROM as TO: --remap hil/plant_state:=test/plant_state (repeatable)");
  cli.add_flag("--paused", paused, "start paused (stdin: r resume, p pause, s or Enter step, q quit)");
  cli.add_flag("--step", step, "single-step: start paused, one message per Enter on stdin");
  cli.add_option("--wait-readers", wait_readers, "before starting, wait for N readers on every topic");
  cli.add_option("--wait-readers-s", wait_readers_s, "... at most this long [s]");
  cli.add_option("--rt-priority", rt_priority, "run the publishing thread SCHED_FIFO at this priority (1..99)");
  cli.add_option("--stats-json", stats_json, "write the replay's timing statistics here");
  cli.add_option("--compare", compare, "regression comparison against a live controller: force | valve | custom");
  cli.add_option("--target", target, "compare: process name of the controller under test (default: its role)");
  cli.add_option("--inputs", inputs, "compare custom: input topics")->delimiter(',');
  cli.add_option("--outputs", outputs, "compare custom: output topics")->delimiter(',');
  cli.add_option("--tol", tols, "compare: FIELD=ABS[:REL] or TOPIC:FIELD=ABS[:REL] (repeatable)");
  cli.add_option("--tol-default", tol_default, "compare: ABS[:REL] for every other field (default 1e-9:1e-9)");
  cli.add_option("--ignore", ignore, "compare: fields not compared")->delimiter(',');
  cli.add_option("--gains", gains, "compare: auto | replay | skip the recorded gain sets")->capture_default_str();
  cli.add_option("--frames", max_frames, "compare: only the first N frames (0: all)");
  cli.add_option("--ready-timeout-s", ready_timeout_s, "compare: wait for the controller's RUNNING")->capture_default_str();
  cli.add_option("--output-timeout-s", output_timeout_s, "compare: wait per frame")->capture_default_str();
  cli.add_flag("--no-shutdown", no_shutdown, "compare: do not send the controller SHUTDOWN at the end");
  cli.add_option("--report-json", report_json, "compare: write the report as JSON here");
  cli.add_option("--log-level", log_level, hil::app::kLogLevels);
  CLI11_PARSE(cli, argc, argv);

  std::unique_ptr<rec::SessionReader> session;
  std::optional<hil::rig::RigConfig> rig;
  std::unique_ptr<tr::Participant> participant;
  try {
    hil::app::setup_logging("replay", log_level);
    hil::app::install_stop_handlers();
    session = std::make_unique<rec::SessionReader>(file);
    tr::ParticipantConfig pc;
    if (!rig_path.empty()) {
      rig = hil::rig::load_rig(rig_path, sets);
      pc = rig->participant(name);
    } else {
      if (domain < 0) {
        if (const auto d = session->metadata("domain_id")) domain = std::stoi(*d);
      }
      if (domain < 0 || domain > 232) throw std::invalid_argument("give --rig FILE or --domain N (0..232)");
      pc.domain_id = static_cast<std::uint32_t>(domain);
      pc.name = name;
      if (transport == "udp") pc.transport = tr::TransportKind::udp;
      else if (transport == "shm") pc.transport = tr::TransportKind::shm;
      else if (transport != "default") throw std::invalid_argument("--transport " + transport + ": default | udp | shm");
    }
    participant = std::make_unique<tr::Participant>(pc);
  } catch (const std::exception& e) {
    std::cerr << "hil replay: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }

  if (!compare.empty()) {
    rec::CompareOptions o;
    try {
      if (compare == "force") o.controller = rec::CompareOptions::Controller::force;
      else if (compare == "valve") o.controller = rec::CompareOptions::Controller::valve;
      else if (compare == "custom") o.controller = rec::CompareOptions::Controller::custom;
      else throw std::invalid_argument("--compare " + compare + ": force | valve | custom");
      o.inputs = inputs;
      o.outputs = outputs;
      o.target_process = target;
      if (!tol_default.empty()) o.default_tolerance = rec::parse_tolerance(tol_default);
      for (const auto& t : tols) {
        const auto eq = t.rfind('=');
        if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--tol " + t + ": expected FIELD=ABS[:REL]");
        o.tolerances[t.substr(0, eq)] = rec::parse_tolerance(t.substr(eq + 1));
      }
      o.ignore = ignore;
      if (gains == "auto") o.gains = rec::CompareOptions::GainsMode::automatic;
      else if (gains == "replay") o.gains = rec::CompareOptions::GainsMode::replay;
      else if (gains == "skip") o.gains = rec::CompareOptions::GainsMode::skip;
      else throw std::invalid_argument("--gains " + gains + ": auto | replay | skip");
      o.max_frames = max_frames;
      o.ready_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(ready_timeout_s * 1000));
      o.output_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(output_timeout_s * 1000));
      o.shutdown_target = !no_shutdown;
    } catch (const std::exception& e) {
      std::cerr << "hil replay: error: " << e.what() << "\n";
      return 2;
    }
    try {
      const auto report = rec::run_compare(*participant, *session, rig ? &*rig : nullptr, o);
      std::cout << report.text();
      std::cout.flush();
      if (!report_json.empty()) {
        std::ofstream(report_json) << report.json().dump(2) << "\n";
      }
      return report.pass ? 0 : 1;
    } catch (const std::exception& e) {
      std::cerr << "hil replay: error: " << e.what() << "\n";
      return 2;
    }
  }

  rec::ReplayOptions o;
  std::unique_ptr<rec::Replayer> replayer;
  try {
    o.rate = rate;
    o.as_fast_as_possible = fast;
    o.start_offset_s = start_s;
    o.end_offset_s = end_s;
    o.loops = loop_forever ? 0 : loops;
    o.topics = topics;
    o.remap = parse_remaps(remaps);
    o.start_paused = paused || step;
    o.realtime_priority = rt_priority;
    if (rig) {
      for (const auto& t : hil::rig::kTopics) o.qos[std::string(t.name)] = rig->qos_of(t.topic);
    }
    replayer = std::make_unique<rec::Replayer>(*participant, *session, o);
  } catch (const std::exception& e) {
    std::cerr << "hil replay: error: " << e.what() << "\n";
    return 2;
  }
  if (wait_readers > 0) {
    const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(std::max(wait_readers_s, 0.0) * 1000));
    if (!replayer->wait_for_readers(wait_readers, timeout)) {
      spdlog::warn("not every topic has {} reader(s) after {} s; replaying anyway", wait_readers, wait_readers_s);
    }
  }

  rec::ReplayControl control;
  // Control: SIGINT/SIGTERM, hil/rig_command, stdin (when paused / stepping, or a terminal).
  std::atomic<bool> done{false};
  const auto command_qos = rig ? rig->qos_of(hil::rig::Topic::rig_command)
                               : hil::rig::default_qos(hil::rig::Topic::rig_command, {});
  tr::Reader<hil_idl::RigCommand> commands(*participant, std::string(hil::rig::topic_name(hil::rig::Topic::rig_command)),
                                           command_qos);
  std::thread watcher([&] {
    hil_idl::RigCommand c;
    while (!done.load()) {
      if (hil::app::stop_requested()) control.stop();
      while (commands.take(c)) {
        const std::string t = c.target().to_string();
        const bool ours = t == name;
        switch (c.kind()) {
          case hil_idl::RIG_CMD_PAUSE:
            if (ours) control.pause();
            break;
          case hil_idl::RIG_CMD_RESUME:
            if (ours) {
              if (c.argument().to_string() == "step") {
                control.step();
              } else {
                control.resume();
              }
            }
            break;
          case hil_idl::RIG_CMD_STOP:
          case hil_idl::RIG_CMD_SHUTDOWN:
            if (ours || t.empty()) control.stop();
            break;
          default: break;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  if (paused || step || ::isatty(STDIN_FILENO)) {
    std::thread([&control] {
      std::string line;
      while (std::getline(std::cin, line)) {
        if (line == "p" || line == "pause") control.pause();
        else if (line == "r" || line == "resume" || line == "c") control.resume();
        else if (line.empty() || line == "s" || line == "step") control.step();
        else if (line == "q" || line == "quit") control.stop();
      }
    }).detach();
  }
  if (o.start_paused) spdlog::info("paused: r resume, p pause, s or Enter step, q quit");
  spdlog::info("replaying {} topics from {}", replayer->published_topics().size(), file);
  rec::ReplayStats st;
  try {
    st = replayer->run(control);
    if (!replayer->wait_acknowledged(std::chrono::seconds(2))) {
      spdlog::warn("not every reliable reader acknowledged every sample within 2 s of the end: a slow or stopped "
                   "reader may have missed the last ones");
    }
  } catch (const std::exception& e) {
    done = true;
    watcher.join();
    std::cerr << "hil replay: error: " << e.what() << "\n";
    return 2;
  }
  done = true;
  watcher.join();
  spdlog::info("published {} messages ({} failed) in {:.3f} s, {} pass(es); lateness p50 {:.1f} us p99 {:.1f} us; "
               "interval error p50 {:.1f} us p99 {:.1f} us",
               st.published, st.failed, st.wall_s, st.loops, static_cast<double>(st.late_p50_ns) * 1e-3,
               static_cast<double>(st.late_p99_ns) * 1e-3, static_cast<double>(st.interval_err_p50_ns) * 1e-3,
               static_cast<double>(st.interval_err_p99_ns) * 1e-3);
  if (!stats_json.empty()) {
    nlohmann::json j{{"published", st.published},
                     {"failed", st.failed},
                     {"loops", st.loops},
                     {"wall_s", st.wall_s},
                     {"window_s", st.window_s},
                     {"late_p50_ns", st.late_p50_ns},
                     {"late_p99_ns", st.late_p99_ns},
                     {"late_max_ns", st.late_max_ns},
                     {"interval_err_p50_ns", st.interval_err_p50_ns},
                     {"interval_err_p99_ns", st.interval_err_p99_ns},
                     {"interval_err_max_ns", st.interval_err_max_ns}};
    std::ofstream(stats_json) << j.dump(2) << "\n";
  }
  replayer.reset();
  participant.reset();
  return st.failed == 0 ? 0 : 1;
}
