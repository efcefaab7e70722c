// hil monitor against the real rig (the five services, real-time mode,
// loopback), each process a child of the test:
//  - an injected delay in the valve controller shows up as deadline misses
//    on exactly the topic it writes (hil/valve_command: offered by it,
//    requested by its readers) and as a higher loop latency than a healthy
//    run; --fail-on exits 1 there and 0 on the healthy run;
//  - a process stopped (SIGSTOP) past its lease shows lost, then alive once
//    it runs again, and the monitor's log tells the writer stalled;
//  - a SIGKILLed controller shows as liveliness lost within its lease, no
//    other writer does, and --fail-on liveliness_lost>0 exits 1;
//  - a monitor given only --domain discovers every process and topic.
// Every snapshot is checked against the schema. Children are always killed
// and what a SIGKILLed one leaves in /dev/shm is removed (and checked).
#include <gtest/gtest.h>

#include <iostream>

#include "hil/monitor/schema_check.h"
#include "rig_fixture.h"

namespace hil::monitor::test {
namespace {

const std::vector<std::string> kDataTopics = {"sensor_frame", "plant_truth", "road_sample",
                                              "plant_state",  "force_demand", "valve_command"};

void expect_valid(const Json& snap, const std::string& what) {
  static const nlohmann::ordered_json schema = read_json_file(kSchemaFile);
  const auto errs = validate_schema(schema, nlohmann::ordered_json(snap));
  EXPECT_TRUE(errs.empty()) << what << ": " << (errs.empty() ? "" : errs.front());
}

struct MonitoredRun {
  int code = -1;
  Json summary;
  std::vector<Json> snapshots;
  std::string err;
};

/// The rig on `domain` with `extra` per-process arguments, and one monitor of
/// `duration_s` with `fail_on` conditions; returns its summary.
MonitoredRun monitored_run(std::uint32_t domain, const std::string& name,
                           std::map<std::string, std::vector<std::string>> extra, double duration_s,
                           const std::vector<std::string>& fail_on) {
  const fs::path dir = test_dir(name);
  MonitoredRun r;
  {
    std::vector<std::string> args{"--duration", std::to_string(duration_s), "--period", "0.5", "--json",
                                  "--summary-out", (dir / "summary.json").string()};
    for (const auto& a : extra["*"]) args.push_back(a);  // the same rig settings for the monitor
    Rig rig(domain, dir, std::move(extra));
    for (const auto& f : fail_on) {
      args.push_back("--fail-on");
      args.push_back(f);
    }
    Child mon(monitor_args(domain, args), dir / "monitor.out", dir / "monitor.err");
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(duration_s * 500)));
    rig.note_shm();
    r.code = mon.wait(std::chrono::milliseconds(static_cast<int>(duration_s * 1000) + 20000));
    r.err = mon.err();
    r.snapshots = json_lines(mon.out());
    if (fs::exists(dir / "summary.json")) r.summary = Json::parse(read_file(dir / "summary.json"));
    rig.note_shm();
    for (const auto& p : Rig::kProcesses) {
      EXPECT_FALSE(rig.child(p).poll()) << p << " exited early (code " << rig.child(p).code() << ")\n" << rig.logs();
    }
    rig.stop();
    EXPECT_TRUE(rig.leftovers().empty()) << "left in /dev/shm";
  }
  fs::remove_all(dir);
  return r;
}

