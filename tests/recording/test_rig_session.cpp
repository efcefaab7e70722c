// A lockstep rig (the five services as processes) recorded by hil-record:
// the exported run CSV equals what the rig's own RunCollector (hil launch
// --out) writes; the MCAP export decodes with the Node.js readers to the
// values in the SQLite file; replaying the session to a live controller
// passes the comparison, and to one with a changed gain fails it, naming
// the field.

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "prerequisite.h"
#include "hil/recording/info.h"
#include "hil/recording/session.h"
#include "hil/recording/types.h"
#include "hil/rig/run_collector.h"
#include "test_support.h"

namespace hil::recording::test {
namespace {

struct RigRun {
  fs::path rig_file;
  fs::path session;
  fs::path collector_csv;  // empty without a collector
  bool ok = false;
};

/// Runs the rig on `domain` for `duration_s`, recorded by hil-record (and the
/// in-test RunCollector when `collect`).
RigRun record_rig(const fs::path& dir, std::uint32_t domain, double duration_s, bool collect) {
  RigRun run;
  const int observers = collect ? 2 : 1;
  run.rig_file = write_rig(dir, domain, "  observers: " + std::to_string(observers) + "\n");
  run.session = dir / "rig.db3";
  const std::vector<std::string> sets = {"--set", "scenario.duration=" + std::to_string(duration_s)};
  auto args = [&](const std::string& exe) {
    std::vector<std::string> a{bin(exe), "--rig", run.rig_file.string()};
    a.insert(a.end(), sets.begin(), sets.end());
    return a;
  };
  auto rec_args = args("hil-record");
  rec_args.insert(rec_args.end(), {"--out", run.session.string()});
  Process recorder(rec_args, dir / "recorder.log");
  EXPECT_TRUE(recorder.wait_for_output("recording ", 30s)) << recorder.output();

  std::unique_ptr<rig::RunCollector> collector;
  std::unique_ptr<rig::RunRecorder> csv;
  if (collect) {
    const auto rig = rig::load_rig(run.rig_file.string(), {"scenario.duration=" + std::to_string(duration_s)});
    run.collector_csv = dir / "collector.csv";
    csv = std::make_unique<rig::RunRecorder>(rig.scenario, run.collector_csv.string());
    collector = std::make_unique<rig::RunCollector>(rig, csv->sink());
  }
  std::vector<std::unique_ptr<Process>> services;
  for (const char* s : {"hil-ingest", "hil-force-controller", "hil-valve-controller", "hil-tuner", "hil-plant"}) {
    services.push_back(std::make_unique<Process>(args(s), dir / (std::string(s) + ".log")));
  }
  bool complete = true;
  if (collector) {
    complete = collector->run(std::chrono::seconds(60));
    csv->close();
    EXPECT_TRUE(complete) << "collector: " << collector->counts().rows << " rows of " << collector->expected_rows();
  }
  bool clean = true;
  for (auto& p : services) {
    const int code = p->wait(60s);
    EXPECT_EQ(code, 0) << p->output();
    clean = clean && code == 0;
  }
  const int rc = recorder.wait(30s);
  EXPECT_EQ(rc, 0) << recorder.output();
  collector.reset();
  run.ok = complete && clean && rc == 0;
  return run;
}

nlohmann::json expected_from_sqlite(const SessionReader& r) {
  nlohmann::json e;
  e["topics"] = nlohmann::json::object();
  JsonStyle js;
  js.int64_as_string = true;
  for (const auto& t : r.topics()) {
    auto& x = e["topics"][t.name];
    x["type"] = t.type_name;
    x["messages"] = nlohmann::json::array();
    r.for_each_message({{t.id}, std::nullopt, std::nullopt}, [&](const MessageRecord& m) {
      x["messages"].push_back({{"log_time", std::to_string(m.reception_ns)},
                               {"publish_time", std::to_string(m.source_ns)},
                               {"sequence", std::to_string(m.sequence)},
                               {"value", *to_json(*t.type, m.data, js)}});
      return true;
    });
  }
  return e;
}

TEST(RigSession, LockstepRecordExportsRunCsvAndMcap) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("rig");
  const auto run = record_rig(dir, 136, 0.5, true);
  ASSERT_TRUE(run.ok);

