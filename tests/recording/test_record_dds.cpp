// The recorder end to end: every rig type through DDS into the file and out
// to MCAP read back by independent (Node.js) readers; pause / resume /
// stop / start; the recorder process killed with SIGKILL, on a full disk, on
// an unwritable path.

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <functional>
#include <thread>

#include "prerequisite.h"
#include "hil/recording/cdr.h"
#include "hil/recording/mcap.h"
#include "hil/recording/recorder.h"
#include "hil/recording/session.h"
#include "hil/rig/rig_config.h"
#include "hil/rig/topics.h"
#include "hil/transport/shm_sweep.h"
#include "samples.h"
#include "test_support.h"

namespace hil::recording::test {
namespace {

using Clock = std::chrono::steady_clock;

transport::QosConfig deep_qos() {
  transport::QosConfig q;
  q.depth = 512;
  q.data_sharing = transport::DataSharing::off;
  return q;
}

/// A publisher of one topic of type T with known samples.
struct AnyWriter {
  std::string topic;
  const TypeOps* type = nullptr;
  std::function<bool(std::uint64_t k, std::int64_t ts)> write;
  std::function<std::vector<std::uint8_t>(std::uint64_t k)> bytes;
  std::function<bool()> matched;
};

template <class T>
AnyWriter make_writer(transport::Participant& p, const std::string& topic, T (*make)(std::uint64_t),
                      std::vector<std::shared_ptr<void>>& keep) {
  auto w = std::make_shared<transport::Writer<T>>(p, topic, deep_qos());
  keep.push_back(w);
  AnyWriter a;
  a.topic = topic;
  a.type = find_type(transport::TopicTraits<T>::type_name);
  a.write = [w, make](std::uint64_t k, std::int64_t ts) { return w->write(make(k), ts); };
  a.bytes = [make](std::uint64_t k) { return encode_cdr(make(k)); };
  a.matched = [w] { return w->wait_for_matched(1, std::chrono::seconds(15)); };
  return a;
}

std::int64_t source_ts(std::size_t topic, std::uint64_t k) {
  return 1'600'000'000'000'000'000LL + static_cast<std::int64_t>(k) * 1'000'000 + static_cast<std::int64_t>(topic);
}

TEST(RecordDds, EveryTypeRecordedAndReadBackByNode) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("everytype");
  const fs::path session = dir / "every.db3";
  constexpr std::uint64_t kN = 12;
  {
    transport::Participant pub(loopback(131, "pub"));
    transport::Participant recp(loopback(131, "rec"));
    std::vector<std::shared_ptr<void>> keep;
    std::vector<AnyWriter> ws;
    ws.push_back(make_writer(pub, "hil/sensor_frame", &sensor_frame, keep));
    ws.push_back(make_writer(pub, "hil/plant_truth", &plant_truth, keep));
    ws.push_back(make_writer(pub, "hil/road_sample", &road_sample, keep));
    ws.push_back(make_writer(pub, "hil/plant_state", &plant_state, keep));
    ws.push_back(make_writer(pub, "hil/force_demand", &force_demand, keep));
    ws.push_back(make_writer(pub, "hil/valve_command", &valve_command, keep));
    ws.push_back(make_writer(pub, "hil/gains", &gains, keep));
    ws.push_back(make_writer(pub, "hil/rig_command", &rig_command, keep));
    ws.push_back(make_writer(pub, "hil/rig_status", &rig_status, keep));
    ws.push_back(make_writer(pub, "hil/health", &health, keep));
    ws.push_back(make_writer(pub, "test/frame_stamp", &stamp, keep));

    std::vector<RecordTopic> topics;
    for (const auto& w : ws) topics.push_back({w.topic, w.type, deep_qos(), rig::observer_qos(deep_qos())});
    RecorderOptions o;
    o.path = session.string();
    o.metadata["test"] = "every type";
    Recorder rec(recp, topics, o);
    ASSERT_TRUE(rec.wait_matched(std::chrono::seconds(15)));
    for (auto& w : ws) ASSERT_TRUE(w.matched()) << w.topic;
    for (std::uint64_t k = 0; k < kN; ++k) {
      for (std::size_t i = 0; i < ws.size(); ++i) ASSERT_TRUE(ws[i].write(k, source_ts(i, k)));
      std::this_thread::sleep_for(2ms);
    }
    EXPECT_TRUE(rec.drain(300ms, 10s));
    rec.stop("test done");
    EXPECT_EQ(rec.state(), RecorderState::stopped);
    for (const auto& c : rec.counters()) {
      EXPECT_EQ(c.recorded, kN) << c.name;
      EXPECT_EQ(c.queue_dropped + c.sequence_gap_samples + c.dds_samples_lost, 0U) << c.name;
    }

    // The file: every sample's bytes, timestamps, sequence, frame.
    SessionReader r(session.string());
    EXPECT_TRUE(r.finalized());
    EXPECT_EQ(r.metadata("test").value_or(""), "every type");
    EXPECT_EQ(r.integrity_check(), "ok");
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const auto& t = r.topic(ws[i].topic);
      EXPECT_EQ(t.type_name, std::string(ws[i].type->type_name));
      std::uint64_t k = 0;
      r.for_each_message({{t.id}, std::nullopt, std::nullopt}, [&](const MessageRecord& m) {
        EXPECT_EQ(std::vector<std::uint8_t>(m.data.begin(), m.data.end()), ws[i].bytes(k)) << t.name << " " << k;
        EXPECT_EQ(m.source_ns, source_ts(i, k)) << t.name;
        EXPECT_EQ(m.sequence, k + 1) << t.name;
        EXPECT_EQ(m.frame_seq.value_or(999), k) << t.name;
        EXPECT_GT(m.reception_ns, 0);
        ++k;
        return true;
      });
      EXPECT_EQ(k, kN) << t.name;
    }
    EXPECT_TRUE(r.losses().empty());