TEST(MonitorRig, InjectedDelayShowsOnItsTopicsAndInTheLoop) {
  // A deadline of 150 periods (150 ms) and a lease of 2 s: a healthy rig on
  // a 2-core machine shared with parallel tests and builds keeps them (its
  // scheduling stalls reach tens of ms), while a valve controller 250 ms late
  // on every command does not.
  const std::vector<std::string> rig_sets{"--set", "realtime.deadline_periods=150", "--set", "timing.lease_s=2"};
  const std::vector<std::string> fail_on{"deadline_miss>0", "liveliness_lost>0", "loop_p99_ms>60",
                                         "loop_samples<500"};
  // The shared machine stalls for > 150 ms now and then (seen in clean-clone runs: 3 misses in
  // 8 s of a healthy rig): a healthy run may have a few, the delayed one has dozens on its topic.
  const std::vector<std::string> healthy_fail_on{"deadline_miss>5", "liveliness_lost>0", "loop_p99_ms>60",
                                                 "loop_samples<500"};
  const MonitoredRun healthy = monitored_run(171, "healthy", {{"*", rig_sets}}, 8.0, healthy_fail_on);
  const MonitoredRun delayed = monitored_run(
      172, "delayed", {{"*", rig_sets}, {"valve_controller", {"--inject-delay-ms", "250"}}}, 8.0, fail_on);

  ASSERT_FALSE(healthy.summary.is_null()) << healthy.err;
  ASSERT_FALSE(delayed.summary.is_null()) << delayed.err;
  expect_valid(healthy.summary, "healthy summary");
  expect_valid(delayed.summary, "delayed summary");
  for (const auto& s : healthy.snapshots) expect_valid(s, "healthy snapshot " + s["seq"].dump());
  EXPECT_GE(healthy.snapshots.size(), 10U);

  const Json& hm = healthy.summary["metrics"];
  const Json& dm = delayed.summary["metrics"];
  std::cout << "[measured] healthy: loop p50 " << healthy.summary["loop"]["total"]["p50_us"] << " us, p99 "
            << hm["loop_p99_ms"] << " ms, " << hm["loop_samples"] << " frames, deadline misses "
            << hm["deadline_miss"] << "\n[measured] delayed (valve controller +250 ms): loop p50 "
            << delayed.summary["loop"]["total"]["p50_us"] << " us, p99 " << dm["loop_p99_ms"]
            << " ms, deadline misses " << dm["deadline_miss"] << " (valve_command "
            << dm["deadline_miss.valve_command"] << ")\n";

  // Healthy: every process seen alive, no miss, --fail-on passes.
  EXPECT_EQ(healthy.code, 0) << healthy.err;
  EXPECT_EQ(hm["processes_alive"].get<int>(), 5) << healthy.summary["processes"].dump(1);
  EXPECT_LE(hm["deadline_miss"].get<int>(), 5);
  for (const auto& k : kDataTopics) {
    const Json* t = topic(healthy.summary, k);
    ASSERT_NE(t, nullptr) << k;
    EXPECT_EQ((*t)["writers"].size(), 1U) << k;
    EXPECT_GT((*t)["samples_total"].get<int>(), 500) << k;
    EXPECT_NEAR((*t)["configured_rate_hz"].get<double>(), 1000.0, 1e-9) << k;
  }

  // Delayed: the misses are on hil/valve_command, offered by the valve
  // controller (and requested by the plant, its reader). The other data
  // topics keep their deadline: at most the odd miss of a 2-core machine
  // shared with builds (a scheduling stall > 150 ms), i.e. a few percent of
  // the delayed topic's count.
  EXPECT_EQ(delayed.code, 1) << delayed.err;
  EXPECT_NE(delayed.err.find("FAIL deadline_miss>0"), std::string::npos) << delayed.err;
  const Json* vc = topic(delayed.summary, "valve_command");
  ASSERT_NE(vc, nullptr);
  const int vc_offered = (*vc)["deadline_missed"]["offered"].get<int>();
  EXPECT_GE(vc_offered, 15) << "~6 s of stepping at one command per 250 ms, deadline 150 ms";
  EXPECT_GT((*vc)["deadline_missed"]["requested"].get<int>(), 0) << "the plant (its reader) misses it too";
  int others = 0;
  for (const auto& k : kDataTopics) {
    if (k == "valve_command") continue;
    const Json* t = topic(delayed.summary, k);
    ASSERT_NE(t, nullptr);
    others += (*t)["deadline_missed"]["offered"].get<int>() + (*t)["deadline_missed"]["requested"].get<int>();
  }
  EXPECT_LE(others * 5, vc_offered) << "misses on the other data topics: " << others;
  int valve_offered = 0;
  int others_offered = 0;
  for (const auto& p : delayed.summary["processes"]) {
    if (!p["deadline_missed"].is_object()) continue;
    (p["name"] == "valve_controller" ? valve_offered : others_offered) += p["deadline_missed"]["offered"].get<int>();
  }
  EXPECT_EQ(valve_offered, vc_offered) << "every offered miss of valve_command is the valve controller's";
  EXPECT_LE(others_offered * 5, valve_offered);
  // ... and in the loop: each command is written 250 ms after its frame.
  const double h50 = healthy.summary["loop"]["total"]["p50_us"].get<double>();
  const double d50 = delayed.summary["loop"]["total"]["p50_us"].get<double>();
  EXPECT_GT(d50, h50);
  EXPECT_GE(d50, 250e3 * 0.98);
  EXPECT_LT(h50, 40e3);
}

/// The nice level of every thread of `pid` (/proc/<pid>/task/<tid>/stat, field 19).
std::vector<int> thread_nice_levels(pid_t pid) {
  std::vector<int> out;
  std::error_code ec;
  for (const auto& t : fs::directory_iterator(fs::path("/proc") / std::to_string(pid) / "task", ec)) {
    const std::string stat = read_file(t.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));  // fields 3, 4, ...
    std::string field;
    for (int i = 3; i <= 19 && rest >> field; ++i) {
      if (i == 19) out.push_back(std::stoi(field));
    }
  }
  return out;
}

