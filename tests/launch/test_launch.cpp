// hil launch end to end: a lockstep rig equals hil sim bit for bit; Ctrl-C,
// a killed child and failing processes stop everything, name the culprit and
// leave nothing in /dev/shm; restart policies; the deploy/ rig layouts run;
// every binary answers --help.
#include <algorithm>
#include <map>
#include <set>
#include <thread>
#include <tuple>
#include <nlohmann/json.hpp>

#include "fifo_hold.h"
#include "launch_util.h"

namespace hil::launch::test {
namespace {

const std::string kDefaultRig = src("configs/rigs/default.yaml");

std::vector<std::string> launch(const std::string& rig, int domain, std::vector<std::string> extra) {
  std::vector<std::string> a = {bin("hil-launch"), rig, "--set", "domain_id=" + std::to_string(domain)};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

/// dir/rig.yaml: the default rig (its scenario by absolute path) recording
/// to dir/session.db3, with `more` lines of the record block; its text.
std::string recording_rig(const fs::path& dir, const std::string& more) {
  std::string text = read_file(kDefaultRig);
  const std::string from = "scenario: ../scenarios/paper_road1.yaml";
  EXPECT_NE(text.find(from), std::string::npos) << "the default rig's scenario line changed";
  if (text.find(from) != std::string::npos) {
    text.replace(text.find(from), from.size(), "scenario: " + src("configs/scenarios/paper_road1.yaml"));
  }
  text += "\nrecord:\n  enabled: true\n  file: " + (dir / "session.db3").string() + "\n" + more;
  write_file(dir / "rig.yaml", text);
  return text;
}

nlohmann::json load_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

TEST(Launch, LockstepRunEqualsHilSim) {
  ShmWatch shm({200});
  const auto dir = temp_dir("lockstep");
  const auto r = run(launch(kDefaultRig, 200,
                            {"--set", "scenario.duration=1", "--out", (dir / "rig.csv").string(), "--metrics",
                             (dir / "rig.json").string()}),
                     dir / "launch.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rows: 1000 of 1000 collected (0 incomplete)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[plant]"), std::string::npos) << "children's lines are prefixed";

  const auto scenario = run({bin("hil-launch"), kDefaultRig, "--print-scenario"}, dir / "scenario.log");
  ASSERT_EQ(scenario.code, 0) << scenario.output;
  const std::string path = scenario.output.substr(0, scenario.output.find('\n'));
  EXPECT_TRUE(fs::is_regular_file(path)) << path;
  const auto s = run({bin("hil-sim"), "--config", path, "--set", "duration=1", "--out", (dir / "sim.csv").string(),
                      "--metrics", (dir / "sim.json").string()},
                     dir / "sim.log");
  ASSERT_EQ(s.code, 0) << s.output;

  // Bit for bit: both files are written by RunCsvWriter with 17 significant digits.
  const std::string rig_csv = read_file(dir / "rig.csv");
  const std::string sim_csv = read_file(dir / "sim.csv");
  EXPECT_GT(rig_csv.size(), 1000U);
  EXPECT_TRUE(rig_csv == sim_csv) << "hil launch --out differs from hil sim --out";
  const auto rj = load_json(dir / "rig.json");
  const auto sj = load_json(dir / "sim.json");
  EXPECT_EQ(rj["metrics"], sj["metrics"]);
  EXPECT_EQ(rj["label"], sj["label"]);
  EXPECT_EQ(rj["steps"], sj["steps"]);
  EXPECT_EQ(rj["scenario"], sj["scenario"]);
  EXPECT_EQ(rj["controller_mode"], sj["controller_mode"]);
  EXPECT_EQ(rj["result"], "ok");
  EXPECT_EQ(rj["processes"].size(), 5U);
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Launch, SigintStopsEveryChild) {
  ShmWatch shm({201});
  const auto dir = temp_dir("sigint");
  Process p(launch(kDefaultRig, 201, {"--set", "scenario.duration=60", "--progress", "0.5"}), dir / "launch.log");
  // Mid-run: the collector has rows.
  ASSERT_TRUE(p.wait_for_output("progress: step", 60s)) << p.output();
  const auto pids = started_pids(p.output());
  ASSERT_EQ(pids.size(), 5U) << p.output();
  p.signal(SIGINT);
  const int code = p.wait(30s);
  const std::string out = p.output();
  EXPECT_EQ(code, 130) << out;  // 128 + SIGINT, documented in hil launch --help
  EXPECT_NE(out.find("result: interrupted"), std::string::npos) << out;
  for (const pid_t pid : pids) EXPECT_FALSE(alive(pid)) << "child " << pid << " survived";
  EXPECT_EQ(out.find("did not stop"), std::string::npos) << "every child stopped on SIGTERM: " << out;
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Launch, KilledChildIsNamedAndSwept) {
  ShmWatch shm({202});
  const auto dir = temp_dir("killed");
  Process p(launch(kDefaultRig, 202, {"--set", "scenario.duration=60", "--progress", "0.5"}), dir / "launch.log");
  ASSERT_TRUE(p.wait_for_output("progress: step", 60s)) << p.output();
  // The ingest process: SIGKILL, no chance to clean up its /dev/shm files.
  const pid_t ingest = started_pid(p.output(), "ingest");
  ASSERT_GT(ingest, 0) << p.output();
  ::kill(ingest, SIGKILL);
  const int code = p.wait(30s);
  const std::string out = p.output();
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("process 'ingest' failed (signal 9"), std::string::npos) << out;
  for (const pid_t pid : started_pids(out)) EXPECT_FALSE(alive(pid)) << pid;
  EXPECT_EQ(join(shm.orphans()), "") << "left by the killed child\n" << out;
  fs::remove_all(dir);
}

/// A rig file whose processes are the given YAML lines.
fs::path write_rig(const fs::path& dir, const std::string& processes) {
  const fs::path p = dir / "rig.yaml";
  std::ofstream(p) << "name: test\nscenario: " << src("configs/scenarios/paper_road1.yaml")
                   << "\nmode: lockstep\ntiming: {match_timeout_s: 5}\nprocesses:\n"
                   << processes;
  return p;
}

TEST(Launch, OnFailureRestartsUpToMax) {
  ShmWatch shm({203});
  const auto dir = temp_dir("restart");
  const std::string marker = (dir / "marker").string();
  // `flaky` fails once, then succeeds; `ingest` (a real service, with a bad
  // option) fails every time: restarted twice, then the launcher gives up.
  const auto rig = write_rig(
      dir, "  flaky: {executable: /bin/sh, args: [-c, 'test -f " + marker + " || { touch " + marker +
               "; exit 3; }'], restart: on_failure, max_restarts: 2}\n");
  const auto ok = run({bin("hil-launch"), rig.string(), "--set", "domain_id=203", "--no-collect"}, dir / "ok.log");
  // It ran to the end, but not as configured: degraded, with the reason (verdict.h).
  EXPECT_EQ(ok.code, 3) << ok.output;
  EXPECT_NE(ok.output.find("result: degraded"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("1 process restart"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("flaky failed (exit 3): restart 1/2"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("restarted flaky"), std::string::npos) << ok.output;

  const auto rig2 = write_rig(dir, "  ingest: {executable: hil-ingest, args: [--no-such-option], restart: on_failure, "
                                   "max_restarts: 2}\n");
  const auto bad = run({bin("hil-launch"), rig2.string(), "--set", "domain_id=203", "--no-collect"}, dir / "bad.log");
  EXPECT_EQ(bad.code, 1) << bad.output;
  EXPECT_NE(bad.output.find("restart 1/2"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("restart 2/2"), std::string::npos) << bad.output;
  EXPECT_EQ(bad.output.find("restart 3/2"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("process 'ingest' failed (exit 2) after 2 restarts"), std::string::npos) << bad.output;
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Launch, NeverRestartFailsNamingIt) {
  ShmWatch shm({204});
  const auto dir = temp_dir("never");
  const auto rig = write_rig(dir,
                             "  sleeper: {executable: /bin/sleep, args: ['30'], restart: never}\n"
                             "  broken: {executable: /bin/sh, args: [-c, 'sleep 0.5; exit 4'], restart: never}\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run({bin("hil-launch"), rig.string(), "--set", "domain_id=204", "--no-collect", "--grace", "2"},
                     dir / "launch.log");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("process 'broken' failed (exit 4) (restart: never)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sleeper stopped"), std::string::npos) << r.output;
  EXPECT_LT(took, 15.0) << "the other process was not stopped";
  for (const pid_t pid : started_pids(r.output)) EXPECT_FALSE(alive(pid)) << pid;
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Launch, ConfigurationErrorsNameTheKeyAndStartNothing) {
  const auto dir = temp_dir("config");
  const auto rig = write_rig(dir, "  ghost: {executable: hil-no-such-service}\n");
  const auto r = run({bin("hil-launch"), rig.string()}, dir / "launch.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("processes.ghost.executable"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("started"), std::string::npos) << r.output;
  const auto r2 = run({bin("hil-launch"), kDefaultRig, "--set", "timing.no_such_key=1"}, dir / "launch2.log");
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("timing.no_such_key"), std::string::npos) << r2.output;
  fs::remove_all(dir);
}

TEST(Deploy, SingleHostRig) {
  ShmWatch shm({209});
  const auto dir = temp_dir("single_host");
  const auto r = run(launch(src("deploy/rigs/single_host.yaml"), 209,
                            {"--set", "scenario.duration=0.5", "--metrics", (dir / "m.json").string()}),
                     dir / "launch.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(load_json(dir / "m.json")["steps"], 500);
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Deploy, MultiHostUdpRigOnLoopback) {
  ShmWatch shm({210});
  const auto dir = temp_dir("multi_host");
  const auto r = run(launch(src("deploy/rigs/multi_host_udp.yaml"), 210,
                            {"--set", "scenario.duration=0.5", "--set", "transport.discovery_servers=[127.0.0.1:11830]",
                             "--metrics", (dir / "m.json").string()}),
                     dir / "launch.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(load_json(dir / "m.json")["steps"], 500);
  EXPECT_NE(r.output.find("discovery server 0 listening on 127.0.0.1:11830"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("discovery_server stopped"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("still running"), std::string::npos) << "the server is stopped at once, no grace: " << r.output;
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Binaries, EveryOneAnswersHelp) {
  const auto dir = temp_dir("help");
  std::vector<std::string> names = {"hil",        "hil-launch",           "hil-bench",
                                    "hil-sim",    "hil-bridge",           "hil-daq-standin",
                                    "hil-plant",  "hil-ingest",           "hil-force-controller",
                                    "hil-valve-controller", "hil-tuner",  "bench_dds"};
  // And whatever else of ours is built (hil-*, bench_*).
  for (const auto& e : fs::directory_iterator(HIL_BIN_DIR)) {
    const std::string n = e.path().filename().string();
    if ((n.rfind("hil-", 0) == 0 || n.rfind("bench_", 0) == 0) &&
        std::find(names.begin(), names.end(), n) == names.end()) {
      names.push_back(n);
    }
  }
  for (const auto& n : names) {
    if (!fs::exists(bin(n))) {
      ADD_FAILURE() << n << " is not built";
      continue;
    }
    const auto r = run({bin(n), "--help"}, dir / (n + ".log"), 20s);
    EXPECT_EQ(r.code, 0) << n << " --help:\n" << r.output;
    EXPECT_GT(r.output.size(), 40U) << n << " --help printed nothing useful:\n" << r.output;
  }
  fs::remove_all(dir);
}

// A rig file's `record:` block: hil launch runs hil-record as process
// "recorder", every writer waits for it, and the session it leaves holds the
// whole run: exported, its run CSV is byte for byte the launcher's --out.
TEST(Launch, RecordBlockRecordsTheRun) {
  ShmWatch shm({212});
  const auto dir = temp_dir("record");
  const std::string text = recording_rig(dir, "  exclude: [health]\n");

  const auto r = run(launch((dir / "rig.yaml").string(), 212,
                            {"--set", "scenario.duration=0.5", "--out", (dir / "rig.csv").string()}),
                     dir / "launch.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[recorder]"), std::string::npos) << "the recorder runs as a rig process";
  EXPECT_NE(r.output.find("rows: 500 of 500 collected"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(dir / "session.db3")) << r.output;

  const auto info = run({bin("hil-bag"), "info", (dir / "session.db3").string(), "--json"}, dir / "info.log");
  ASSERT_EQ(info.code, 0) << info.output;
  const auto j = nlohmann::json::parse(info.output.substr(info.output.find('{')));
  EXPECT_TRUE(j["finalized"].get<bool>());
  EXPECT_EQ(j["lost"].get<std::uint64_t>(), 0U);
  for (const auto& t : j["topics"]) {
    EXPECT_NE(t["name"], "hil/health") << "excluded by record.exclude";
    if (t["name"] == "hil/sensor_frame" || t["name"] == "hil/valve_command") {
      EXPECT_EQ(t["count"].get<std::uint64_t>(), 500U) << t["name"];
    }
  }
  const auto exp = run({bin("hil-bag"), "export", (dir / "session.db3").string(), "--csv", (dir / "csv").string(),
                        "--run-only"},
                       dir / "export.log");
  ASSERT_EQ(exp.code, 0) << exp.output;
  const std::string ours = read_file(dir / "csv" / "run.csv");
  EXPECT_EQ(std::count(ours.begin(), ours.end(), '\n'), 501);
  EXPECT_TRUE(ours == read_file(dir / "rig.csv")) << "the session's run CSV differs from hil launch --out";

  // A bad key in the block: a configuration error naming it, nothing started.
  write_file(dir / "bad.yaml", text + "  flush_msec: 5\n");
  const auto bad = run(launch((dir / "bad.yaml").string(), 212, {}), dir / "bad.log");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("record.flush_msec"), std::string::npos) << bad.output;
  EXPECT_EQ(bad.output.find("started"), std::string::npos) << bad.output;
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

/// Issue 20, case 10: an observer's death does not stop the rig. SIGKILL of
/// the recorder mid-run: every row is still collected, the result is
/// degraded naming the recorder (exit 3), and the session it left opens
/// (unfinalized) with what it had recorded.
TEST(Launch, KilledRecorderLeavesTheRigRunning) {
  ShmWatch shm({214});
  const auto dir = temp_dir("killed_recorder");
  (void)recording_rig(dir, "");
  Process p(launch((dir / "rig.yaml").string(), 214,
                   {"--set", "scenario.duration=4", "--progress", "0.3", "--out", (dir / "rig.csv").string()}),
            dir / "launch.log");
  ASSERT_TRUE(p.wait_for_output("progress: step", 60s)) << p.output();
  const pid_t recorder = started_pid(p.output(), "recorder");
  ASSERT_GT(recorder, 0) << p.output();
  ::kill(recorder, SIGKILL);
  const int code = p.wait(120s);
  const std::string out = p.output();
  EXPECT_EQ(code, 3) << out;
  EXPECT_NE(out.find("observer process 'recorder' failed (signal 9"), std::string::npos) << out;
  EXPECT_NE(out.find("rows: 4000 of 4000 collected"), std::string::npos) << "the rig ran to the end\n" << out;
  EXPECT_NE(out.find("result: degraded"), std::string::npos) << out;
  for (const pid_t pid : started_pids(out)) EXPECT_FALSE(alive(pid)) << pid;
  const auto info = run({bin("hil-bag"), "info", (dir / "session.db3").string(), "--json"}, dir / "info.log");
  ASSERT_EQ(info.code, 0) << info.output;
  const auto j = nlohmann::json::parse(info.output.substr(info.output.find('{')));
  EXPECT_FALSE(j["finalized"].get<bool>());
  EXPECT_GT(j["messages"].get<std::uint64_t>(), 0U) << info.output;
  EXPECT_EQ(join(shm.orphans()), "") << "left by the killed recorder\n" << out;
  fs::remove_all(dir);
}

/// The times (first CSV column, 1 ms steps from 0) a run CSV lacks, as "t0..t1" ranges.
std::string missing_times(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  long expect = 0;
  std::string out;
  while (std::getline(f, line)) {
    const long ms = std::lround(std::stod(line.substr(0, line.find(','))) * 1000.0);
    if (ms > expect) out += std::to_string(expect) + ".." + std::to_string(ms - 1) + " ms ";
    expect = ms + 1;
  }
  return out + "(last row " + std::to_string(expect - 1) + " ms)";
}

/// Issue 20, case 5: a reader that matched every rig writer and then never
/// acknowledges (a reliable hil-monitor, SIGSTOPped once the rig runs: it
/// stands for any participant outside the rig) holds nobody's shutdown. Before,
/// every process waited out its 2 s acknowledgement budget on every writer
/// (the plant 4.5 s) and said so, and now and then one hung in Fast DDS's
/// teardown until SIGKILL; now each waits only for the rig's observers'
/// receipts, which the collector and the recorder still give (every row, the
/// session complete to the last frame), and a hung teardown ends itself
/// (hil::app::ExitDeadline).
TEST(Launch, ForeignReaderDoesNotHoldTheShutdown) {
  ShmWatch shm({219});
  const auto dir = temp_dir("foreign_reader");
  (void)recording_rig(dir, "");
  Process p(launch((dir / "rig.yaml").string(), 219,
                   {"--set", "scenario.duration=5", "--progress", "0.05", "--out", (dir / "rig.csv").string()}),
            dir / "launch.log");
  ASSERT_TRUE(p.wait_for_output("progress: step", 60s)) << p.output();
  // The foreign reader joins the running rig (before it, it would fill the
  // writers' expected reader count: docs/architecture.md, "Shutdown receipts").
  Process monitor({bin("hil-monitor"), "--rig", (dir / "rig.yaml").string(), "--set", "domain_id=219", "--reliable",
                   "--log-level", "warn"},
                  dir / "monitor.log");
  // Stopped in the run's last 200 steps, when every rig writer has long
  // matched it and each still has samples for it to acknowledge: a reliable
  // reader that stops acknowledging can also stall a Fast DDS 2.9.1 writer
  // mid-run (docs/architecture.md, twice in CI when stopped 1.5 s and 1 s
  // before the end), which this test is not about.
  const auto step_of = [](const std::string& out) {
    const auto at = out.rfind("progress: step ");
    return at == std::string::npos ? 0L : std::stol(out.substr(at + 15));
  };
  for (int i = 0; i < 1200 && step_of(p.output()) < 4800 && p.running(); ++i) std::this_thread::sleep_for(50ms);
  monitor.signal(SIGSTOP);
  // Stopped before the end, or the test checks nothing.
  EXPECT_EQ(p.output().find("finished 5000 steps"), std::string::npos) << "stopped after the run\n" << p.output();
  const int code = p.wait(120s);
  monitor.signal(SIGCONT);
  monitor.signal(SIGTERM);
  EXPECT_EQ(monitor.wait(30s), 0) << read_file(dir / "monitor.log");
  const std::string out = p.output();
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("result: ok"), std::string::npos) << out;
  EXPECT_NE(out.find("rows: 5000 of 5000 collected"), std::string::npos) << out << "\nrows missing at t = "
                                                                            << missing_times(dir / "rig.csv");
  EXPECT_EQ(out.find("shutdown budget"), std::string::npos) << "a process waited for the foreign reader\n" << out;
  EXPECT_EQ(out.find("not acknowledged within"), std::string::npos) << out;
  EXPECT_EQ(out.find("SIGKILL"), std::string::npos) << "the launcher had to kill a process\n" << out;
  EXPECT_EQ(out.find("did not stop"), std::string::npos) << out;
  for (const pid_t pid : started_pids(out)) EXPECT_FALSE(alive(pid)) << pid;
  // The recorder got the last frame of every recorded topic of the loop.
  const auto sql = run({"/usr/bin/sqlite3", (dir / "session.db3").string(),
                        "SELECT t.name, MAX(m.frame_seq) FROM messages m JOIN topics t ON t.id = m.topic_id "
                        "WHERE t.name IN ('hil/plant_truth','hil/plant_state','hil/force_demand','hil/valve_command') "
                        "GROUP BY t.name ORDER BY t.name"},
                       dir / "sql.log");
  ASSERT_EQ(sql.code, 0) << sql.output;  // sqlite3: tools/install-deps.sh
  EXPECT_EQ(sql.output, "hil/force_demand|4999\nhil/plant_state|4999\nhil/plant_truth|4999\nhil/valve_command|4999\n");
  EXPECT_EQ(join(shm.orphans()), "") << out;
  fs::remove_all(dir);
}

/// Issue 20, the start phase: a reliable foreign reader (hil monitor) on the
/// domain before the rig starts matches every writer first. The writers
/// count only the readers of the rig's members (participants that publish
/// its RigStatus), so each still waits for the collector's reader: with an
/// observer expected and none there, the writers say so instead of
/// counting the monitor, and every lockstep run with the collector has all
/// its rows (two runs, the monitor attached throughout).
TEST(Launch, ForeignReaderBeforeTheRigCostsNoRow) {
  ShmWatch shm({222});
  const auto dir = temp_dir("foreign_first");
  Process monitor({bin("hil-monitor"), "--rig", kDefaultRig, "--set", "domain_id=222", "--reliable", "--log-level",
                   "warn"},
                  dir / "monitor.log");
  std::this_thread::sleep_for(1500ms);  // it is up (a run that races it would only make the test weaker)
  ASSERT_TRUE(monitor.running()) << read_file(dir / "monitor.log");
  // The property itself: one observer expected, none there but the monitor.
  // Counted, it would complete every writer's expected readers; it is not,
  // so the writers report the missing reader (and the plant, its observer).
  {
    const auto r = run(launch(kDefaultRig, 222,
                              {"--no-collect", "--set", "timing.observers=1", "--set", "timing.match_timeout_s=3",
                               "--set", "scenario.duration=1"}),
                       dir / "unobserved.log");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("[ingest] "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("writer of hil/sensor_frame: 1 of 2 expected readers matched after 3 s"),
              std::string::npos)
        << "the foreign reader was counted as the rig's observer\n" << r.output;
    EXPECT_NE(r.output.find("0 of 1 observer(s)"), std::string::npos) << r.output;
  }
  for (int i = 0; i < 2; ++i) {
    const auto r = run(launch(kDefaultRig, 222,
                              {"--set", "scenario.duration=1", "--out", (dir / ("rig" + std::to_string(i) + ".csv")).string()}),
                       dir / ("launch" + std::to_string(i) + ".log"));
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("rows: 1000 of 1000 collected (0 incomplete)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("result: ok"), std::string::npos) << r.output;
  }
  monitor.signal(SIGTERM);
  EXPECT_EQ(monitor.wait(30s), 0) << read_file(dir / "monitor.log");
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

/// dir/rig.yaml: the real-time rig (its scenario by absolute path) with the
/// force controller's line replaced by `force_line` when given.
void realtime_rig(const fs::path& dir, const std::string& force_line = "") {
  std::string text = read_file(src("configs/rigs/realtime.yaml"));
  const std::string from = "scenario: ../scenarios/paper_road1.yaml";
  ASSERT_NE(text.find(from), std::string::npos) << "the real-time rig's scenario line changed";
  text.replace(text.find(from), from.size(), "scenario: " + src("configs/scenarios/paper_road1.yaml"));
  if (!force_line.empty()) {
    const std::string line =
        "  force_controller: {executable: hil-force-controller, restart: on_failure, max_restarts: 3}";
    ASSERT_NE(text.find(line), std::string::npos) << "the real-time rig's force controller line changed";
    text.replace(text.find(line), line.size(), force_line);
  }
  write_file(dir / "rig.yaml", text);
}

/// Issue 20, case 11: a real-time thread that spins (the force controller's
/// cyclic thread at SCHED_FIFO 50, busy for 3 s from step 1500) is demoted by
/// its process's CPU watchdog within two 0.5 s windows; measured apart (a
/// sampler at SCHED_FIFO 98 reading /proc), no thread of the rig held a CPU
/// at a real-time policy longer than that, the spin itself went on (it
/// ran, now fairly scheduled), and the run ends degraded naming the demotion.
TEST(Launch, SpinningRealtimeThreadIsDemoted) {
  if (!fifo_allowed()) GTEST_SKIP() << "SCHED_FIFO refused here (needs CAP_SYS_NICE / an rtprio limit): not run";
  ShmWatch shm({220});
  const auto dir = temp_dir("spinning_thread");
  realtime_rig(dir,
               "  force_controller: {executable: hil-force-controller, restart: never, "
               "args: [--inject-spin-after-steps, '1500', --inject-spin-s, '3']}");
  FifoHoldSampler sampler;
  Process p(launch((dir / "rig.yaml").string(), 220,
                   {"--set", "scenario.duration=6", "--set", "realtime.cpu_budget_window_s=0.5", "--progress", "0.5"}),
            dir / "launch.log");
  ASSERT_TRUE(p.wait_for_output("started force_controller (pid ", 60s)) << p.output();
  const pid_t force = started_pid(p.output(), "force_controller");
  ASSERT_GT(force, 0) << p.output();
  sampler.watch(force);
  const int code = p.wait(120s);
  sampler.stop();
  const std::string out = p.output();
  ASSERT_TRUE(sampler.sampled_at_fifo());
  EXPECT_EQ(code, 3) << out;
  EXPECT_NE(out.find("result: degraded"), std::string::npos) << out;
  EXPECT_NE(out.find("demoted to SCHED_OTHER"), std::string::npos) << out;
  EXPECT_NE(out.find("process 'force_controller': the CPU watchdog demoted 1 thread(s)"), std::string::npos) << out;
  EXPECT_LE(sampler.longest_hold_s(), 1.5) << sampler.longest_holder() << "\n" << out;
  EXPECT_GE(sampler.ran_s(force, "hil-force-contr"), 1.0) << "the spin ran (demoted, not stopped)";
  for (const pid_t pid : started_pids(out)) EXPECT_FALSE(alive(pid)) << pid;
  EXPECT_EQ(join(shm.orphans()), "") << out;
  fs::remove_all(dir);
}

/// Issue 20, case 11, the stress: a real-time rig on both CPUs of the machine
/// next to two CPU hogs, while a reliable hil-monitor attaches and detaches
/// eight times, then Ctrl-C. No thread of the rig holds a CPU at a real-time
/// policy for longer than two watchdog windows (the sampler above), every
/// process's watchdog ran and reports its largest share, the run ends
/// interrupted (never failed or stalled) and nothing is left behind.
TEST(Launch, ObserversComeAndGoAroundARealtimeRigUnderLoad) {
  if (!fifo_allowed()) GTEST_SKIP() << "SCHED_FIFO refused here (needs CAP_SYS_NICE / an rtprio limit): not run";
  ShmWatch shm({221});
  const auto dir = temp_dir("observers_under_load");
  realtime_rig(dir);
  std::vector<std::unique_ptr<Process>> hogs;
  for (int i = 0; i < 2; ++i) {
    hogs.push_back(std::make_unique<Process>(std::vector<std::string>{"/bin/sh", "-c", "while :; do :; done"},
                                             dir / ("hog" + std::to_string(i) + ".log")));
  }
  FifoHoldSampler sampler;
  Process p(launch((dir / "rig.yaml").string(), 221,
                   {"--set", "scenario.duration=600", "--set", "realtime.cpu_budget_window_s=0.5", "--progress", "0.5"}),
            dir / "launch.log");
  ASSERT_TRUE(p.wait_for_output("progress:", 60s)) << p.output();
  for (const pid_t pid : started_pids(p.output())) sampler.watch(pid);
  int attached = 0;
  for (int i = 0; i < 8 && p.running(); ++i) {
    Process monitor({bin("hil-monitor"), "--rig", (dir / "rig.yaml").string(), "--set", "domain_id=221", "--reliable",
                     "--log-level", "warn"},
                    dir / ("monitor" + std::to_string(i) + ".log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(600 + 80 * i));  // it starts, matches, reads
    monitor.signal(SIGTERM);
    EXPECT_EQ(monitor.wait(30s), 0) << read_file(dir / ("monitor" + std::to_string(i) + ".log"));
    ++attached;
  }
  // Eight attachments whatever the machine's speed: then Ctrl-C ends the run.
  p.signal(SIGINT);
  const int code = p.wait(120s);
  sampler.stop();
  hogs.clear();  // SIGKILL to their process groups
  const std::string out = p.output();
  EXPECT_EQ(attached, 8) << out;
  EXPECT_EQ(code, 130) << "interrupted, nothing failed\n" << out;
  EXPECT_NE(out.find("result: interrupted"), std::string::npos) << out;
  EXPECT_EQ(out.find("timing.stall_timeout_s"), std::string::npos) << out;
  EXPECT_LE(sampler.longest_hold_s(), 1.0) << sampler.longest_holder() << "\n" << out;
  std::size_t reports = 0;
  for (std::size_t at = 0; (at = out.find("CPU watchdog: largest share", at)) != std::string::npos; ++at) ++reports;
  EXPECT_EQ(reports, 5U) << "every rig process ran its watchdog\n" << out;
  for (const pid_t pid : started_pids(out)) EXPECT_FALSE(alive(pid)) << pid;
  EXPECT_EQ(join(shm.orphans()), "") << out;
  fs::remove_all(dir);
}

/// Issue 20, case 4: two rigs on one domain. B starts while A runs: B
/// refuses (exit 1, names A's processes, starts nothing) and A's run is
/// untouched (bit for bit hil sim). Then two launches 0.3 s apart: whichever
/// ends "ok" has exactly hil sim's rows; any other names the second rig.
TEST(Launch, SecondRigOnTheDomainIsRefused) {
  ShmWatch shm({215});
  const auto dir = temp_dir("two_rigs");
  const auto s = run({bin("hil-sim"), "--config", src("configs/scenarios/paper_road1.yaml"), "--set", "duration=2",
                      "--out", (dir / "sim.csv").string()},
                     dir / "sim.log");
  ASSERT_EQ(s.code, 0) << s.output;
  const std::string sim_csv = read_file(dir / "sim.csv");
  auto rig_args = [&](const std::string& name) {
    return launch(kDefaultRig, 215,
                  {"--set", "scenario.duration=2", "--progress", "0.2", "--out", (dir / (name + ".csv")).string()});
  };
  {
    Process a(rig_args("a"), dir / "a.log");
    ASSERT_TRUE(a.wait_for_output("progress: step", 60s)) << a.output();
    const auto b = run(rig_args("b"), dir / "b.log");
    EXPECT_EQ(b.code, 1) << b.output;
    EXPECT_NE(b.output.find("another rig runs on domain 215"), std::string::npos) << b.output;
    EXPECT_NE(b.output.find("' of rig "), std::string::npos) << "names A's processes and rig id\n" << b.output;
    EXPECT_EQ(b.output.find("started plant"), std::string::npos) << "B started nothing\n" << b.output;
    EXPECT_EQ(a.wait(120s), 0) << a.output();
    EXPECT_TRUE(read_file(dir / "a.csv") == sim_csv) << "A's run was disturbed";
  }
  {
    Process a(rig_args("a2"), dir / "a2.log");
    std::this_thread::sleep_for(300ms);
    Process b(rig_args("b2"), dir / "b2.log");
    const int ca = a.wait(120s), cb = b.wait(120s);
    // The property: no "ok" over mixed samples, and the second rig is named.
    // (A run that ends failed for another reason — its collector lagging on
    // this loaded machine while the other launch starts — is not "ok" either.)
    int named = 0;
    for (const auto& [code, name, out] : {std::tuple{ca, std::string("a2"), a.output()}, std::tuple{cb, std::string("b2"), b.output()}}) {
      if (code == 0) {
        EXPECT_TRUE(read_file(dir / (name + ".csv")) == sim_csv) << name << " reported ok with a disturbed run\n" << out;
      } else {
        EXPECT_EQ(code, 1) << out;
      }
      named += out.find("another rig runs on domain 215") != std::string::npos;
    }
    EXPECT_GE(named, 1) << "two rigs ran on one domain unnoticed\n" << a.output() << b.output();
  }
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

/// Issue 20, case 11 (the launcher's part): a plant that stops stepping
/// (here SIGSTOP: the same to the launcher as a livelocked or starved one)
/// ends the run after timing.stall_timeout_s with result failed naming it,
/// instead of a rig that waits forever; every child is gone afterwards.
TEST(Launch, StalledPlantStopsTheRig) {
  ShmWatch shm({218});
  const auto dir = temp_dir("stalled");
  Process p(launch(kDefaultRig, 218,
                   {"--set", "scenario.duration=60", "--set", "timing.stall_timeout_s=2", "--progress", "0.3",
                    "--grace", "1"}),
            dir / "launch.log");
  ASSERT_TRUE(p.wait_for_output("progress: step", 60s)) << p.output();
  const pid_t plant = started_pid(p.output(), "plant");
  ASSERT_GT(plant, 0) << p.output();
  ::kill(plant, SIGSTOP);
  const int code = p.wait(60s);
  const std::string out = p.output();
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("no progress: the plant ('plant') stayed at cycle "), std::string::npos) << out;
  EXPECT_NE(out.find("result: failed"), std::string::npos) << out;
  for (const pid_t pid : started_pids(out)) EXPECT_FALSE(alive(pid)) << pid;
  EXPECT_EQ(join(shm.orphans()), "") << out;
  fs::remove_all(dir);
}

TEST(Launch, MonitorSummaryIsWrittenBesideTheRun) {
  ShmWatch shm({213});
  const auto dir = temp_dir("monitor_summary");
  const fs::path summary = dir / "monitor.json";
  const auto r = run(launch(kDefaultRig, 213,
                            {"--out", (dir / "rig.csv").string(), "--metrics",
                             (dir / "m.json").string(), "--monitor-summary", summary.string()}),
                     dir / "launch.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rows: 7000 of 7000 collected"), std::string::npos) << "the monitor is outside the loop";
  EXPECT_NE(r.output.find("[monitor]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("TOPICS (whole run)"), std::string::npos) << "its final view, forwarded\n" << r.output;
  EXPECT_NE(r.output.find("exit 0 (stopped)"), std::string::npos) << "stopped by the launcher, not failed";
  ASSERT_TRUE(fs::exists(summary)) << r.output;
  const auto j = load_json(summary);
  EXPECT_TRUE(j["final"].get<bool>());
  EXPECT_EQ(j["rig"]["name"], "default");
  EXPECT_EQ(j["rig"]["domain_id"].get<int>(), 213);
  // Every rig process seen (the launcher's own participant may be listed too).
  std::set<std::string> names;
  for (const auto& p : j["processes"]) names.insert(p["name"].get<std::string>());
  for (const char* p : {"plant", "ingest", "force_controller", "valve_controller", "tuner"}) {
    EXPECT_TRUE(names.count(p)) << p << " missing from the summary";
  }
  // The monitor reads best effort beside the loop and nobody waits for it to
  // match (the whole 7 s scenario, ~5 s of wall time, leaves it room on a
  // loaded machine; it failed to see a 2 s run under ctest -j2): up to the
  // run's 7000 frames.
  const auto loop_n = j["metrics"]["loop_samples"].get<std::uint64_t>();
  EXPECT_GT(loop_n, 0U);
  EXPECT_LE(loop_n, 7000U);
  for (const auto& t : j["topics"]) {
    if (t["key"] == "sensor_frame" || t["key"] == "valve_command") {
      EXPECT_GT(t["samples_total"].get<std::uint64_t>(), 0U) << t["key"];
      EXPECT_LE(t["samples_total"].get<std::uint64_t>(), 7000U) << t["key"];
    }
  }
  EXPECT_EQ(load_json(dir / "m.json")["monitor_summary"], summary.string());
  EXPECT_EQ(join(shm.orphans()), "");

  // A rig process of that name: a configuration error, nothing started.
  std::string text = read_file(kDefaultRig);
  const std::string from = "scenario: ../scenarios/paper_road1.yaml";
  text.replace(text.find(from), from.size(), "scenario: " + src("configs/scenarios/paper_road1.yaml"));
  text += "  monitor: {executable: hil-monitor}\n";  // under processes:, the file's last block
  write_file(dir / "clash.yaml", text);
  const auto bad = run(launch((dir / "clash.yaml").string(), 213, {"--monitor-summary", summary.string()}),
                       dir / "clash.log");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("processes.monitor"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

TEST(Bench, QuickRunReportsEveryFigure) {
  ShmWatch shm({211});
  const auto dir = temp_dir("bench");
  const auto r = run({bin("hil-bench"), "--no-google", "--duration", "2", "--raw-duration", "1", "--domain", "211",
                      "--set", "scenario.duration=1", "--monitor-cycles", "1", "--monitor-phase-s", "2", "--out",
                      (dir / "bench.json").string(), "--work-dir",
                      (dir / "work").string()},
                     dir / "bench.log", 180s);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = load_json(dir / "bench.json");
  ASSERT_TRUE(j.contains("raw_ring")) << j.dump(2);
  EXPECT_GT(j["raw_ring"]["BM_RawDdsRing/hops:4/waitset"]["p99_us"].get<double>(), 0.0);
  ASSERT_TRUE(j.contains("rig_realtime")) << j.dump(2);
  EXPECT_GT(j["rig_realtime"]["loop_latency_us"]["samples"].get<double>(), 0.0);  // a loaded machine skips frames
  EXPECT_TRUE(j["rig_realtime"].contains("p99_ratio_to_raw_ring"));
  ASSERT_TRUE(j.contains("lockstep")) << j.dump(2);
  EXPECT_GT(j["lockstep"]["rig_steps_per_s"].get<double>(), 0.0);
  EXPECT_GT(j["lockstep"]["sim_steps_per_s"].get<double>(), 0.0);
  ASSERT_TRUE(j.contains("monitor_cost")) << j.dump(2);
  EXPECT_GT(j["monitor_cost"]["with"]["frames"].get<double>(), 0.0);
  EXPECT_GT(j["monitor_cost"]["without"]["frames"].get<double>(), 0.0);
  // realtime p99 ratio, deadline misses, lockstep, monitor cost (no bench_sim with --no-google)
  EXPECT_EQ(j["targets"].size(), 4U) << j["targets"].dump(2);
  // The back-to-back ceiling: both wake-ups, both reliabilities, and pipes;
  // the lockstep target carries the best DDS one as a real-time factor (1 kHz).
  ASSERT_TRUE(j.contains("raw_ring_back_to_back")) << j.dump(2);
  const auto& b2b = j["raw_ring_back_to_back"];
  double best_dds = 0.0;
  for (const char* k : {"BM_RawDdsRing/hops:4/waitset/reliable", "BM_RawDdsRing/hops:4/listener/reliable",
                        "BM_RawDdsRing/hops:4/waitset/best_effort", "BM_RawDdsRing/hops:4/listener/best_effort"}) {
    ASSERT_TRUE(b2b.contains(k)) << k << "\n" << b2b.dump(2);
    const double per_s = b2b[k]["round_trips_per_s"].get<double>();
    EXPECT_NEAR(per_s, 1e6 / b2b[k]["p50_us"].get<double>(), 1e-6 * per_s) << k;
    best_dds = std::max(best_dds, per_s);
  }
  EXPECT_TRUE(b2b.contains("BM_PipeRing/hops:4")) << b2b.dump(2);
  EXPECT_NEAR(j["targets"]["lockstep_ge_10x_real_time"]["raw_ring_ceiling_real_time_factor"].get<double>(),
              best_dds / 1000.0, 1e-9 * best_dds);
  // The OS floor of the deadline target: the 1 kHz pipe ring's count, as reported in (a).
  EXPECT_EQ(j["targets"]["zero_deadline_misses"]["os_floor_pipe_ring_over_period"].get<double>(),
            j["raw_ring"]["BM_PipeRing/hops:4"]["over_period"].get<double>());
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Bench, SimTargetsAreTheMediansOfBenchSimsRepetitions) {
  // Issue 2's two targets from bench_sim alone (no DDS): each reported value
  // must be the median of its repetitions as bench_sim's own JSON lists them,
  // with their range, and "met" must follow the 2000x threshold. Programs with
  // no benchmark matching the filter are skipped, not failures.
  const auto dir = temp_dir("bench_sim");
  const auto r = run({bin("hil-bench"), "--no-raw", "--no-realtime", "--no-lockstep", "--no-monitor", "--google-filter",
                      "^BM_Paper7s_(Passive|OpenLoopActuator)$", "--google-min-time", "0.05", "--sim-repetitions", "3",
                      "--out", (dir / "bench.json").string(), "--work-dir", (dir / "work").string()},
                     dir / "bench.log", 180s);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = load_json(dir / "bench.json");
  ASSERT_EQ(j["google_benchmark"].size(), 1U) << j["google_benchmark"].dump(2);  // bench_sim only
  std::map<std::string, std::vector<double>> repetitions;
  for (const auto& b : j["google_benchmark"]["bench_sim"]["benchmarks"]) {
    if (b["run_type"] == "iteration") repetitions[b["run_name"].get<std::string>()].push_back(b["rt_factor"].get<double>());
  }
  ASSERT_EQ(repetitions.size(), 2U);
  const std::map<std::string, std::string> target_of = {{"BM_Paper7s_Passive", "sim_passive_ge_2000x_real_time"},
                                                        {"BM_Paper7s_OpenLoopActuator", "sim_open_loop_ge_2000x_real_time"}};
  for (auto& [name, values] : repetitions) {
    ASSERT_EQ(values.size(), 3U) << name;
    std::sort(values.begin(), values.end());
    ASSERT_TRUE(j["targets"].contains(target_of.at(name))) << j["targets"].dump(2);
    const auto& t = j["targets"][target_of.at(name)];
    EXPECT_DOUBLE_EQ(t["value"].get<double>(), values[1]) << name;
    EXPECT_EQ(t["min"].get<double>(), values.front()) << name;
    EXPECT_EQ(t["max"].get<double>(), values.back()) << name;
    EXPECT_EQ(t["repetitions"].get<int>(), 3) << name;
    EXPECT_EQ(t["target"].get<double>(), 2000.0) << name;
    EXPECT_EQ(t["met"].get<bool>(), values[1] >= 2000.0) << name;
  }
  EXPECT_NE(r.output.find("BM_Paper7s_OpenLoopActuator (median of 3)"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::launch::test