    // MCAP, read back by @mcap/core + @foxglove/omgidl-*; values against the known inputs.
    const auto res = export_mcap(r, (dir / "every.mcap").string(), {});
    EXPECT_EQ(res.messages, kN * ws.size());
    nlohmann::json expected;
    expected["topics"] = nlohmann::json::object();
    JsonStyle js;
    js.int64_as_string = true;
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const auto& t = r.topic(ws[i].topic);
      auto& e = expected["topics"][t.name];
      e["type"] = t.type_name;
      e["messages"] = nlohmann::json::array();
      std::uint64_t k = 0;
      r.for_each_message({{t.id}, std::nullopt, std::nullopt}, [&](const MessageRecord& m) {
        const auto known = ws[i].bytes(k);  // the value published, not the file's
        e["messages"].push_back({{"log_time", std::to_string(m.reception_ns)},
                                 {"publish_time", std::to_string(source_ts(i, k))},
                                 {"sequence", std::to_string(m.sequence)},
                                 {"value", *to_json(*ws[i].type, known, js)}});
        ++k;
        return true;
      });
    }
    write_file(dir / "expected.json", expected.dump());
  }
  EXPECT_TRUE(transport::fastdds_shm_files_of_this_process().empty());
  {
    const auto why = node_unavailable();
    HIL_REQUIRE_PREREQUISITE(why.empty(), "MCAP read-back by the Node.js readers skipped: " + why);
  }
  std::string out;
  EXPECT_EQ(check_mcap(dir / "every.mcap", dir / "expected.json", dir / "node.log", out), 0) << out;
  EXPECT_NE(out.find("\"compared\":" + std::to_string(kN * 11)), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(RecordDds, PauseResumeStopStart) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("pause");
  {
    transport::Participant pub(loopback(132, "pub"));
    transport::Participant recp(loopback(132, "rec"));
    transport::Writer<hil_idl::PlantState> w(pub, "hil/plant_state", deep_qos());
    RecorderOptions o;
    o.path = (dir / "a.db3").string();
    Recorder rec(recp, {{"hil/plant_state", find_type("PlantState"), deep_qos(), rig::observer_qos(deep_qos())}}, o);
    ASSERT_TRUE(rec.wait_matched(15s));
    ASSERT_TRUE(w.wait_for_matched(1, 15s));
    std::uint64_t k = 0;
    auto publish = [&](int n) {
      for (int i = 0; i < n; ++i) ASSERT_TRUE(w.write(plant_state(k++)));
      ASSERT_TRUE(w.core().wait_for_acknowledgments(std::chrono::seconds(5)));
    };
    publish(5);
    EXPECT_TRUE(rec.drain(100ms, 5s));
    rec.pause();
    EXPECT_EQ(rec.state(), RecorderState::paused);
    publish(4);
    rec.resume();
    publish(6);
    EXPECT_TRUE(rec.drain(100ms, 5s));
    rec.stop("first part");
    publish(2);  // stopped: not recorded, counted
    rec.start((dir / "b.db3").string());
    publish(3);
    EXPECT_TRUE(rec.drain(100ms, 5s));
    const auto c = rec.counters()[0];
    EXPECT_EQ(c.recorded, 3U);
    EXPECT_GE(c.not_recorded, 2U);
  }  // destroying the recorder closes b.db3
  SessionReader a((dir / "a.db3").string());
  EXPECT_EQ(a.message_count(), 11U);
  const auto s = a.summaries()[0];
  EXPECT_EQ(s.paused_dropped, 4U);
  EXPECT_EQ(s.sequence_gap_samples, 0U) << "a pause is not a loss";
  std::vector<std::string> kinds;
  for (const auto& e : a.events()) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"start", "pause", "resume", "stop"}));
  SessionReader b((dir / "b.db3").string());
  EXPECT_EQ(b.message_count(), 3U);
  EXPECT_TRUE(b.finalized());
  fs::remove_all(dir);
}