  const auto exp = ::hil::recording::test::run({bin("hil-bag"), "export", run.session.string(), "--csv",
                                               (dir / "csv").string(), "--mcap", (dir / "rig.mcap").string()},
                                              dir / "export.log");
  ASSERT_EQ(exp.code, 0) << exp.output;
  // The run CSV joined from the file is byte for byte the rig's own.
  const std::string ours = read_file(dir / "csv" / "run.csv");
  const std::string theirs = read_file(run.collector_csv);
  EXPECT_FALSE(ours.empty());
  EXPECT_EQ(std::count(ours.begin(), ours.end(), '\n'), 501);
  EXPECT_TRUE(ours == theirs) << "run.csv differs from the RunCollector's (" << ours.size() << " vs " << theirs.size()
                              << " bytes)";
  for (const char* f : {"hil_plant_state.csv", "hil_force_demand.csv", "hil_gains.csv", "hil_health.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "csv" / f)) << f;
  }

  // info: every per-frame topic complete, nothing lost.
  const auto info = ::hil::recording::test::run({bin("hil-bag"), "info", run.session.string(), "--json"},
                                               dir / "info.log");
  ASSERT_EQ(info.code, 0) << info.output;
  const auto j = nlohmann::json::parse(info.output.substr(info.output.find('{')));
  EXPECT_TRUE(j["finalized"].get<bool>());
  EXPECT_EQ(j["lost"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(j["integrity"], "ok");
  EXPECT_EQ(j["metadata"]["controller_mode"], "fixed");
  EXPECT_EQ(j["metadata"]["mode"], "lockstep");
  for (const auto& t : j["topics"]) {
    const std::string n = t["name"];
    if (n == "hil/sensor_frame" || n == "hil/plant_truth" || n == "hil/road_sample" || n == "hil/plant_state" ||
        n == "hil/force_demand" || n == "hil/valve_command") {
      EXPECT_EQ(t["count"].get<std::uint64_t>(), 500U) << n;
    }
    if (n == "hil/gains") {
      EXPECT_GE(t["count"].get<std::uint64_t>(), 1U);
    }
  }
  const auto text = ::hil::recording::test::run({bin("hil-bag"), "info", run.session.string()}, dir / "info2.log");
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.output.find("hil/plant_state"), std::string::npos) << text.output;

  // MCAP: decoded by the Node.js readers, every value equal to the SQLite file's.
  SessionReader r(run.session.string());
  write_file(dir / "expected.json", expected_from_sqlite(r).dump());
  EXPECT_TRUE(transport::fastdds_shm_files_of_this_process().empty());
  {
    const auto why = node_unavailable();
    HIL_REQUIRE_PREREQUISITE(why.empty(), "MCAP read-back by the Node.js readers skipped: " + why);
  }
  std::string out;
  EXPECT_EQ(check_mcap(dir / "rig.mcap", dir / "expected.json", dir / "node.log", out), 0) << out;
  EXPECT_NE(out.find("\"problems\":0"), std::string::npos) << out;
  fs::remove_all(dir);
}

struct CompareRun {
  int code = -1;
  std::string output;
  nlohmann::json report;
  int controller_code = -1;
};

CompareRun compare_with(const fs::path& dir, const RigRun& rec, std::uint32_t domain, const std::string& controller,
                        const std::string& exe, const std::vector<std::string>& controller_sets,
                        const std::string& tag) {
  CompareRun c;
  std::vector<std::string> a{bin(exe), "--rig", rec.rig_file.string(), "--set", "domain_id=" + std::to_string(domain),
                             "--set", "scenario.duration=0.6", "--set", "timing.observers=0", "--set",
                             "timing.match_timeout_s=3"};
  a.insert(a.end(), controller_sets.begin(), controller_sets.end());
  Process ctl(a, dir / (tag + "_controller.log"));
  const fs::path report = dir / (tag + "_report.json");
  const auto r = run({bin("hil-replay"), rec.session.string(), "--rig", rec.rig_file.string(), "--set",
                      "domain_id=" + std::to_string(domain), "--compare", controller, "--report-json",
                      report.string()},
                     dir / (tag + "_compare.log"), 120s);
  c.code = r.code;
  c.output = r.output;
  if (fs::exists(report)) c.report = nlohmann::json::parse(read_file(report));
  c.controller_code = ctl.wait(20s);  // the comparison sends it SHUTDOWN
  if (c.controller_code != 0) c.output += "\n--- controller:\n" + ctl.output();
  return c;
}

TEST(RigSession, CompareForceAndValveControllers) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("compare");
  const auto rec = record_rig(dir, 137, 0.6, false);  // road 1 is flat until 0.3 s
  ASSERT_TRUE(rec.ok);

  // The same controller: passes.
  const auto pass = compare_with(dir, rec, 138, "force", "hil-force-controller", {}, "same");
  EXPECT_EQ(pass.code, 0) << pass.output;
  EXPECT_NE(pass.output.find("compare: PASS"), std::string::npos) << pass.output;
  EXPECT_EQ(pass.report.value("frames_compared", 0), 600);
  EXPECT_EQ(pass.report.value("fields_failed", 1), 0);
  EXPECT_EQ(pass.controller_code, 0);

  // A changed gain: fails, and the report names the field.
  const auto fail = compare_with(dir, rec, 139, "force", "hil-force-controller",
                                 {"--set", "scenario.controller.gains.lambda1=30"}, "lambda1");
  EXPECT_EQ(fail.code, 1) << fail.output;
  EXPECT_NE(fail.output.find("compare: FAIL"), std::string::npos) << fail.output;
  EXPECT_NE(fail.output.find("first difference"), std::string::npos) << fail.output;
  EXPECT_NE(fail.output.find("largest difference"), std::string::npos) << fail.output;
  ASSERT_TRUE(fail.report.contains("first") && fail.report["first"].is_object()) << fail.output;
  const std::string field = fail.report["first"]["field"];
  EXPECT_TRUE(field == "f_d_n" || field == "s" || field == "df_d_nps" || field == "ddf_d_nps2") << field;
  EXPECT_NE(fail.output.find("hil/force_demand:f_d_n"), std::string::npos) << fail.output;

  // The valve controller against the recorded plant state and force demand.
  const auto valve = compare_with(dir, rec, 140, "valve", "hil-valve-controller", {}, "valve");
  EXPECT_EQ(valve.code, 0) << valve.output;
  EXPECT_EQ(valve.report.value("frames_compared", 0), 600);

  // Nobody there: a clear failure, not a hang.
  const auto none = run({bin("hil-replay"), rec.session.string(), "--rig", rec.rig_file.string(), "--set",
                         "domain_id=141", "--compare", "force", "--ready-timeout-s", "2"},
                        dir / "none.log");
  EXPECT_EQ(none.code, 1) << none.output;
  EXPECT_NE(none.output.find("did not report RUNNING"), std::string::npos) << none.output;
  EXPECT_TRUE(transport::fastdds_shm_files_of_this_process().empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::recording::test
