// hil_monitor without a rig: histogram percentiles against exact ones, the
// --fail-on grammar and its evaluation, the snapshot schema (our validator
// and, where tools/web/install.sh has run, ajv as an independent one) on a
// snapshot of a real Monitor on an empty domain, and the terminal view.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "hil/monitor/histogram.h"
#include "hil/monitor/monitor.h"
#include "hil/monitor/render.h"
#include "hil/monitor/run.h"
#include "hil/monitor/schema_check.h"
#include "hil/monitor/thresholds.h"
#include "hil/rig/inputs.h"
#include "hil/rig/topics.h"
#include "hil/transport/shm.h"
#include "hil/transport/transport.h"

namespace hil::monitor {
namespace {

namespace fs = std::filesystem;

TEST(Histogram, PercentilesWithinBucketResolution) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(300e3), 0.6);  // ~300 us loop latencies
  std::vector<std::int64_t> v;
  Histogram h;
  for (int i = 0; i < 20000; ++i) {
    const auto x = static_cast<std::int64_t>(dist(rng));
    v.push_back(x);
    h.record(x);
  }
  auto copy = v;
  const Percentiles exact = exact_percentiles(copy);
  const Percentiles approx = h.percentiles();
  EXPECT_EQ(approx.count, exact.count);
  EXPECT_EQ(approx.max_ns, exact.max_ns);
  EXPECT_NEAR(static_cast<double>(approx.p50_ns), static_cast<double>(exact.p50_ns), 0.02 * static_cast<double>(exact.p50_ns));
  EXPECT_NEAR(static_cast<double>(approx.p99_ns), static_cast<double>(exact.p99_ns), 0.02 * static_cast<double>(exact.p99_ns));
  EXPECT_NEAR(approx.mean_ns, exact.mean_ns, 1e-6 * exact.mean_ns);
  // Display bins hold every value.
  std::uint64_t n = 0;
  for (const auto c : h.bin(display_edges_ns())) n += c;
  EXPECT_EQ(n, 20000U);
}

TEST(Histogram, EdgesAreMonotoneAndCoverValues) {
  for (std::size_t b = 0; b + 1 < Histogram::kBuckets; ++b) {
    ASSERT_LT(Histogram::lower_edge(b), Histogram::lower_edge(b + 1)) << b;
  }
  for (std::int64_t x : {0LL, 1LL, 31LL, 32LL, 33LL, 1000LL, 123456789LL, 4'000'000'000LL}) {
    const auto b = Histogram::bucket_of(x);
    EXPECT_LE(Histogram::lower_edge(b), x);
    EXPECT_GT(Histogram::lower_edge(b + 1), x);
  }
  std::vector<std::int64_t> one{5};
  EXPECT_EQ(exact_percentiles(one).p99_ns, 5);
  std::vector<std::int64_t> none;
  EXPECT_EQ(exact_percentiles(none).count, 0U);
}

Json snapshot_with(const Json& metrics) {
  Json s;
  s["metrics"] = metrics;
  return s;
}

TEST(Thresholds, ParseAndEvaluate) {
  const auto t = parse_thresholds(std::vector<std::string>{"deadline_miss>0, loop_p99_ms > 2", "liveliness_lost>=1",
                                                           "rate_hz.sensor_frame<900"});
  ASSERT_EQ(t.size(), 4U);
  EXPECT_EQ(t[0].metric, "deadline_miss");
  EXPECT_EQ(t[0].op, ">");
  EXPECT_EQ(t[1].metric, "loop_p99_ms");
  EXPECT_DOUBLE_EQ(t[1].value, 2.0);
  EXPECT_EQ(t[2].op, ">=");
  EXPECT_EQ(t[3].metric, "rate_hz.sensor_frame");

  Json m;
  m["deadline_miss"] = 0;
  m["loop_p99_ms"] = 1.5;
  m["liveliness_lost"] = 0;
  m["rate_hz.sensor_frame"] = 1000.0;
  EXPECT_TRUE(evaluate(t, snapshot_with(m)).empty());
  m["deadline_miss"] = 3;
  m["loop_p99_ms"] = 2.5;
  auto v = evaluate(t, snapshot_with(m));
  ASSERT_EQ(v.size(), 2U);
  EXPECT_EQ(v[0].threshold.metric, "deadline_miss");
  EXPECT_DOUBLE_EQ(*v[0].actual, 3.0);
  // Absent / null metrics: ">" never trips, "<" always does.
  m["loop_p99_ms"] = nullptr;
  m.erase("rate_hz.sensor_frame");
  v = evaluate(t, snapshot_with(m));
  ASSERT_EQ(v.size(), 2U);
  EXPECT_EQ(v[1].threshold.metric, "rate_hz.sensor_frame");
  EXPECT_FALSE(v[1].actual.has_value());
  const Json tj = thresholds_json(t, snapshot_with(m));
  EXPECT_EQ(tj.size(), 4U);
  EXPECT_TRUE(tj[0]["violated"].get<bool>());
}

TEST(Thresholds, BadConditionsNameTheProblem) {
  for (const char* bad : {"deadline_miss", ">3", "loop_p99_ms>", "loop_p99_ms>abc", "a b>1", ",", "x>1e999"}) {
    try {
      (void)parse_thresholds(std::string(bad));
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--fail-on"), std::string::npos) << e.what();
    }
  }
}

TEST(Schema, ValidatorCatchesWhatItShould) {
  const Json schema = Json::parse(R"({
    "type": "object", "required": ["a", "b"], "additionalProperties": false,
    "properties": {"a": {"type": "integer", "minimum": 0}, "b": {"$ref": "#/$defs/b"}, "c": {"enum": ["x", null]}},
    "$defs": {"b": {"type": "array", "items": {"type": ["number", "null"]}}}})");
  EXPECT_TRUE(validate_schema(schema, Json::parse(R"({"a": 1, "b": [1.5, null]})")).empty());
  EXPECT_FALSE(validate_schema(schema, Json::parse(R"({"a": -1, "b": []})")).empty());
  EXPECT_FALSE(validate_schema(schema, Json::parse(R"({"a": 1})")).empty());
  EXPECT_FALSE(validate_schema(schema, Json::parse(R"({"a": 1, "b": ["s"]})")).empty());
  EXPECT_FALSE(validate_schema(schema, Json::parse(R"({"a": 1, "b": [], "d": 0})")).empty());
  EXPECT_FALSE(validate_schema(schema, Json::parse(R"({"a": 1, "b": [], "c": "y"})")).empty());
  EXPECT_FALSE(validate_schema(schema, Json::parse(R"({"a": 1.5, "b": []})")).empty());
}