/// Publishes SensorFrames at `rate_hz` until `stop`; records when each was written.
struct Publisher {
  std::vector<Clock::time_point> written;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> failures{0};
  void run(transport::Writer<hil_idl::SensorFrame>& w, double rate_hz, std::uint64_t max) {
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
    auto next = Clock::now();
    for (std::uint64_t k = 0; k < max && !stop.load(); ++k) {
      if (!w.write(sensor_frame(k))) failures.fetch_add(1);
      written.push_back(Clock::now());
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
};

TEST(RecordProcess, SigkillLeavesReadableFile) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("sigkill");
  const auto rig_file = write_rig(dir, 133);
  const auto rig = rig::load_rig(rig_file.string());
  const fs::path session = dir / "killed.db3";
  Process recorder({bin("hil-record"), "--rig", rig_file.string(), "--out", session.string(), "--topics",
                    "sensor_frame", "--flush-ms", "100"},
                   dir / "record.log");
  Publisher pub;
  Clock::time_point killed_at;
  std::set<std::string> held;  // what the recorder had in /dev/shm
  {
    transport::Participant p(loopback(133, "sigkill_pub"));
    transport::Writer<hil_idl::SensorFrame> w(p, "hil/sensor_frame", rig.qos_of(rig::Topic::sensor_frame));
    ASSERT_TRUE(w.wait_for_matched(1, 30s)) << recorder.output();
    std::this_thread::sleep_for(300ms);  // the recorder's writer thread is up
    std::thread t([&] { pub.run(w, 1000.0, 100000); });
    std::this_thread::sleep_for(2000ms);
    held = transport::ShmSweep::used_by(recorder.pid());
    recorder.signal(SIGKILL);  // while samples keep coming
    killed_at = Clock::now();
    std::this_thread::sleep_for(200ms);
    pub.stop = true;
    t.join();
    EXPECT_EQ(recorder.wait(5s), 128 + SIGKILL);
  }
  // Everything written more than flush period + delivery before the kill is in the file.
  const auto margin = 600ms;
  std::uint64_t must = 0;
  for (const auto& t : pub.written) {
    if (t < killed_at - margin) ++must;
  }
  ASSERT_GT(must, 200U) << "the publisher could not keep 1 kHz";
  SessionReader r(session.string());
  EXPECT_FALSE(r.finalized());
  const auto& topic = r.topic("hil/sensor_frame");
  std::uint64_t k = 0;
  bool contiguous = true, same = true;
  r.for_each_message({{topic.id}, std::nullopt, std::nullopt}, [&](const MessageRecord& m) {
    contiguous = contiguous && m.sequence == k + 1 && m.frame_seq.value_or(~0ULL) == k;
    same = same && std::vector<std::uint8_t>(m.data.begin(), m.data.end()) == encode_cdr(sensor_frame(k));
    ++k;
    return true;
  });
  EXPECT_GE(k, must) << "samples published " << pub.written.size() << ", in the file " << k;
  EXPECT_LE(k, pub.written.size());
  EXPECT_TRUE(contiguous) << "a hole in what was flushed";
  EXPECT_TRUE(same);
  EXPECT_TRUE(r.losses().empty());
  const auto info = run({bin("hil-bag"), "info", session.string()}, dir / "info.log");
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("NOT finalized"), std::string::npos) << info.output;
  const auto exp = run({bin("hil-bag"), "export", session.string(), "--csv", (dir / "csv").string()}, dir / "exp.log");
  EXPECT_EQ(exp.code, 0) << exp.output;
  EXPECT_TRUE(transport::fastdds_shm_files_of_this_process().empty());
  // The rig file's transport is UDP only: a killed recorder leaves nothing in /dev/shm.
  EXPECT_TRUE(held.empty()) << *held.begin();
  for (const auto& f : held) EXPECT_FALSE(fs::exists("/dev/shm/" + f)) << "left behind: " << f;
  fs::remove_all(dir);
}

