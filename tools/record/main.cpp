// hil record: record a rig's topics into a session file (SQLite, see
// common/recording/include/hil/recording/session.h).
//
//   hil record --rig configs/rigs/default.yaml --out run.db3
//   hil record --rig rig.yaml --out run.db3 --topics plant_state,force_demand --exclude health
//   hil record --rig rig.yaml --out bench.db3 --extra bench/fast:SensorFrame
//
// It is a rig process like the services (same --rig / --name / --set, a
// RigStatus and Health of its own), so `hil launch` starts it as process
// "recorder" when the rig file says `record: {enabled: true, file: ...}`
// (the rig's timing.observers must count it). Without --out the file is the
// rig's record.file.
//
// Over hil/rig_command (target "" or this process's name):
//   RIG_CMD_RECORD_START  start a new session (argument: its path; default: the
//                         file with -2, -3 ... before the extension), or resume
//   RIG_CMD_RECORD_STOP   commit, close the session, stay up
//   RIG_CMD_PAUSE/RESUME  (target = this process only) drop samples meanwhile (counted)
//   RIG_CMD_STOP/SHUTDOWN close the session and exit
//
// Exit codes: 0 recorded and closed; 1 the recording failed on the way (disk
// full, I/O error: logged, the rig kept running); 2 configuration or command
// line error (nothing recorded).
#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "hil/app/app.h"
#include "hil/recording/record_config.h"
#include "hil/recording/recorder.h"
#include "hil/rig/rig.h"