/// A monitor on `domain`, loopback only.
MonitorOptions loopback_options(std::uint32_t domain) {
  MonitorOptions o;
  o.participant.domain_id = domain;
  o.participant.interfaces = {"127.0.0.1"};
  o.participant.initial_peers = {"127.0.0.1"};
  return o;
}

class MonitorEmptyDomain : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hil_test_monitor_unit_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// A real Monitor on a domain nobody else uses (170): its snapshot is valid
// against the schema, and so is the summary run() writes.
TEST_F(MonitorEmptyDomain, SnapshotAndSummaryMatchTheSchema) {
  const Json schema = read_json_file(kSchemaFile);
  const MonitorOptions o = loopback_options(170);
  {
    Monitor m(o);
    const Json s = m.tick();
    const auto errs = validate_schema(schema, s);
    EXPECT_TRUE(errs.empty()) << errs.front() << "\n" << s.dump(2);
    EXPECT_EQ(s["version"], kSchemaVersion);
    EXPECT_EQ(s["topics"].size(), 10U);
    EXPECT_NE(render_text(s).find("rate/cfg Hz"), std::string::npos);
    // The final snapshot reads for the whole run: totals, not the window.
    Json fin = s;
    fin["final"] = true;
    fin["topics"][0]["samples_total"] = 4321;
    const std::string whole = render_text(fin);
    EXPECT_NE(whole.find("TOPICS (whole run)"), std::string::npos) << whole;
    EXPECT_NE(whole.find("4321"), std::string::npos) << whole;
    EXPECT_EQ(whole.find("rate/cfg Hz"), std::string::npos) << whole;

    RunOptions ro;
    ro.duration_s = 0.3;
    ro.period_s = 0.1;
    ro.fail_on = parse_thresholds("deadline_miss>0,loop_samples<1");
    ro.summary_out = (dir_ / "summary.json").string();
    const RunResult r = run(m, ro);
    EXPECT_EQ(r.exit_code, 1) << "no loop sample on an empty domain: loop_samples<1 trips";
    ASSERT_EQ(r.violations.size(), 1U);
    EXPECT_EQ(r.violations[0].threshold.metric, "loop_samples");
    const Json f = read_json_file(ro.summary_out);
    const auto errs2 = validate_schema(schema, f);
    EXPECT_TRUE(errs2.empty()) << errs2.front();
    EXPECT_TRUE(f["final"].get<bool>());
    EXPECT_EQ(f["thresholds"].size(), 2U);
    std::ofstream(dir_ / "snapshot.json") << s.dump();
  }
  EXPECT_TRUE(hil::transport::fastdds_shm_files_of_this_process().empty());

  // An independent validator (ajv, draft 2020-12) where tools/web/install.sh has run.
  const fs::path ajv = fs::path(HIL_SOURCE_DIR) / "tools/web/node_modules/ajv";
  if (!fs::exists(ajv) || std::system("node --version > /dev/null 2>&1") != 0) {
    std::cout << "[skipped part] ajv check: run tools/web/install.sh (needs node + npm)\n";
    return;
  }
  const std::string cmd = "node " + std::string(HIL_SOURCE_DIR) + "/tests/monitor/validate_snapshot.js " +
                          std::string(kSchemaFile) + " " + (dir_ / "snapshot.json").string() + " " +
                          (dir_ / "summary.json").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// Health's reasons reach the snapshot (issue 20): a process that rejected
// inputs shows how many per reason since the monitor joined and the last
// reason (in reason-code order), in the JSON (valid against the schema) and
// in the terminal view.
TEST_F(MonitorEmptyDomain, RejectionsPerReasonAreShown) {
  const Json schema = read_json_file(kSchemaFile);
  const MonitorOptions o = loopback_options(171);
  Monitor m(o);
  transport::ParticipantConfig pc = o.participant;
  pc.name = "plant";
  transport::Participant p(pc);
  transport::Writer<hil_idl::Health> w(p, std::string(rig::topic_name(rig::Topic::health)),
                                       rig::default_qos(rig::Topic::health, {}));
  hil_idl::Health h;
  h.process("plant");
  h.rejected_by_reason(std::vector<std::uint64_t>(rig::kInputFaultCount, 0));
  h.rejected_inputs(2);  // before the monitor: the baseline
  h.rejected_by_reason()[static_cast<std::size_t>(rig::InputFault::non_finite)] = 2;
  // Plausibility findings likewise (an ingest's; any process may carry them).
  h.detected_by_check(std::vector<std::uint64_t>(ingest::kPlausibilityCheckCount, 0));
  h.detected_by_check()[static_cast<std::size_t>(ingest::PlausibilityCheck::gap)] = 5;
  auto plant_of = [](const Json& snap) -> Json {
    for (const auto& q : snap["processes"]) {
      if (q["name"] == "plant") return q;
    }
    return nullptr;
  };
  Json plant;
  for (int i = 0; i < 100 && (plant.is_null() || plant["rejected_by_reason"].is_null()); ++i) {
    w.write(h);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    plant = plant_of(m.tick());
  }
  ASSERT_FALSE(plant.is_null()) << "the monitor never saw the Health sample";
  EXPECT_TRUE(plant["rejected_by_reason"].empty()) << plant.dump();  // the baseline, nothing since
  h.rejected_inputs(6);
  h.rejected_by_reason()[static_cast<std::size_t>(rig::InputFault::future_frame)] = 3;
  h.rejected_by_reason()[static_cast<std::size_t>(rig::InputFault::non_finite)] = 3;
  h.last_rejection(static_cast<std::uint32_t>(rig::InputFault::future_frame));
  h.detected_by_check()[static_cast<std::size_t>(ingest::PlausibilityCheck::stuck)] = 19;
  h.last_detection(static_cast<std::uint32_t>(ingest::PlausibilityCheck::stuck));
  Json snap;
  for (int i = 0; i < 100 && (plant["rejected_inputs"].is_null() || plant["rejected_inputs"] != 4); ++i) {
    w.write(h);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    snap = m.tick();
    plant = plant_of(snap);
  }
  EXPECT_EQ(plant["rejected_inputs"], 4) << plant.dump();
  EXPECT_EQ(plant["rejected_by_reason"], Json::parse(R"({"non_finite": 1, "future_frame": 3})")) << plant.dump();
  EXPECT_EQ(plant["last_rejection"], "future_frame");
  EXPECT_EQ(plant["detected_by_check"], Json::parse(R"({"stuck": 19})")) << "the 5 gaps were before the monitor";
  EXPECT_EQ(plant["last_detection"], "stuck");
  const auto errs = validate_schema(schema, snap);
  EXPECT_TRUE(errs.empty()) << errs.front();
  const std::string text = render_text(snap);
  EXPECT_NE(text.find("rejected: non_finite 1 future_frame 3 (last: future_frame)"), std::string::npos) << text;
  EXPECT_NE(text.find("plausibility: stuck 19 (last: stuck)"), std::string::npos) << text;
}

}  // namespace
}  // namespace hil::monitor
