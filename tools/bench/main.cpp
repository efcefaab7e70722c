// hil bench: the project's benchmarks and the rig's timing, each against a
// baseline measured in the same run on the same machine.
//
//   hil bench --out out/bench.json                    # the documented figures (60 s real-time run)
//   hil bench --duration 2 --raw-duration 2 --no-google --out b.json   # quick
//   hil bench --no-raw --no-realtime --no-lockstep --no-monitor --google-filter BM_Paper7s_
//                                                      # issue 2's simulator targets only
//
//  1. every Google Benchmark program beside this executable (bench_sim,
//     bench_fuzzy, ...: bench_* except bench_dds), JSON collected; bench_sim
//     repeated (--sim-repetitions) and reported as the median with the range;
//  2. (a) bench_dds: a raw Fast DDS ring with the rig loop's 4 hops (plant ->
//     ingest -> force -> valve -> plant) at 1 kHz, round trip p50/p99/max
//     (wait-set and listener wake-ups), and the same ring over pipes (the
//     OS floor), then both back to back (the ceiling of any 4-hop lockstep
//     loop here);
//  3. (b) the real rig in real time at 1 kHz (configs/rigs/realtime.yaml)
//     for --duration s: the loop latency of every cycle (valve command back
//     at the launcher - the sensor frame's stamp), p50/p99/max, DDS deadline
//     misses and commands the plant missed; p99 as a ratio to (a)'s p99;
//  4. (c) the lockstep rig (configs/rigs/default.yaml) against `hil sim` on
//     the same scenario: steps per second of each, and their ratio;
//  5. (d) bench_monitor: the real-time rig's loop latency with and without
//     hil monitor attached, alternating in the same run.
// Targets (reported, met or not): rig p99 <= 2x the raw ring's p99; zero
// deadline misses at 1 kHz; lockstep >= 10x real time; the monitor's p99
// cost <= 5 %; bench_sim's passive and open-loop paper runs >= 2000x.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef HIL_SOURCE_DIR
#define HIL_SOURCE_DIR "."
#endif

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path self_dir() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : p.parent_path();
}

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Runs `args` with stdout+stderr into `log`. @return exit code (128+N on signal N)
int run(const std::vector<std::string>& args, const fs::path& log, bool echo) {
  if (echo) {
    std::string line = " ";
    for (const auto& a : args) line += " " + a;
    std::cout << line << "\n" << std::flush;
  }
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot execute %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  if (fd >= 0) ::close(fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
}

std::optional<json> read_json(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return std::nullopt;
  try {
    return json::parse(f);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string tail(const fs::path& log, std::size_t lines = 15) {
  std::ifstream f(log);
  std::vector<std::string> all;
  std::string l;
  while (std::getline(f, l)) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "    " + all[i] + "\n";
  return out;
}

/// The benchmark `name` in a Google Benchmark JSON (its full name carries
/// suffixes: "BM_x/hops:4/waitset/iterations:1000/manual_time").
const json* find_benchmark(const json& j, const std::string& name) {
  if (!j.contains("benchmarks")) return nullptr;
  for (const auto& b : j["benchmarks"]) {
    const std::string n = b.value("name", "");
    if (n == name || n.rfind(name + "/", 0) == 0) return &b;
  }
  return nullptr;
}

double num(const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0; }

/// `v` with `prec` decimals; prec < 0: %g.
std::string fmt(int prec, double v) {
  char b[64];
  if (prec < 0) {
    std::snprintf(b, sizeof b, "%g", v);
  } else {
    std::snprintf(b, sizeof b, "%.*f", prec, v);
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"hil bench: benchmarks and the rig's timing against raw Fast DDS, measured in the same run"};
  std::string out_path;
  double duration_s = 60.0;
  double raw_duration_s = 20.0;
  std::string rt_rig = std::string(HIL_SOURCE_DIR) + "/configs/rigs/realtime.yaml";
  std::string ls_rig = std::string(HIL_SOURCE_DIR) + "/configs/rigs/default.yaml";
  std::vector<std::string> sets;
  int domain = -1;
  bool no_google = false, no_raw = false, no_realtime = false, no_lockstep = false, collect = false;
  int sim_repetitions = 5;
  std::string work_dir;
  cli.add_option("--out,-o", out_path, "JSON with every figure");
  cli.add_option("--duration", duration_s, "seconds of the real-time rig run (b)")->capture_default_str();
  cli.add_option("--raw-duration", raw_duration_s, "seconds of each raw ring benchmark (a)")->capture_default_str();
  int raw_fifo = 50;
  cli.add_option("--raw-fifo-priority", raw_fifo,
                 "SCHED_FIFO priority of the raw ring's cyclic threads (a); default: configs/rigs/realtime.yaml's "
                 "realtime.sched_fifo_priority, so both run with the same scheduling (0: normal)")
      ->capture_default_str();
  cli.add_option("--realtime-rig", rt_rig, "rig file of (b)")->capture_default_str();
  cli.add_option("--lockstep-rig", ls_rig, "rig file of (c)")->capture_default_str();
  cli.add_option("--set", sets, "forwarded to both rig runs (e.g. --set transport.transport=shm)");
  cli.add_option("--domain", domain, "DDS domain of the rig runs and the raw ring (default: the rigs' own, ring 231)");
  bool no_monitor = false;
  int monitor_cycles = 3;
  cli.add_flag("--no-monitor", no_monitor, "skip (d), the monitor's cost (bench_monitor)");
  cli.add_option("--monitor-cycles", monitor_cycles, "(d): off/on pairs of bench_monitor")->capture_default_str();
  double monitor_phase_s = 6.0;
  cli.add_option("--monitor-phase-s", monitor_phase_s, "(d): seconds of each phase")->capture_default_str();
  cli.add_flag("--no-google", no_google, "skip the Google Benchmark programs (bench_sim, bench_fuzzy, ...)");
  cli.add_option("--sim-repetitions", sim_repetitions,
                 "bench_sim's repetitions: its figures and issue 2's targets are their median (one 0.5 s sample "
                 "moves by several % on a shared machine)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  std::string google_filter;
  cli.add_option("--google-filter", google_filter,
                 "only the Google Benchmark benchmarks matching this regex (--benchmark_filter of each program; a "
                 "program with none is skipped)");
  double google_min_time_s = 0.0;
  cli.add_option("--google-min-time", google_min_time_s,
                 "seconds each Google Benchmark sample runs at least (--benchmark_min_time; default the library's 0.5)")
      ->check(CLI::PositiveNumber);
  cli.add_flag("--no-raw", no_raw, "skip (a)");
  cli.add_flag("--no-realtime", no_realtime, "skip (b)");
  cli.add_flag("--no-lockstep", no_lockstep, "skip (c)");
  cli.add_flag("--collect", collect, "(b) with the launcher's RunCollector (rows and metrics; more load)");
  cli.add_option("--work-dir", work_dir, "where the logs and intermediate JSON go (default: a temporary directory)");
  CLI11_PARSE(cli, argc, argv);

  const fs::path bin = self_dir();
  const fs::path work = work_dir.empty() ? fs::temp_directory_path() / ("hil_bench_" + std::to_string(::getpid()))
                                         : fs::path(work_dir);
  fs::create_directories(work);
  utsname u{};
  ::uname(&u);
  json result;
  result["machine"] = {{"cpus", std::thread::hardware_concurrency()},
                       {"kernel", std::string(u.release)},
                       {"loadavg_before", loadavg()}};
  std::cout << "hil bench: " << std::thread::hardware_concurrency() << " CPUs, load " << loadavg() << "; logs in "
            << work.string() << "\n";
  std::vector<std::string> rig_sets;
  for (const auto& s : sets) rig_sets.insert(rig_sets.end(), {"--set", s});
  if (domain >= 0) rig_sets.insert(rig_sets.end(), {"--set", "domain_id=" + std::to_string(domain)});
  int failures = 0;

  json sim_targets = json::object();
  // ---- 1. Google Benchmark programs -----------------------------------------------
  if (!no_google) {
    json g = json::object();
    std::vector<fs::path> programs;
    for (const auto& e : fs::directory_iterator(bin)) {
      const std::string n = e.path().filename().string();
      // bench_dds and bench_monitor are not Google Benchmark programs: (a) and (d) run them.
      if (n.rfind("bench_", 0) == 0 && n != "bench_dds" && n != "bench_monitor" && ::access(e.path().c_str(), X_OK) == 0) programs.push_back(e.path());
    }
    std::sort(programs.begin(), programs.end());
    for (const auto& p : programs) {
      const std::string n = p.filename().string();
      std::cout << "\n== " << n << " ==\n";
      const fs::path js = work / (n + ".json");
      std::vector<std::string> args = {p.string(), "--benchmark_format=console", "--benchmark_out_format=json",
                                       "--benchmark_out=" + js.string()};
      const bool repeated = n == "bench_sim" && sim_repetitions > 1;
      if (repeated) {
        // Every repetition in the JSON, the aggregates on the console.
        args.insert(args.end(), {"--benchmark_repetitions=" + std::to_string(sim_repetitions),
                                 "--benchmark_display_aggregates_only=true"});
      }
      if (!google_filter.empty()) args.push_back("--benchmark_filter=" + google_filter);
      if (google_min_time_s > 0.0) {
        std::ostringstream min_time;  // not std::to_string: its fixed 6 decimals turn 1e-7 into 0
        min_time << google_min_time_s;
        args.push_back("--benchmark_min_time=" + min_time.str());
      }
      const int rc = run(args, work / (n + ".log"), true);
      const auto j = read_json(js);
      if (rc == 0 && !j && !google_filter.empty() &&
          tail(work / (n + ".log")).find("Failed to match any benchmarks") != std::string::npos) {
        std::cout << "  no benchmark of " << n << " matches --google-filter\n";
        continue;
      }
      if (rc != 0 || !j) {
        ++failures;
        std::cout << "  " << n << " failed (exit " << rc << "):\n" << tail(work / (n + ".log"));
        continue;
      }
      g[n] = *j;
      // With repetitions: each benchmark's median, and the range of its repetitions.
      std::map<std::string, std::pair<double, double>> rt_range;
      for (const auto& b : (*j)["benchmarks"]) {
        if (!repeated || b.value("run_type", "") != "iteration" || !b.contains("rt_factor")) continue;
        const double v = num(b, "rt_factor");
        auto [it, fresh] = rt_range.try_emplace(b.value("run_name", ""), v, v);
        if (!fresh) it->second = {std::min(it->second.first, v), std::max(it->second.second, v)};
      }
      for (const auto& b : (*j)["benchmarks"]) {
        if (repeated && b.value("aggregate_name", "") != "median") continue;
        const std::string name = repeated ? b.value("run_name", "") : b.value("name", "");
        std::cout << "  " << name << (repeated ? " (median of " + std::to_string(sim_repetitions) + ")" : "") << ": "
                  << fmt(-1, num(b, "real_time")) << " " << b.value("time_unit", "");
        for (const char* c : {"rt_factor", "steps_per_s", "items_per_second"}) {
          if (b.contains(c)) std::cout << ", " << c << " " << fmt(-1, num(b, c));
        }
        const auto range = rt_range.find(name);
        if (range != rt_range.end()) {
          std::cout << " (repetitions " << fmt(-1, range->second.first) << " .. " << fmt(-1, range->second.second) << ")";
        }
        std::cout << "\n";
        // Issue 2's target: the 7 s paper scenario passive and open loop at >= 2000x real time.
        if (n == "bench_sim" && (name == "BM_Paper7s_Passive" || name == "BM_Paper7s_OpenLoopActuator")) {
          const double rtf = num(b, "rt_factor");
          json t = {{"value", rtf}, {"target", 2000.0}, {"met", rtf >= 2000.0}, {"repetitions", repeated ? sim_repetitions : 1}};
          if (range != rt_range.end()) {
            t["min"] = range->second.first;
            t["max"] = range->second.second;
          }
          sim_targets[name == "BM_Paper7s_Passive" ? "sim_passive_ge_2000x_real_time" : "sim_open_loop_ge_2000x_real_time"] = t;
        }
      }
    }
    result["google_benchmark"] = g;
  }

  // ---- 2. (a) the raw Fast DDS ring -------------------------------------------------
  std::optional<double> raw_p99_us;
  std::optional<double> pipe_over_period;  // the OS floor of (b)'s cycles over one period
  double dds_ceiling_per_s = 0.0;          // the best raw 4-hop ring, back to back
  if (!no_raw) {
    std::cout << "\n== (a) raw Fast DDS ring, 4 hops, 1 kHz, " << raw_duration_s << " s each, SCHED_FIFO " << raw_fifo
              << " ==\n";
    const fs::path js = work / "bench_dds.json";
    std::vector<std::string> args = {(bin / "bench_dds").string(), "--hil_duration_s=" + fmt(-1, raw_duration_s),
                                     "--benchmark_filter=hops:4", "--benchmark_format=console",
                                     "--benchmark_out_format=json", "--benchmark_out=" + js.string()};
    if (domain >= 0) args.push_back("--hil_domain=" + std::to_string(domain));
    args.push_back("--hil_fifo_priority=" + std::to_string(raw_fifo));
    const int rc = run(args, work / "bench_dds.log", true);
    const auto j = read_json(js);
    if (rc != 0 || !j) {
      ++failures;
      std::cout << "  bench_dds failed (exit " << rc << "):\n" << tail(work / "bench_dds.log");
    } else {
      json raw = json::object();
      for (const char* name : {"BM_RawDdsRing/hops:4/waitset", "BM_RawDdsRing/hops:4/listener", "BM_PipeRing/hops:4"}) {
        const json* b = find_benchmark(*j, name);
        if (b == nullptr) continue;
        raw[name] = {{"p50_us", num(*b, "p50_us")}, {"p90_us", num(*b, "p90_us")}, {"p99_us", num(*b, "p99_us")},
                     {"max_us", num(*b, "max_us")}, {"samples", num(*b, "samples")}, {"timeouts", num(*b, "timeouts")},
                     {"over_period", num(*b, "over_period")}};
        std::cout << "  " << name << ": p50 " << fmt(0, num(*b, "p50_us"))
                  << " us, p99 " << fmt(0, num(*b, "p99_us")) << " us, max " << fmt(0, num(*b, "max_us"))
                  << " us (" << num(*b, "samples") << " round trips, " << num(*b, "over_period")
                  << " over one period, " << num(*b, "timeouts") << " timeouts)\n";
      }
      raw["fifo_priority"] = raw_fifo;
      raw["duration_s"] = raw_duration_s;
      if (raw.contains("BM_RawDdsRing/hops:4/waitset")) raw_p99_us = raw["BM_RawDdsRing/hops:4/waitset"]["p99_us"].get<double>();
      if (raw.contains("BM_PipeRing/hops:4")) pipe_over_period = raw["BM_PipeRing/hops:4"]["over_period"].get<double>();
      result["raw_ring"] = raw;
      result["raw_ring_google_benchmark"] = *j;
    }
    // The same rings back to back (the next round trip as soon as one is
    // back): the most round trips a second any 4-hop lockstep loop can make
    // here, with this middleware and with none (pipes).
    std::cout << "  back to back (the ceiling of a 4-hop lockstep loop), RELIABLE as the rig, then BEST_EFFORT:\n";
    json ceiling = json::object();
    for (const bool best_effort : {false, true}) {
      const std::string tag = best_effort ? "best_effort" : "reliable";
      const fs::path bjs = work / ("bench_dds_back_to_back_" + tag + ".json");
      std::vector<std::string> bargs = {(bin / "bench_dds").string(), "--hil_duration_s=0.25", "--hil_rate_hz=20000",
                                        best_effort ? "--benchmark_filter=RawDdsRing/hops:4" : "--benchmark_filter=hops:4",
                                        "--benchmark_format=console", "--benchmark_out_format=json",
                                        "--benchmark_out=" + bjs.string(),
                                        "--hil_fifo_priority=" + std::to_string(raw_fifo),
                                        std::string("--hil_best_effort=") + (best_effort ? "1" : "0")};
      if (domain >= 0) bargs.push_back("--hil_domain=" + std::to_string(domain));
      const int brc = run(bargs, work / ("bench_dds_back_to_back_" + tag + ".log"), true);
      const auto bj = read_json(bjs);
      if (brc != 0 || !bj) {
        ++failures;
        std::cout << "  bench_dds back to back (" << tag << ") failed (exit " << brc << "):\n"
                  << tail(work / ("bench_dds_back_to_back_" + tag + ".log"));
        continue;
      }
      for (const char* name : {"BM_RawDdsRing/hops:4/waitset", "BM_RawDdsRing/hops:4/listener", "BM_PipeRing/hops:4"}) {
        const json* b = find_benchmark(*bj, name);
        if (b == nullptr || num(*b, "p50_us") <= 0) continue;
        const bool pipe = std::string(name).find("Pipe") != std::string::npos;
        const std::string key = pipe ? std::string(name) : std::string(name) + "/" + tag;
        const double per_s = 1e6 / num(*b, "p50_us");
        ceiling[key] = {{"p50_us", num(*b, "p50_us")}, {"round_trips_per_s", per_s}};
        std::cout << "  " << key << ": p50 " << fmt(0, num(*b, "p50_us")) << " us = " << fmt(0, per_s)
                  << " round trips/s\n";
        if (!pipe) dds_ceiling_per_s = std::max(dds_ceiling_per_s, per_s);
      }
    }
    result["raw_ring_back_to_back"] = ceiling;
  }

  // ---- 3. (b) the rig in real time -----------------------------------------------------
  json targets = json::object();
  if (!no_realtime) {
    std::cout << "\n== (b) the rig in real time: " << rt_rig << ", " << duration_s << " s ==\n";
    const fs::path js = work / "rig_realtime.json";
    std::vector<std::string> args = {(bin / "hil-launch").string(), rt_rig, "--set",
                                     "scenario.duration=" + fmt(-1, duration_s), "--loop-latency", "--metrics",
                                     js.string(), "--progress", "10"};
    if (!collect) args.push_back("--no-collect");
    args.insert(args.end(), rig_sets.begin(), rig_sets.end());
    const int rc = run(args, work / "rig_realtime.log", true);
    const auto j = read_json(js);
    // A degraded run (exit 3: a safe state, frames without a row on a loaded
    // machine) is still a measurement; its result is in the launcher's JSON.
    if ((rc != 0 && rc != 3) || !j || !j->contains("loop_latency_us")) {
      ++failures;
      std::cout << "  the real-time rig run failed (exit " << rc << "):\n" << tail(work / "rig_realtime.log");
    } else {
      const json& lat = (*j)["loop_latency_us"];
      std::uint64_t plant_held = 0;
      for (const auto& p : (*j)["processes"]) {
        if (p.value("name", "") == "plant" && p.contains("held_cycles")) plant_held = p["held_cycles"].get<std::uint64_t>();
      }
      // DDS deadline misses of the run itself (the launcher's counts when the
      // plant ended the run; a deadline keeps counting during the shutdown).
      const std::uint64_t dl_total = j->value("deadline_missed", std::uint64_t{0});
      const std::uint64_t dl = j->value("deadline_missed_until_end_of_run", dl_total);
      // The loop's own deadline at 1 kHz: a command back later than one
      // period, or never, misses the plant's next tick.
      const auto late = lat.value("over_period", std::uint64_t{0});
      const auto unanswered = lat.value("unanswered_frames", std::uint64_t{0});
      json rt = {{"rig", rt_rig},
                 {"duration_s", duration_s},
                 {"loop_latency_us", lat},
                 {"cycles_over_one_period", late},
                 {"frames_unanswered", unanswered},
                 {"dds_deadline_missed_in_run", dl},
                 {"dds_deadline_missed_total_incl_shutdown", dl_total},
                 {"plant_held_cycles", plant_held},
                 {"safe_state_entries", j->value("safe_state_entries", std::uint64_t{0})},
                 {"processes", (*j)["processes"]},
                 {"launcher", *j}};
      std::cout << "  loop latency: p50 " << fmt(0, num(lat, "p50")) << " us, p99 " << fmt(0, num(lat, "p99"))
                << " us, max " << fmt(0, num(lat, "max")) << " us (" << num(lat, "samples") << " cycles)\n"
                << "  cycles over one period: " << late << ", frames never answered: " << unanswered
                << "; DDS deadline misses in the run: " << dl << " (" << dl_total
                << " including the shutdown); plant held cycles: " << plant_held << "; safe state entered "
                << rt["safe_state_entries"] << " times\n";
      if (raw_p99_us && *raw_p99_us > 0) {
        const double ratio = num(lat, "p99") / *raw_p99_us;
        rt["p99_ratio_to_raw_ring"] = ratio;
        std::cout << "  p99 ratio to the raw 4-hop ring (wait-set): " << fmt(2, ratio) << " (target <= 2)\n";
        targets["p99_loop_latency_le_2x_raw"] = {{"value", ratio}, {"target", 2.0}, {"met", ratio <= 2.0}};
      }
      const std::uint64_t misses = late + unanswered + dl;
      targets["zero_deadline_misses"] = {{"value", misses}, {"target", 0}, {"met", misses == 0}};
      if (pipe_over_period) {
        // Same scheduling, no middleware, no computation: what the machine
        // itself loses (round trips over one period in (a)'s run of the pipe ring).
        targets["zero_deadline_misses"]["os_floor_pipe_ring_over_period"] = *pipe_over_period;
        targets["zero_deadline_misses"]["os_floor_seconds"] = raw_duration_s;
      }
      result["rig_realtime"] = rt;
    }
  }

  // ---- 4. (c) lockstep vs hil sim -------------------------------------------------------
  if (!no_lockstep) {
    std::cout << "\n== (c) lockstep rig vs hil sim: " << ls_rig << " ==\n";
    const fs::path ls_json = work / "rig_lockstep.json";
    std::vector<std::string> args = {(bin / "hil-launch").string(), ls_rig, "--metrics", ls_json.string(), "--progress",
                                     "10"};
    args.insert(args.end(), rig_sets.begin(), rig_sets.end());
    const int rc = run(args, work / "rig_lockstep.log", true);
    const auto lj = read_json(ls_json);
    // The scenario file of the rig, for hil sim.
    const fs::path scen_log = work / "scenario.txt";
    std::vector<std::string> pargs = {(bin / "hil-launch").string(), ls_rig, "--print-scenario"};
    pargs.insert(pargs.end(), rig_sets.begin(), rig_sets.end());
    const int prc = run(pargs, scen_log, false);
    std::string scenario;
    std::ifstream(scen_log) >> scenario;
    const fs::path sim_json = work / "sim.json";
    std::vector<std::string> sargs = {(bin / "hil-sim").string(), "--config", scenario, "--metrics", sim_json.string()};
    for (const auto& s : sets) {
      if (s.rfind("scenario.", 0) == 0) sargs.insert(sargs.end(), {"--set", s.substr(9)});
    }
    const int src = prc == 0 ? run(sargs, work / "sim.log", true) : prc;
    const auto sj = read_json(sim_json);
    if (rc != 0 || !lj || src != 0 || !sj) {
      ++failures;
      std::cout << "  failed (hil launch exit " << rc << ", hil sim exit " << src << "):\n"
                << tail(work / "rig_lockstep.log") << tail(work / "sim.log");
    } else {
      const double rig_sps = num(*lj, "steps_per_s");
      const double rig_rtf = num(*lj, "real_time_factor");
      const double sim_rtf = num(*sj, "real_time_factor");
      // hil sim's steps per second: steps / wall = real-time factor x rate.
      const double rate_hz = rig_rtf > 0 ? rig_sps / rig_rtf : 1000.0;
      const double sim_sps = sim_rtf * rate_hz;
      const double ratio = sim_sps > 0 ? rig_sps / sim_sps : 0.0;
      std::cout << "  lockstep rig: " << fmt(0, rig_sps) << " steps/s (" << fmt(2, rig_rtf)
                << "x real time); hil sim: " << fmt(0, sim_sps) << " steps/s (" << fmt(1, sim_rtf)
                << "x real time); ratio rig / sim " << fmt(4, ratio) << "\n";
      result["lockstep"] = {{"rig", ls_rig},         {"scenario", scenario},   {"rig_steps_per_s", rig_sps},
                            {"rig_real_time_factor", rig_rtf}, {"sim_steps_per_s", sim_sps},
                            {"sim_real_time_factor", sim_rtf}, {"ratio_rig_to_sim", ratio}, {"launcher", *lj}};
      targets["lockstep_ge_10x_real_time"] = {{"value", rig_rtf}, {"target", 10.0}, {"met", rig_rtf >= 10.0}};
      if (dds_ceiling_per_s > 0) {
        // A lockstep step needs at least one trip round the 4-hop ring.
        const double ceiling_rtf = dds_ceiling_per_s / rate_hz;
        std::cout << "  ceiling: the raw 4-hop Fast DDS ring back to back makes " << fmt(0, dds_ceiling_per_s)
                  << " round trips/s = " << fmt(2, ceiling_rtf) << "x real time at " << fmt(0, rate_hz)
                  << " Hz; the rig reaches " << fmt(0, 100.0 * rig_rtf / ceiling_rtf) << " % of it\n";
        targets["lockstep_ge_10x_real_time"]["raw_ring_ceiling_real_time_factor"] = ceiling_rtf;
      }
    }
  }

  // ---- 5. (d) the monitor's own cost ------------------------------------------------
  if (!no_monitor) {
    std::cout << "\n== (d) hil monitor's cost: the real-time rig's loop latency with and without it attached ==\n";
    const fs::path js = work / "bench_monitor.json";
    // The rig's cyclic and DDS threads as (a)'s ring and the real-time rig of (b) run them.
    std::vector<std::string> args = {(bin / "bench_monitor").string(), "--out", js.string(), "--cycles",
                                     std::to_string(monitor_cycles), "--phase-s", fmt(-1, monitor_phase_s),
                                     "--set", "realtime.sched_fifo_priority=" + std::to_string(raw_fifo)};
    if (domain >= 0) args.insert(args.end(), {"--domain", std::to_string(domain)});
    const int rc = run(args, work / "bench_monitor.log", true);
    const auto j = read_json(js);
    if (rc != 0 || !j) {
      ++failures;
      std::cout << "  bench_monitor failed (exit " << rc << "):\n" << tail(work / "bench_monitor.log");
    } else {
      const double inc = num(*j, "p99_increase_percent");
      std::cout << "  loop p99 without " << fmt(0, num((*j)["without"], "p99_us")) << " us, with "
                << fmt(0, num((*j)["with"], "p99_us")) << " us: " << fmt(1, inc) << " % (p50 "
                << fmt(1, num(*j, "p50_increase_percent")) << " %); the monitor's CPU "
                << fmt(1, num(*j, "monitor_cpu_percent")) << " %\n";
      result["monitor_cost"] = *j;
      targets["monitor_p99_increase_le_5_percent"] = {{"value", inc}, {"target", 5.0}, {"met", inc <= 5.0}};
    }
  }

  for (const auto& [name, t] : sim_targets.items()) targets[name] = t;
  result["targets"] = targets;
  result["machine"]["loadavg_after"] = loadavg();
  std::cout << "\n== targets ==\n";
  for (const auto& [name, t] : targets.items()) {
    std::cout << "  " << name << ": " << t["value"] << " (target " << t["target"] << "): "
              << (t["met"].get<bool>() ? "met" : "NOT met");
    if (t.contains("min")) {
      std::cout << "; median of " << t["repetitions"] << " repetitions, " << fmt(-1, t["min"].get<double>()) << " .. "
                << fmt(-1, t["max"].get<double>());
    }
    if (t.contains("os_floor_pipe_ring_over_period")) {
      std::cout << "; OS floor: the pipe ring had " << t["os_floor_pipe_ring_over_period"] << " round trips over one period in "
                << t["os_floor_seconds"] << " s";
    }
    if (t.contains("raw_ring_ceiling_real_time_factor")) {
      std::cout << "; ceiling of the raw 4-hop Fast DDS ring: " << fmt(2, t["raw_ring_ceiling_real_time_factor"].get<double>())
                << "x";
    }
    std::cout << "\n";
  }
  std::cout << "load average after: " << loadavg() << "\n";
  if (!out_path.empty()) {
    if (fs::path(out_path).has_parent_path()) fs::create_directories(fs::path(out_path).parent_path());
    std::ofstream(out_path) << result.dump(2) << "\n";
    std::cout << "wrote " << out_path << "\n";
  }
  if (work_dir.empty() && failures == 0) fs::remove_all(work);
  return failures == 0 ? 0 : 1;
}