TEST(MonitorRig, SigkilledProcessShowsLivelinessLost) {
  constexpr std::uint32_t kDomain = 173;
  const fs::path dir = test_dir("sigkill");
  {
    Rig rig(kDomain, dir);
    Child mon(monitor_args(kDomain, {"--duration", "20", "--period", "0.25", "--json", "--fail-on",
                                     "liveliness_lost>0"}),
              dir / "monitor.out", dir / "monitor.err");
    // Wait until the monitor sees the five processes alive and the loop running.
    const auto until = std::chrono::steady_clock::now() + 25s;
    bool ready = false;
    while (!ready && std::chrono::steady_clock::now() < until && !mon.poll()) {
      const auto snaps = json_lines(mon.out());
      if (!snaps.empty()) {
        const Json& s = snaps.back();
        ready = s["metrics"]["processes_alive"] == 5 && s["metrics"]["loop_samples"].get<int>() > 100;
      }
      if (!ready) std::this_thread::sleep_for(100ms);
    }
    ASSERT_TRUE(ready) << mon.err() << rig.logs();

    // A second monitor with only the domain (no rig file): discovery alone.
    // Discovery on a loaded machine can take longer than one warm-up: up to
    // three tries, until it has seen all five processes and every data topic's writer at its rate.
    std::vector<Json> bd;
    for (int attempt = 0; attempt < 3; ++attempt) {
      Child by_domain({bin("hil-monitor"), "--domain", std::to_string(kDomain), "--interface", "127.0.0.1", "--peer",
                       "127.0.0.1", "--lease", "1", "--once", "--json", "--warmup", "2", "--nice", "7"},
                      dir / "by_domain.out", dir / "by_domain.err");
      if (attempt == 0) {
        // --nice: set before the participant exists, so every thread (DDS's too) runs at it.
        std::this_thread::sleep_for(1000ms);
        const std::vector<int> nice = thread_nice_levels(by_domain.pid());
        EXPECT_GE(nice.size(), 4U) << "the monitor's main thread and Fast DDS's threads";
        for (const int n : nice) EXPECT_EQ(n, 7);
      }
      ASSERT_EQ(by_domain.wait(20s), 0) << by_domain.err();
      bd = json_lines(by_domain.out());
      ASSERT_EQ(bd.size(), 1U) << by_domain.out();
      bool all = true;
      for (const auto& p : Rig::kProcesses) all = all && process(bd[0], p) != nullptr;
      for (const auto& k : kDataTopics) {
        const Json* t = topic(bd[0], k);
        all = all && t != nullptr && (*t)["writers"].size() == 1U && (*t)["rate_hz"].get<double>() > 200.0;
      }
      if (all) break;
    }
    expect_valid(bd[0], "--domain snapshot");
    for (const auto& p : Rig::kProcesses) {
      const Json* pj = process(bd[0], p);
      ASSERT_NE(pj, nullptr) << p;
      EXPECT_EQ((*pj)["liveliness"], "alive") << p;
      EXPECT_TRUE((*pj)["host"].is_string()) << p;
    }
    for (const auto& k : kDataTopics) {
      const Json* t = topic(bd[0], k);
      ASSERT_NE(t, nullptr);
      ASSERT_EQ((*t)["writers"].size(), 1U) << k;
      EXPECT_GT((*t)["rate_hz"].get<double>(), 200.0) << k;
    }
    EXPECT_EQ((*topic(bd[0], "force_demand"))["writers"][0]["process"], "force_controller");
    EXPECT_EQ((*topic(bd[0], "valve_command"))["writers"][0]["process"], "valve_controller");

    // A process stopped for longer than its lease (SIGSTOP, 1.6 s against
    // 1 s) is lost while it is stopped and alive again once it runs, and the
    // monitor's log says that its writes stalled, not the path to it.
    const std::int64_t stop_ns = wall_ns();
    rig.child("tuner").signal(SIGSTOP);
    std::this_thread::sleep_for(1600ms);
    const std::int64_t cont_ns = wall_ns();
    rig.child("tuner").signal(SIGCONT);
    std::this_thread::sleep_for(1000ms);

    rig.note_shm();
    const std::int64_t kill_ns = wall_ns();
    rig.child("force_controller").signal(SIGKILL);
    rig.child("force_controller").wait(5s);

    const int code = mon.wait(40s);
    const auto snaps = json_lines(mon.out());
    ASSERT_FALSE(snaps.empty());
    const Json& last = snaps.back();
    expect_valid(last, "final snapshot");
    EXPECT_EQ(code, 1) << mon.err();
    EXPECT_NE(mon.err().find("FAIL liveliness_lost>0"), std::string::npos) << mon.err();

    // The writer of hil/force_demand was reported lost within its lease (1 s):
    // in the first snapshot that says so (once the participant's own lease
    // runs out too, its endpoints leave the tables).
    const Json* lost = nullptr;
    for (const auto& snap : snaps) {
      const Json* t = topic(snap, "force_demand");
      if (t != nullptr && (*t)["writers"].size() == 1U && (*t)["writers"][0]["liveliness"] == "lost") {
        lost = &snap;
        break;
      }
    }
    ASSERT_NE(lost, nullptr) << "no snapshot shows the force controller's writer lost:\n" << last.dump(1);
    const Json* fd = topic(*lost, "force_demand");
    EXPECT_GE((*topic(last, "force_demand"))["liveliness_lost"].get<int>(), 1);
    EXPECT_GE((*fd)["liveliness_lost"].get<int>(), 1);
    const Json& w = (*fd)["writers"][0];
    EXPECT_EQ(w["process"], "force_controller");
    ASSERT_TRUE(w["liveliness_lost_at_ns"].is_number());
    const double after_s = static_cast<double>(w["liveliness_lost_at_ns"].get<std::int64_t>() - kill_ns) * 1e-9;
    const double lease_s = lost->at("rig")["lease_s"].get<double>();
    std::cout << "[measured] liveliness lost reported " << after_s << " s after SIGKILL (lease " << lease_s << " s)\n";
    EXPECT_GT(after_s, 0.0);
    EXPECT_LE(after_s, lease_s + 0.25);
    const Json* fc = process(*lost, "force_controller");
    ASSERT_NE(fc, nullptr);
    EXPECT_EQ((*fc)["liveliness"], "lost");
    EXPECT_EQ((*process(*lost, "plant"))["liveliness"], "alive");
    // The kill made no other writer lost. Counted from the last snapshot
    // before it, not from zero: on a 2-core machine shared with parallel
    // tests a process is now and then starved past a 1 s lease, and the
    // monitor rightly counts that (seen once in CI: sensor_frame lost once,
    // the plant alive again by the kill).
    const Json* before = nullptr;
    bool tuner_lost_while_stopped = false;
    for (const auto& snap : snaps) {
      const auto at = snap["time_ns"].get<std::int64_t>();
      if (at < kill_ns) before = &snap;
      const Json* tu = process(snap, "tuner");
      if (at > stop_ns && at < cont_ns + 200'000'000 && tu != nullptr && (*tu)["liveliness"] == "lost") {
        tuner_lost_while_stopped = true;
      }
    }
    ASSERT_NE(before, nullptr) << "no snapshot before the kill";
    EXPECT_TRUE(tuner_lost_while_stopped) << "no snapshot shows the stopped tuner lost";
    EXPECT_EQ((*process(*before, "tuner"))["liveliness"], "alive") << "the tuner runs again";
    EXPECT_NE(mon.err().find("tuner: no Health for"), std::string::npos) << mon.err();
    {
      // "tuner: Health again after A s at the monitor, W s between their writes",
      // the last such line: the one after SIGCONT.
      const std::string& err = mon.err();
      const auto at = err.rfind("tuner: Health again after ");
      ASSERT_NE(at, std::string::npos) << err;
      double rx_gap_s = 0.0;
      double write_gap_s = 0.0;
      ASSERT_EQ(std::sscanf(err.c_str() + at, "tuner: Health again after %lf s at the monitor, %lf s between", &rx_gap_s,
                            &write_gap_s),
                2)
          << err.substr(at, 120);
      std::cout << "[measured] stopped tuner: Health " << rx_gap_s << " s apart at the monitor, written " << write_gap_s
                << " s apart\n";
      EXPECT_GE(write_gap_s, 1.5) << "the writer stalled: its stamps are as far apart as the stop";
      EXPECT_GE(rx_gap_s, 1.5);
    }
    for (const auto& k : kDataTopics) {
      if (k == "force_demand") continue;
      const Json* tb = topic(*before, k);
      const Json* tl = topic(*lost, k);
      ASSERT_NE(tb, nullptr) << k;
      ASSERT_NE(tl, nullptr) << k;
      const int lost_before = (*tb)["liveliness_lost"].get<int>();
      if (lost_before > 0) std::cout << "[measured] " << k << ": liveliness lost " << lost_before << "x before the kill\n";
      EXPECT_EQ((*tl)["liveliness_lost"].get<int>(), lost_before) << k << ": its writer was not the one killed";
      ASSERT_EQ((*tl)["writers"].size(), 1U) << k;
      EXPECT_EQ((*tl)["writers"][0]["liveliness"], "alive") << k;
    }

    rig.stop();
    EXPECT_TRUE(rig.leftovers().empty()) << "a SIGKILLed process's files must be swept";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::monitor::test
