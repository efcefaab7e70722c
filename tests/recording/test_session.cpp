// The session file, field walks, MCAP writer, comparison rule, queue and the
// record: block, without DDS.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <sched.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <bit>
#include <cmath>
#include <thread>

#include "hil/recording/bounded_queue.h"
#include "hil/recording/cdr.h"
#include "hil/recording/compare.h"
#include "hil/recording/csv_export.h"
#include "hil/recording/mcap.h"
#include "hil/recording/record_config.h"
#include "hil/recording/run_join.h"
#include "hil/recording/session.h"
#include "hil/recording/types.h"
#include "hil/run/run_row.h"
#include "hil/transport/convert.h"
#include "samples.h"
#include "test_support.h"

namespace hil::recording::test {
namespace {

std::vector<std::uint8_t> bytes_of(const hil_idl::PlantState& s) { return encode_cdr(s); }

/// A topic of a registered type, with default QoS.
std::int64_t add_typed_topic(SessionWriter& w, const char* name, const char* type) {
  return w.add_topic(name, type, std::string(find_type(type)->resolved_idl()), qos_to_json({}));
}

/// The four topics a run row joins: truth, state, demand, command (their ids).
std::array<std::int64_t, 4> add_run_topics(SessionWriter& w) {
  return {add_typed_topic(w, "hil/plant_truth", "hil_idl::PlantTruth"),
          add_typed_topic(w, "hil/plant_state", "hil_idl::PlantState"),
          add_typed_topic(w, "hil/force_demand", "hil_idl::ForceDemand"),
          add_typed_topic(w, "hil/valve_command", "hil_idl::ValveCommand")};
}

/// A small finalized session: two topics, 20 messages, a loss.
fs::path make_session(const fs::path& dir, bool finalize = true, const std::string& name = "s.db3") {
  const fs::path p = dir / name;
  SessionWriter w(p.string(), {});
  w.set_metadata("rig_name", "unit");
  const auto* ps = find_type("hil_idl::PlantState");
  const auto* fd = find_type("ForceDemand");
  const auto t1 = w.add_topic("hil/plant_state", std::string(ps->type_name), std::string(ps->resolved_idl()),
                              qos_to_json({}));
  const auto t2 = w.add_topic("hil/force_demand", std::string(fd->type_name), std::string(fd->resolved_idl()),
                              qos_to_json({}));
  const auto w1 = w.add_writer(t1, "00112233445566778899aabbccddeeff", 1);
  const auto w2 = w.add_writer(t2, "ffeeddccbbaa99887766554433221100", 1);
  w.begin();
  for (std::uint64_t k = 0; k < 10; ++k) {
    const auto a = bytes_of(plant_state(k));
    w.add_message(t1, w1, 100 + static_cast<std::int64_t>(k), 1000 + 10 * static_cast<std::int64_t>(k), k + 1, k, a);
    const auto b = encode_cdr(force_demand(k));
    w.add_message(t2, w2, 200 + static_cast<std::int64_t>(k), 1005 + 10 * static_cast<std::int64_t>(k), k + 1, k, b);
  }
  w.add_loss(t1, "sequence_gap", w1, 11, 3, 5000);
  w.add_event(1, "start", p.string());
  w.commit();
  if (finalize) {
    w.finalize();
  } else {
    w.close();
  }
  return p;
}

TEST(Session, WriteReadRoundTrip) {
  const auto dir = temp_dir("roundtrip");
  const auto p = make_session(dir);
  SessionReader r(p.string());
  EXPECT_TRUE(r.finalized());
  EXPECT_EQ(r.metadata("rig_name").value_or(""), "unit");
  EXPECT_EQ(r.metadata("format").value_or(""), "hil-session");
  ASSERT_EQ(r.topics().size(), 2U);
  EXPECT_EQ(r.topic("plant_state").name, "hil/plant_state");  // a rig key works too
  EXPECT_EQ(r.topic("hil/force_demand").type_name, "hil_idl::ForceDemand");
  EXPECT_NE(r.topic("hil/force_demand").type_idl.find("struct ForceDemand"), std::string::npos);
  EXPECT_NE(r.topic("hil/force_demand").type_idl.find("struct FrameStamp"), std::string::npos);  // self-contained
  std::vector<std::int64_t> times;
  std::uint64_t k = 0;
  r.for_each_message({{r.topic("hil/plant_state").id}, std::nullopt, std::nullopt}, [&](const MessageRecord& m) {
    times.push_back(m.reception_ns);
    EXPECT_EQ(std::vector<std::uint8_t>(m.data.begin(), m.data.end()), bytes_of(plant_state(k)));
    EXPECT_EQ(m.frame_seq.value_or(999), k);
    EXPECT_EQ(m.sequence, k + 1);
    ++k;
    return true;
  });
  EXPECT_EQ(k, 10U);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_EQ(r.message_count(), 20U);
  EXPECT_EQ(r.message_count({{}, 1000, 1050}), 11U);
  const auto s = r.summaries();
  ASSERT_EQ(s.size(), 2U);
  EXPECT_EQ(s[0].count, 10U);
  EXPECT_EQ(s[0].sequence_gap_samples, 3U);
  EXPECT_EQ(s[1].sequence_gap_samples, 0U);
  EXPECT_NEAR(s[0].rate_hz(), 9.0 / 90e-9, 1.0);
  EXPECT_EQ(r.losses().size(), 1U);
  EXPECT_EQ(r.integrity_check(), "ok");
  const auto [a, b] = r.time_range();
  EXPECT_EQ(a, 1000);
  EXPECT_EQ(b, 1095);
  fs::remove_all(dir);
}

TEST(Session, UnfinalizedFileStillOpens) {
  const auto dir = temp_dir("unfinalized");
  const auto p = make_session(dir, false);
  SessionReader r(p.string());
  EXPECT_FALSE(r.finalized());
  EXPECT_EQ(r.message_count(), 20U);
  fs::remove_all(dir);
}

std::string error_of(const std::string& path) {
  try {
    SessionReader r(path);
    r.summaries();
    const auto check = r.integrity_check();
    if (check != "ok") return "integrity: " + check;
  } catch (const SessionError& e) {
    return e.what();
  }
  return "";
}

TEST(Session, BadFilesGiveClearErrors) {
  const auto dir = temp_dir("badfiles");
  EXPECT_NE(error_of((dir / "missing.db3").string()).find("no such file"), std::string::npos);
  write_file(dir / "empty.db3", "");
  EXPECT_NE(error_of((dir / "empty.db3").string()).find("empty file"), std::string::npos);
  write_file(dir / "text.db3", "this is not a database, just some text that is long enough to be read, more than 100 "
                                "bytes of it, so the header check is what fails and nothing else\n");
  EXPECT_NE(error_of((dir / "text.db3").string()).find("not a session file"), std::string::npos);
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "other.db3").c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    EXPECT_NE(error_of((dir / "other.db3").string()).find("not a session file"), std::string::npos);
  }
  const auto good = make_session(dir);
  const std::string bytes = read_file(good);
  write_file(dir / "trunc.db3", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(error_of((dir / "trunc.db3").string()).find("truncated"), std::string::npos) << error_of((dir / "trunc.db3").string());
  write_file(dir / "trunc50.db3", bytes.substr(0, 50));
  EXPECT_NE(error_of((dir / "trunc50.db3").string()).find("truncated"), std::string::npos);
  {
    std::string corrupt = bytes;
    for (std::size_t i = 4096; i < corrupt.size(); i += 7) corrupt[i] = static_cast<char>(0xA5);
    write_file(dir / "corrupt.db3", corrupt);
    const std::string e = error_of((dir / "corrupt.db3").string());
    EXPECT_TRUE(e.find("corrupt") != std::string::npos || e.find("integrity") != std::string::npos ||
                e.find("malformed") != std::string::npos)
        << e;
  }
  for (const int version : {kSessionFormatVersion - 1, kSessionFormatVersion + 1}) {
    // Another format's file: refused by name (an older one's messages no longer decode).
    const auto other = dir / ("format" + std::to_string(version) + ".db3");
    write_file(other, bytes);
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, ("PRAGMA user_version = " + std::to_string(version)).c_str(), nullptr, nullptr, nullptr);
    sqlite3_close(db);
    const std::string e = error_of(other.string());
    EXPECT_NE(e.find("session format " + std::to_string(version) + " is " +
                     (version < kSessionFormatVersion ? "older" : "newer")),
              std::string::npos)
        << e;
  }
  {
    SessionReader r(good.string());
    try {
      r.topic("hil/nope");
      FAIL() << "no error";
    } catch (const UnknownTopicError& e) {
      EXPECT_NE(std::string(e.what()).find("no topic 'hil/nope'"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("hil/plant_state"), std::string::npos);  // lists what there is
    }
  }
  fs::remove_all(dir);
}

TEST(Session, CreateErrors) {
  const auto dir = temp_dir("create");
  make_session(dir);
  try {
    SessionWriter w((dir / "s.db3").string(), {});
    FAIL();
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("exists"), std::string::npos);
  }
  SessionWriter::Options o;
  o.overwrite = true;
  EXPECT_NO_THROW(SessionWriter((dir / "s.db3").string(), o));
  try {
    SessionWriter w((dir / "no" / "such" / "dir.db3").string(), {});
    FAIL();
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Session, SizeCapActsAsFullDisk) {
  const auto dir = temp_dir("cap");
  SessionWriter::Options o;
  o.max_bytes = 256 * 1024;
  SessionWriter w((dir / "cap.db3").string(), o);
  const auto* ps = find_type("PlantState");
  const auto t = w.add_topic("hil/plant_state", "hil_idl::PlantState", std::string(ps->resolved_idl()), qos_to_json({}));
  const auto wr = w.add_writer(t, "g", 1);
  bool full = false;
  try {
    for (std::uint64_t k = 0; k < 100000; ++k) {
      if (k % 100 == 0) w.begin();
      const auto b = bytes_of(plant_state(k));
      w.add_message(t, wr, 0, static_cast<std::int64_t>(k), k, k, b);
      if (k % 100 == 99) w.commit();
    }
  } catch (const SessionError& e) {
    full = e.disk_full();
    EXPECT_NE(std::string(e.what()).find("full"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(full);
  w.close();
  SessionReader r((dir / "cap.db3").string());
  EXPECT_GT(r.message_count(), 100U);  // what was committed before is there
  fs::remove_all(dir);
}

/// Issue 20, case 12: a session still in WAL mode (its recorder running or
/// killed) copied without its -wal file names the missing log, not "not a
/// session" or "truncated"; with the log copied too it opens.
TEST(Session, CopiedWithoutItsLogNamesTheLog) {
  const auto dir = temp_dir("nowal");
  const std::string live = (dir / "live.db3").string();
  SessionWriter w(live, {});
  const auto* ps = find_type("PlantState");
  const auto t = w.add_topic("hil/plant_state", "hil_idl::PlantState", std::string(ps->resolved_idl()), qos_to_json({}));
  const auto wr = w.add_writer(t, "g", 1);
  w.begin();
  for (std::uint64_t k = 0; k < 50; ++k) w.add_message(t, wr, 0, static_cast<std::int64_t>(k), k, k, bytes_of(plant_state(k)));
  w.commit();
  ASSERT_TRUE(fs::exists(live + "-wal"));
  fs::copy_file(live, dir / "alone.db3");
  const std::string err = error_of((dir / "alone.db3").string());
  EXPECT_NE(err.find("alone.db3-wal"), std::string::npos) << err;
  EXPECT_NE(err.find("WAL mode"), std::string::npos) << err;
  fs::copy_file(live, dir / "both.db3");
  fs::copy_file(live + "-wal", dir / "both.db3-wal");
  EXPECT_EQ(error_of((dir / "both.db3").string()), "");
  SessionReader r((dir / "both.db3").string());
  EXPECT_EQ(r.message_count(), 50U);
  w.close();
  fs::remove_all(dir);
}

/// Issue 20, case 9: a session recorded until a real file system is full
/// (ENOSPC from the kernel, not the writer's own size cap) must open, with
/// what was committed, not be called truncated. A 1 MiB tmpfs in a private
/// mount namespace of a forked child (nothing outside the child sees it);
/// the child reports "<messages committed> <messages read>" or the error.
TEST(Session, RealDiskFullSessionOpens) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root (mounts a 1 MiB tmpfs in a private mount namespace)";
  const auto dir = temp_dir("diskfull");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    auto report = [&](const std::string& text) {
      (void)!write(fds[1], text.data(), text.size());
      _exit(0);
    };
    if (unshare(CLONE_NEWNS) != 0 || mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=1m") != 0) {
      report(std::string("setup: ") + std::strerror(errno));
    }
    const std::string path = (dir / "full.db3").string();
    std::uint64_t committed = 0;
    std::string error;
    try {
      SessionWriter w(path, {});
      const auto* ps = find_type("PlantState");
      const auto t = w.add_topic("hil/plant_state", "hil_idl::PlantState", std::string(ps->resolved_idl()),
                                 qos_to_json({}));
      const auto wr = w.add_writer(t, "g", 1);
      for (std::uint64_t k = 0; k < 1000000; ++k) {
        if (k % 100 == 0) w.begin();
        w.add_message(t, wr, 0, static_cast<std::int64_t>(k), k, k, bytes_of(plant_state(k)));
        if (k % 100 == 99) {
          w.commit();
          committed = k + 1;
        }
      }
    } catch (const SessionError& e) {
      error = e.disk_full() ? "" : e.what();
    }
    if (!error.empty()) report("write: " + error);
    try {
      SessionReader r(path);
      const auto check = r.integrity_check();
      report(std::to_string(committed) + " " + std::to_string(r.message_count()) + " " + check);
    } catch (const SessionError& e) {
      report(std::string("read: ") + e.what());
    }
  }
  close(fds[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  fs::remove_all(dir);
  std::uint64_t committed = 0, read_back = 0;
  char check[16] = {};
  ASSERT_EQ(std::sscanf(out.c_str(), "%lu %lu %15s", &committed, &read_back, check), 3) << out;
  EXPECT_GT(committed, 100U) << out;
  EXPECT_GE(read_back, committed) << "every committed message is in the file: " << out;
  EXPECT_STREQ(check, "ok");
}

TEST(Types, FlattenAndJson) {
  const auto* t = find_type("hil_idl::SensorFrame");
  ASSERT_NE(t, nullptr);
  const auto b = encode_cdr(sensor_frame(5));
  std::vector<Field> f;
  ASSERT_TRUE(flatten(*t, b, f));
  ASSERT_EQ(f.size(), 11U);
  EXPECT_EQ(f[0].name, "stamp.frame_seq");
  EXPECT_EQ(f[0].u, 5U);
  EXPECT_EQ(f[1].name, "stamp.frame_stamp_ns");
  EXPECT_EQ(f[2].name, "t_s");
  EXPECT_EQ(f[3].name, "raw[0]");
  EXPECT_EQ(f[10].name, "raw[7]");
  EXPECT_EQ(std::bit_cast<std::uint64_t>(f[3].f), std::bit_cast<std::uint64_t>(sensor_frame(5).raw()[0]));
  EXPECT_EQ(t->frame_seq(b).value_or(0), 5U);

  const auto* h = find_type("Health");
  const auto hb = encode_cdr(health(3));
  ASSERT_TRUE(flatten(*h, hb, f));
  bool seq = false;
  for (const auto& x : f) {
    if (x.name == "deadline_missed_offered") {
      seq = true;
      EXPECT_EQ(x.kind, Field::Kind::text);
      EXPECT_NE(x.s.find("\"topic\":\"hil/topic_0\""), std::string::npos) << x.s;
      EXPECT_NE(x.s.find("18446744073709551615"), std::string::npos) << x.s;
    }
  }
  EXPECT_TRUE(seq);
  JsonStyle js;
  js.int64_as_string = true;
  const auto j = to_json(*h, hb, js);
  ASSERT_TRUE(j);
  EXPECT_EQ((*j)["deadline_missed_offered"].size(), 3U);
  EXPECT_EQ((*j)["deadline_missed_offered"][0]["count"], "18446744073709551615");
  EXPECT_EQ((*j)["stamp"]["frame_seq"], "3");
  EXPECT_EQ((*j)["process"], health(3).process().to_string());

  // Bytes that do not decode.
  std::vector<std::uint8_t> junk{0, 1, 0, 0, 1, 2};
  EXPECT_FALSE(flatten(*t, junk, f));
  EXPECT_FALSE(to_json(*t, junk).has_value());
  // Every rig type is known and has its IDL.
  for (const char* n : {"SensorFrame", "PlantState", "PlantTruth", "RoadSample", "ForceDemand", "ValveCommand",
                        "Gains", "RigCommand", "RigStatus", "Health"}) {
    const auto* x = find_type(n);
    ASSERT_NE(x, nullptr) << n;
    EXPECT_NE(x->resolved_idl().find(std::string("struct ") + n), std::string::npos) << n;
  }
}

TEST(Types, QosJsonRoundTrip) {
  transport::QosConfig q;
  q.reliability = transport::Reliability::best_effort;
  q.history = transport::History::keep_all;
  q.depth = 17;
  q.durability = transport::Durability::transient_local;
  q.deadline_s = 0.004;
  q.liveliness = transport::Liveliness::manual_by_topic;
  q.lease_duration_s = 1.5;
  q.data_sharing = transport::DataSharing::off;
  EXPECT_EQ(qos_from_json(qos_to_json(q)), q);
  EXPECT_EQ(qos_from_json(qos_to_json({})), transport::QosConfig{});
  EXPECT_THROW(qos_from_json(nlohmann::json{{"reliability", "sometimes"}}), std::invalid_argument);
}

std::uint64_t le(const std::string& s, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

TEST(Mcap, LayoutAndCrcs) {
  const auto dir = temp_dir("mcap");
  const auto session = make_session(dir);
  SessionReader r(session.string());
  McapExportOptions o;
  o.chunk_size = 300;  // several chunks
  const auto res = export_mcap(r, (dir / "x.mcap").string(), o);
  EXPECT_EQ(res.messages, 20U);
  EXPECT_GT(res.chunks, 2U);
  const std::string f = read_file(dir / "x.mcap");
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 64U);
  EXPECT_EQ(f.substr(0, 8), magic);
  EXPECT_EQ(f.substr(f.size() - 8), magic);
  // Footer: opcode 0x02, length 20, summary_start, summary_offset_start, summary_crc.
  const std::size_t footer = f.size() - 8 - 29;
  EXPECT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
  EXPECT_EQ(le(f, footer + 1, 8), 20U);
  const std::uint64_t summary_start = le(f, footer + 9, 8);
  const std::uint64_t summary_offset_start = le(f, footer + 17, 8);
  const auto crc = static_cast<std::uint32_t>(le(f, footer + 25, 4));
  EXPECT_GT(summary_offset_start, summary_start);
  const std::span<const std::uint8_t> all(reinterpret_cast<const std::uint8_t*>(f.data()), f.size());
  EXPECT_EQ(crc32(0, all.subspan(summary_start, footer + 25 - summary_start)), crc);
  // DataEnd just before the summary, with the CRC of everything before it.
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(static_cast<unsigned char>(f[data_end]), 0x0F);
  EXPECT_EQ(static_cast<std::uint32_t>(le(f, data_end + 9, 4)), crc32(0, all.subspan(0, data_end)));
  // CRC-32 of "123456789" is the standard check value.
  const std::string nine = "123456789";
  EXPECT_EQ(crc32(0, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(nine.data()), 9)),
            0xCBF43926u);
  fs::remove_all(dir);
}

TEST(Compare, FieldsUnderTolerances) {
  CompareOptions o;
  o.default_tolerance = {1e-9, 0.0};
  o.tolerances["s"] = {0.5, 0.0};
  o.tolerances["hil/force_demand:df_d_nps"] = {0.0, 0.1};
  const auto* t = find_type("ForceDemand");
  std::vector<Field> rec, got;
  auto a = force_demand(4);
  a.f_d_n(100.0);
  a.s(1.0);
  a.df_d_nps(10.0);
  a.ddf_d_nps2(std::nan(""));
  auto b = a;
  ASSERT_TRUE(flatten(*t, encode_cdr(a), rec));
  ASSERT_TRUE(flatten(*t, encode_cdr(b), got));
  CompareReport r;
  compare_fields("hil/force_demand", 4, rec, got, o, r);
  EXPECT_EQ(r.fields_failed, 0U);  // NaN == NaN
  b.s(1.4);          // within 0.5
  b.df_d_nps(10.9);  // within 10 %
  ASSERT_TRUE(flatten(*t, encode_cdr(b), got));
  compare_fields("hil/force_demand", 5, rec, got, o, r);
  EXPECT_EQ(r.fields_failed, 0U);
  b.f_d_n(100.001);
  b.saturated(!a.saturated());
  ASSERT_TRUE(flatten(*t, encode_cdr(b), got));
  compare_fields("hil/force_demand", 6, rec, got, o, r);
  EXPECT_EQ(r.fields_failed, 2U);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->frame, 6U);
  EXPECT_EQ(r.first->field, "f_d_n");
  ASSERT_TRUE(r.largest);
  EXPECT_EQ(r.largest->field, "saturated");  // a boolean mismatch exceeds any tolerance
  EXPECT_NE(r.text().find("f_d_n"), std::string::npos);
  EXPECT_EQ(parse_tolerance("1e-6:2e-3").rel, 2e-3);
  EXPECT_THROW(parse_tolerance("abc"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance("-1"), std::invalid_argument);
}

TEST(Queue, ProducersConsumerLoseNothingUntilFull) {
  struct S {
    int producer = 0;
    int value = 0;
  };
  BoundedQueue<S> q(1024);
  EXPECT_EQ(q.capacity(), 1024U);
  constexpr int kPer = 50000;
  std::atomic<int> dropped{0};
  std::vector<std::thread> ps;
  for (int p = 0; p < 3; ++p) {
    ps.emplace_back([&, p] {
      for (int i = 0; i < kPer; ++i) {
        while (!q.try_push([&](S& s) {
          s.producer = p;
          s.value = i;
        })) {
          dropped.fetch_add(1);
          std::this_thread::yield();
        }
      }
    });
  }
  std::vector<int> next(3, 0);
  int got = 0;
  bool order = true;
  while (got < 3 * kPer) {
    q.try_pop([&](S& s) {
      order = order && s.value == next[static_cast<std::size_t>(s.producer)];
      next[static_cast<std::size_t>(s.producer)] = s.value + 1;
      ++got;
    });
  }
  for (auto& t : ps) t.join();
  EXPECT_TRUE(order);  // per producer FIFO
  EXPECT_EQ(got, 3 * kPer);
  EXPECT_FALSE(q.try_pop([](S&) {}));
  // Full: try_push fails at once.
  for (int i = 0; i < 1024; ++i) EXPECT_TRUE(q.try_push([](S&) {}));
  EXPECT_FALSE(q.try_push([](S&) {}));
}

TEST(RecordConfig, StrictParse) {
  EXPECT_FALSE(RecordConfig::parse(YAML::Node(), "rig.yaml").enabled);
  const auto c = RecordConfig::parse(YAML::Load("{enabled: true, file: x.db3, topics: [plant_state, hil/gains], "
                                                "exclude: [health], extra: ['bench/fast:SensorFrame'], flush_ms: 50}"),
                                     "rig.yaml");
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.file, "x.db3");
  EXPECT_EQ(c.topics.size(), 2U);
  EXPECT_EQ(c.flush_ms, 50);
  auto error = [](const std::string& y) {
    try {
      RecordConfig::parse(YAML::Load(y), "rig.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("{enabled: true}").find("record.file"), std::string::npos);
  EXPECT_NE(error("{file: a, flush: 3}").find("record.flush"), std::string::npos);
  EXPECT_NE(error("{file: a, flush_ms: 0}").find("record.flush_ms"), std::string::npos);
  EXPECT_NE(error("{topics: [nope]}").find("unknown rig topic"), std::string::npos);
  EXPECT_NE(error("{extra: ['x:NoType']}").find("unknown type"), std::string::npos);
  EXPECT_NE(error("{enabled: maybe}").find("record.enabled"), std::string::npos);
}

TEST(RunJoin, RowsPerFrameWithTheGainsRule) {
  const auto dir = temp_dir("join");
  const fs::path p = dir / "j.db3";
  {
    SessionWriter w(p.string(), {});
    w.set_metadata("controller_cascade", "1");
    w.set_metadata("controller_tuned", "1");
    w.set_metadata("step_count", "4");
    w.set_metadata("initial_gains", R"({"lambda1":25,"lambda2":10,"lambda3":1,"lambda4":1,"lambda5":10,)"
                                    R"("eps_force":20,"phi_force":1,"eps_valve":100000,"phi_valve":500})");
    const auto [tt, ts, td, tc] = add_run_topics(w);
    const auto tg = add_typed_topic(w, "hil/gains", "hil_idl::Gains");
    w.begin();
    std::int64_t t = 0;
    for (std::uint64_t k = 0; k < 4; ++k) {
      w.add_message(tt, 1, 0, ++t, k, k, encode_cdr(plant_truth(k)));
      w.add_message(ts, 2, 0, ++t, k, k, encode_cdr(plant_state(k)));
      w.add_message(td, 3, 0, ++t, k, k, encode_cdr(force_demand(k)));
      if (k != 2) w.add_message(tc, 4, 0, ++t, k, k, encode_cdr(valve_command(k)));  // frame 2 incomplete
      auto g = gains(k);
      g.lambda3(2.0 + static_cast<double>(k));
      w.add_message(tg, 5, 0, ++t, k, k, encode_cdr(g));
    }
    w.commit();
    w.finalize();
  }
  SessionReader r(p.string());
  const auto params = join_params(r);
  EXPECT_TRUE(params.cascade);
  EXPECT_TRUE(params.tuned);
  EXPECT_EQ(params.expected_rows, 4U);
  EXPECT_EQ(params.initial.lambda1, 25.0);
  std::vector<run::RunRow> rows;
  const auto counts = join_run(r, params, [&](const run::RunRow& row) { rows.push_back(row); });
  EXPECT_EQ(counts.rows, 3U);
  EXPECT_EQ(counts.incomplete, 1U);
  EXPECT_EQ(counts.gains_sets, 4U);
  ASSERT_EQ(rows.size(), 3U);
  // Row 0: the initial gains; row 1: the set stamped 0; row 3: the set stamped 2.
  EXPECT_EQ(rows[0].lambda1, 25.0);
  EXPECT_EQ(rows[0].lambda3, 1.0);
  EXPECT_EQ(rows[1].lambda3, 2.0);
  EXPECT_EQ(rows[2].lambda3, 4.0);
  Gains initial;
  initial.lambda1 = 25;
  initial.lambda2 = 10;
  initial.lambda3 = 1;
  initial.lambda4 = 1;
  initial.lambda5 = 10;
  initial.eps_force = 20;
  initial.phi_force = 1;
  initial.eps_valve = 1e5;
  initial.phi_valve = 500;
  const auto expect0 = run::make_row(transport::from_idl(plant_truth(0)), transport::from_idl(plant_state(0)),
                                     transport::from_idl(force_demand(0)), transport::from_idl(valve_command(0)),
                                     initial);
  const auto a = run::row_values(rows[0]);
  const auto b = run::row_values(expect0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << run::kRunColumns[i];
  }
  fs::remove_all(dir);
}

/// Issue 20, case 12: an undecodable message is counted once across the
/// per-topic CSV and run.csv, named by topic and id, and left out of MCAP
/// (not copied silently).
TEST(Export, UndecodableMessageCountedOnceAndNamed) {
  const auto dir = temp_dir("undecodable");
  const fs::path p = dir / "u.db3";
  {
    SessionWriter w(p.string(), {});
    w.set_metadata("step_count", "3");
    const auto [tt, ts, td, tc] = add_run_topics(w);
    w.begin();
    std::int64_t t = 0;
    for (std::uint64_t k = 0; k < 3; ++k) {
      w.add_message(tt, 1, 0, ++t, k, k, encode_cdr(plant_truth(k)));
      w.add_message(ts, 2, 0, ++t, k, k, encode_cdr(plant_state(k)));
      w.add_message(td, 3, 0, ++t, k, k, encode_cdr(force_demand(k)));
      if (k == 1) {
        const std::vector<std::uint8_t> junk = {0x00, 0x01, 0x00, 0x00, 0x07};  // a CDR header and one byte
        w.add_message(tc, 4, 0, ++t, k, k, junk);
      } else {
        w.add_message(tc, 4, 0, ++t, k, k, encode_cdr(valve_command(k)));
      }
    }
    w.commit();
    w.finalize();
  }
  SessionReader r(p.string());
  const auto csv = export_csv(r, (dir / "csv").string(), {});
  EXPECT_TRUE(csv.run_written);
  EXPECT_EQ(csv.run.rows, 2U);
  EXPECT_EQ(csv.undecodable.total(), 1U) << csv.undecodable.summary();
  ASSERT_EQ(csv.undecodable.by_topic().count("hil/valve_command"), 1U);
  EXPECT_NE(csv.undecodable.summary().find("hil/valve_command: 1"), std::string::npos) << csv.undecodable.summary();
  // The id is the session's: the 8th message written.
  EXPECT_NE(csv.undecodable.summary().find("message id 8)"), std::string::npos) << csv.undecodable.summary();
  const auto mcap = export_mcap(r, (dir / "u.mcap").string(), {});
  EXPECT_EQ(mcap.messages, 11U);
  EXPECT_EQ(mcap.undecodable.total(), 1U);
  EXPECT_EQ(mcap.undecodable.by_topic().count("hil/valve_command"), 1U);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::recording::test