TEST(RecordProcess, FullDiskStopsRecordingRigKeepsRunning) {
  transport::set_intraprocess_delivery(false);
  const auto dir = temp_dir("full");
  const auto rig_file = write_rig(dir, 134);
  const auto rig = rig::load_rig(rig_file.string());
  const fs::path session = dir / "full.db3";
  // The file's size cap is reached exactly like a full disk (SQLITE_FULL).
  Process recorder({bin("hil-record"), "--rig", rig_file.string(), "--out", session.string(), "--topics",
                    "sensor_frame", "--max-size-mb", "1"},
                   dir / "record.log");
  Publisher pub;
  double publish_s = 0;
  {
    transport::Participant p(loopback(134, "full_pub"));
    transport::Writer<hil_idl::SensorFrame> w(p, "hil/sensor_frame", rig.qos_of(rig::Topic::sensor_frame));
    ASSERT_TRUE(w.wait_for_matched(1, 30s)) << recorder.output();
    std::this_thread::sleep_for(300ms);
    const auto t0 = Clock::now();
    pub.run(w, 10000.0, 30000);  // ~3 s, some 4 MB of rows
    publish_s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_TRUE(recorder.wait_for_output("recording stopped", 15s)) << recorder.output();
    EXPECT_TRUE(recorder.running()) << "the recorder must stay up (its readers keep draining the rig)";
    // The rig's writer kept its pace: it never waited on the recorder.
    EXPECT_EQ(pub.failures.load(), 0U);
    EXPECT_LT(publish_s, 12.0);
  }
  recorder.signal(SIGTERM);
  EXPECT_EQ(recorder.wait(15s), 1) << recorder.output();
  const std::string out = recorder.output();
  EXPECT_NE(out.find("full"), std::string::npos) << out;
  SessionReader r(session.string());
  EXPECT_GT(r.message_count(), 1000U);  // what was committed before the cap
  fs::remove_all(dir);
}

TEST(RecordProcess, UnwritablePathAndUnknownTopicAreClearErrors) {
  const auto dir = temp_dir("unwritable");
  const auto rig_file = write_rig(dir, 135);
  auto r = run({bin("hil-record"), "--rig", rig_file.string(), "--out", "/nonexistent_hil_dir/x.db3"}, dir / "a.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  r = run({bin("hil-record"), "--rig", rig_file.string(), "--out", "/proc/hil_cannot_write.db3"}, dir / "b.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot create"), std::string::npos) << r.output;
  r = run({bin("hil-record"), "--rig", rig_file.string(), "--out", (dir / "x.db3").string(), "--topics", "nope"},
          dir / "c.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown rig topic"), std::string::npos) << r.output;
  r = run({bin("hil-record"), "--rig", rig_file.string()}, dir / "d.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no session file"), std::string::npos) << r.output;
  write_file(dir / "bad_record.yaml", read_file(rig_file) + "record: {enabled: true, file: x.db3, flush: 5}\n");
  r = run({bin("hil-record"), "--rig", (dir / "bad_record.yaml").string()}, dir / "e.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("record.flush"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::recording::test