namespace {

namespace fs = std::filesystem;
namespace rec = hil::recording;
using hil::rig::ServiceRuntime;
using hil::rig::Topic;

std::string numbered(const std::string& base, int n) {
  const fs::path p(base);
  return (p.parent_path() / (p.stem().string() + "-" + std::to_string(n) + p.extension().string())).string();
}

void print_summary(const rec::Recorder& r) {
  std::printf("%-22s %10s %10s %8s %8s %8s %8s %8s\n", "topic", "received", "recorded", "seq_gap", "dds_lost",
              "queue", "paused", "not_rec");
  for (const auto& c : r.counters()) {
    std::printf("%-22s %10llu %10llu %8llu %8llu %8llu %8llu %8llu\n", c.name.c_str(),
                static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.recorded),
                static_cast<unsigned long long>(c.sequence_gap_samples),
                static_cast<unsigned long long>(c.dds_samples_lost), static_cast<unsigned long long>(c.queue_dropped),
                static_cast<unsigned long long>(c.paused_dropped), static_cast<unsigned long long>(c.not_recorded));
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // The process name defaults to "recorder" (the observer role's default is "observer").
  std::vector<std::string> args(argv, argv + argc);
  bool named = false;
  for (const auto& a : args) named = named || a == "--name" || a.rfind("--name=", 0) == 0;
  if (!named) {
    args.emplace_back("--name");
    args.emplace_back("recorder");
  }
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  // --rt-priority N: SCHED_FIFO for this thread BEFORE the participant exists,
  // so Fast DDS's receive threads and the writer thread inherit it.
  int rt_priority = 0;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--rt-priority") rt_priority = std::atoi(args[i + 1].c_str());
  }
  if (rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = std::min(rt_priority, 99);
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "hil record: warning: SCHED_FIFO %d refused; normal scheduling\n", sp.sched_priority);
    }
  }

  ServiceRuntime runtime(hil::rig::Role::observer,
                    "hil record: record rig topics into a session file (SQLite; hil bag info|export, hil replay)");
  std::string out;
  std::vector<std::string> topics, exclude, extra;
  int flush_ms = 0;
  std::int64_t queue = 0;
  double max_size_mb = -1;
  bool paused = false, overwrite = false, sync_full = false;
  double drain_s = 1.0;
  auto& cli = runtime.cli();
  cli.add_option("--out,-o", out, "session file (default: the rig's record.file)");
  cli.add_option("--topics", topics, "record only these rig topics (keys or names; default: every rig topic)")
      ->delimiter(',');
  cli.add_option("--exclude", exclude, "do not record these rig topics")->delimiter(',');
  cli.add_option("--extra", extra, "also record name:Type (e.g. bench/fast:SensorFrame)")->delimiter(',');
  cli.add_option("--flush-ms", flush_ms, "commit at least every N ms (default: record.flush_ms, 100)");
  cli.add_option("--queue", queue, "queue capacity in samples (default: record.queue, 65536)");
  cli.add_option("--max-size-mb", max_size_mb, "stop recording when the file reaches this size (0: no cap)");
  cli.add_flag("--paused", paused, "open the session paused (RIG_CMD_RESUME / RECORD_START resumes)");
  cli.add_flag("--overwrite", overwrite, "replace an existing session file");
  cli.add_flag("--sync-full", sync_full, "fsync every commit (power-loss safe; default: crash-safe)");
  cli.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority (1..99) for the recorder and its DDS receive threads (fewer losses on a loaded host)");
  cli.add_option("--drain-s", drain_s, "at the end, wait this long at most for the last samples")
      ->capture_default_str();

  return runtime.main(static_cast<int>(cargs.size()), cargs.data(), [&](ServiceRuntime& rt) -> int {
    const auto& rig = rt.rig();
    std::unique_ptr<rec::Recorder> recorder;
    try {
      rec::RecordConfig cfg = rec::RecordConfig::parse(rig.record, rig.source);
      if (out.empty()) out = cfg.file;
      if (out.empty()) {
        throw hil::ConfigError("no session file: give --out FILE or record.file in " + rig.source);
      }
      if (topics.empty()) topics = cfg.topics;
      if (exclude.empty()) exclude = cfg.exclude;
      if (extra.empty()) extra = cfg.extra;
      rec::RecorderOptions o;
      o.path = out;
      o.flush_period = std::chrono::milliseconds(flush_ms > 0 ? flush_ms : cfg.flush_ms);
      o.queue_capacity = static_cast<std::size_t>(queue > 0 ? queue : cfg.queue);
      const double mb = max_size_mb >= 0 ? max_size_mb : cfg.max_size_mb;
      o.file.max_bytes = static_cast<std::uint64_t>(mb * 1024.0 * 1024.0);
      o.file.overwrite = overwrite || cfg.overwrite;
      o.file.synchronous_full = sync_full || cfg.sync_full;
      o.start_paused = paused || cfg.paused;
      o.metadata = rec::rig_metadata(rig);
      std::string cmdline;
      for (int i = 0; i < argc; ++i) cmdline += (i ? " " : "") + std::string(argv[i]);
      o.metadata["command_line"] = cmdline;
      o.metadata["process"] = rt.name();
      recorder = std::make_unique<rec::Recorder>(rt.participant(), rec::select_topics(rig, topics, exclude, extra), o);
    } catch (const std::exception& e) {
      std::cerr << "hil record: error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
      return 2;
    }
    spdlog::info("recording {} topics to {}{}", recorder->topics().size(), recorder->path(),
                 recorder->state() == rec::RecorderState::paused ? " (paused)" : "");

    hil::transport::Reader<hil_idl::RigCommand> commands(
        rt.participant(), std::string(hil::rig::topic_name(Topic::rig_command)), rig.qos_of(Topic::rig_command));
    // Receipts (hil/rig/shutdown_receipts.h): the rig's writers stay until
    // what they sent has arrived here.
    rt.provide_receipts([&recorder] { return recorder->receipts(); });
    rt.announce_ready();

    const std::string base = out;
    int next_number = 2;
    bool failure_reported = false;
    bool failed_once = false;
    // The plant counts observers (timing.observers) by a RUNNING RigStatus whose
    // detail starts with "observer" (hil::rig::kObserverDetailPrefix): announced
    // once every recorded data topic has its writer matched, so frame 0 is recorded.
    bool announced = false;
    auto data_matched = [&] {
      for (const auto& c : recorder->counters()) {
        bool data = false;
        for (const auto& t : hil::rig::kTopics) data = data || (t.data && t.name == c.name);
        if (data && c.matched_writers < 1) return false;
      }
      return true;
    };
    auto show_state = [&] {
      if (!announced) {
        rt.set_state(hil_idl::PROCESS_STARTING, "observer waiting for the rig's writers");
        return;
      }
      switch (recorder->state()) {
        case rec::RecorderState::recording: rt.set_state(hil_idl::PROCESS_RUNNING, "observer ready"); break;
        case rec::RecorderState::paused: rt.set_state(hil_idl::PROCESS_PAUSED, "observer: recording paused"); break;
        case rec::RecorderState::stopped:
          rt.set_state(hil_idl::PROCESS_RUNNING, "observer: not recording (stopped)");
          break;
        case rec::RecorderState::failed: {
          const std::string e = "observer: " + recorder->error();
          rt.set_state(hil_idl::PROCESS_DEGRADED, e.c_str());
          break;
        }
      }
    };
    show_state();
    hil_idl::RigCommand c;
    while (rt.running()) {
      while (commands.take(c)) {
        const std::string target = c.target().to_string();
        if (!target.empty() && target != rt.name()) continue;
        try {
          switch (c.kind()) {
            case hil_idl::RIG_CMD_RECORD_START: {
              const auto s = recorder->state();
              if (s == rec::RecorderState::paused) {
                recorder->resume();
              } else if (s != rec::RecorderState::recording) {
                const std::string arg = c.argument().to_string();
                recorder->start(arg.empty() ? numbered(base, next_number++) : arg);
              }
              spdlog::info("record start: {}", recorder->path());
              break;
            }
            case hil_idl::RIG_CMD_RECORD_STOP:
              recorder->stop("RIG_CMD_RECORD_STOP");
              break;
            case hil_idl::RIG_CMD_PAUSE:
              if (target == rt.name()) recorder->pause();
              break;
            case hil_idl::RIG_CMD_RESUME:
              if (target == rt.name()) recorder->resume();
              break;
            default: break;
          }
        } catch (const std::exception& e) {
          spdlog::error("{}: {}", hil::transport::to_string(c.kind()), e.what());
        }
        show_state();
      }
      if (recorder->state() == rec::RecorderState::failed) {
        failed_once = true;
        if (!failure_reported) {
          std::cerr << "hil record: error: " << recorder->error() << "\n";
          failure_reported = true;
          show_state();
        }
      }
      if (!announced && data_matched()) {
        announced = true;
        spdlog::info("observer ready: every recorded data topic has its writer");
        show_state();
      }
      rt.stats().cycles = recorder->recorded();
      rt.housekeeping();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // The rig is shutting down: take what is still on its way, then close.
    const auto drain = std::chrono::milliseconds(static_cast<std::int64_t>(drain_s * 1000));
    recorder->drain(std::chrono::milliseconds(std::min<std::int64_t>(200, drain.count())), drain,
                    [&rt] { rt.housekeeping(); });
    const std::string reason = rt.stop_reason().empty() ? "stopped" : rt.stop_reason();
    recorder->stop(reason);
    failed_once = failed_once || recorder->state() == rec::RecorderState::failed;
    print_summary(*recorder);
    if (failed_once) {
      spdlog::error("the recording failed: {}", recorder->error());
      return 1;
    }
    spdlog::info("session {} closed: {} messages", recorder->path(), recorder->recorded());
    return 0;
  });
}
