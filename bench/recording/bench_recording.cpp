// bench_recording: what the recorder sustains and how true replay keeps time,
// against baselines measured in the same run.
//
// BM_RecordRigLoad   every rig topic at 1 kHz plus a synthetic 20 kHz topic
//                    (bench/fast, SensorFrame) for --seconds, through DDS
//                    (another participant, intraprocess delivery off) into a
//                    session file. Counters: samples/s recorded, lost (sequence
//                    gaps + DDS sample lost + queue drops; the target is 0),
//                    then the same rows (read back from the file) inserted by a
//                    bare SQLite loop (prepared INSERT, one transaction per
//                    100 ms of rows, WAL, synchronous NORMAL): raw_rows_per_s and
//                    ratio = recorded rate / raw rate, both on this machine now.
// BM_RecordMaxRate   the synthetic topic alone, stepped up (20k, 40k, 80k,
//                    160k samples/s, 2 s each) until a step loses a sample or
//                    the publisher cannot keep the rate: max_zero_loss_per_s.
// BM_ReplayTiming    a 1 kHz topic recorded as above, replayed with its recorded
//                    timing to a reader in this process: |replayed interval -
//                    recorded interval| at the reader (reception timestamps),
//                    p50 / p99 / max [us] (target p99 <= 100 us), and the
//                    replayer's own publish lateness.
// Every benchmark also reports load1 (the 1-minute load average at its start)
// and cpus: the machine's load is part of the figure.
//
// Not registered with ctest; run by hand or by `hil bench`:
//   bench_recording --benchmark_counters_tabular=true [--seconds=5] [--rt-priority=50]
// (--rt-priority: the replaying thread runs SCHED_FIFO, as `hil replay --rt-priority`.)
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "hil/core/percentile.h"
#include "hil/recording/cdr.h"
#include "hil/recording/recorder.h"
#include "hil/recording/replayer.h"
#include "hil/recording/session.h"
#include "hil/rig/rig_config.h"
#include "hil/rig/topics.h"
#include "hil/transport/transport.h"

namespace {

namespace fs = std::filesystem;
namespace rec = hil::recording;
namespace tr = hil::transport;
using Clock = std::chrono::steady_clock;
using hil::rig::Topic;

constexpr std::uint32_t kDomain = 100;  // not used by any test (tests/recording/test_support.h)
double g_seconds = 5.0;
int g_rt_priority = 0;

double load1() {
  std::ifstream f("/proc/loadavg");
  double l = 0;
  f >> l;
  return l;
}

tr::ParticipantConfig loopback(const std::string& name) {
  tr::ParticipantConfig c;
  c.domain_id = kDomain;
  c.name = name;
  c.interfaces = {"127.0.0.1"};
  c.initial_peers = {"127.0.0.1"};
  return c;
}

/// The synthetic topic's QoS (reliable, a writer keeps this many samples).
tr::QosConfig data_qos() {
  tr::QosConfig q;
  q.depth = 64;
  return q;
}

/// A rig topic's QoS as the rig's own writers have it with one observer
/// attached (the recorder): configs/rigs/realtime.yaml's, with
/// RigConfig::writer_qos_of (the data topics' writers keep
/// timing.observer_depth samples; every topic heartbeats every 0.1 s).
const hil::rig::RigConfig& bench_rig() {
  static const hil::rig::RigConfig rig =
      hil::rig::load_rig(std::string(HIL_SOURCE_DIR) + "/configs/rigs/realtime.yaml", {"timing.observers=1"});
  return rig;
}
tr::QosConfig rig_writer_qos(hil::rig::Topic t) { return bench_rig().writer_qos_of(t); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hil_bench_rec_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const fs::path p = d / name;
  for (const char* s : {"", "-wal", "-shm"}) fs::remove(p.string() + s);
  return p;
}

/// The rig's ten topics plus the synthetic one, as writers.
struct Publishers {
  explicit Publishers(tr::Participant& p)
      : frame(p, "hil/sensor_frame", rig_writer_qos(Topic::sensor_frame)),
        truth(p, "hil/plant_truth", rig_writer_qos(Topic::plant_truth)),
        road(p, "hil/road_sample", rig_writer_qos(Topic::road_sample)),
        state(p, "hil/plant_state", rig_writer_qos(Topic::plant_state)),
        demand(p, "hil/force_demand", rig_writer_qos(Topic::force_demand)),
        command(p, "hil/valve_command", rig_writer_qos(Topic::valve_command)),
        gains(p, "hil/gains", rig_writer_qos(Topic::gains)),
        rig_cmd(p, "hil/rig_command", rig_writer_qos(Topic::rig_command)),
        status(p, "hil/rig_status", rig_writer_qos(Topic::rig_status)),
        health(p, "hil/health", rig_writer_qos(Topic::health)),
        fast(p, "bench/fast", data_qos()) {}

  bool matched() {
    const auto t = std::chrono::seconds(15);
    return frame.wait_for_matched(1, t) && truth.wait_for_matched(1, t) && road.wait_for_matched(1, t) &&
           state.wait_for_matched(1, t) && demand.wait_for_matched(1, t) && command.wait_for_matched(1, t) &&
           gains.wait_for_matched(1, t) && rig_cmd.wait_for_matched(1, t) && status.wait_for_matched(1, t) &&
           health.wait_for_matched(1, t) && fast.wait_for_matched(1, t);
  }

  /// One 1 kHz tick of every rig topic.
  void rig_tick(std::uint64_t k) {
    hil_idl::FrameStamp s;
    s.frame_seq(k);
    s.frame_stamp_ns(static_cast<std::int64_t>(k) * 1'000'000);
    f_.stamp(s);
    f_.raw()[0] = static_cast<double>(k);
    frame.write(f_);
    t_.stamp(s);
    truth.write(t_);
    r_.stamp(s);
    road.write(r_);
    st_.stamp(s);
    state.write(st_);
    d_.stamp(s);
    demand.write(d_);
    c_.stamp(s);
    command.write(c_);
    g_.stamp(s);
    g_.gains_seq(k);
    gains.write(g_);
    rc_.stamp(s);
    rc_.kind(hil_idl::RIG_CMD_RESUME);
    rc_.target("nobody");
    rig_cmd.write(rc_);
    rs_.stamp(s);
    rs_.process("bench");
    status.write(rs_);
    h_.stamp(s);
    h_.process("bench");
    health.write(h_);
  }
  void fast_sample(std::uint64_t k) {
    hil_idl::FrameStamp s;
    s.frame_seq(k);
    ff_.stamp(s);
    ff_.raw()[1] = static_cast<double>(k);
    fast.write(ff_);
  }

  tr::Writer<hil_idl::SensorFrame> frame;
  tr::Writer<hil_idl::PlantTruth> truth;
  tr::Writer<hil_idl::RoadSample> road;
  tr::Writer<hil_idl::PlantState> state;
  tr::Writer<hil_idl::ForceDemand> demand;
  tr::Writer<hil_idl::ValveCommand> command;
  tr::Writer<hil_idl::Gains> gains;
  tr::Writer<hil_idl::RigCommand> rig_cmd;
  tr::Writer<hil_idl::RigStatus> status;
  tr::Writer<hil_idl::Health> health;
  tr::Writer<hil_idl::SensorFrame> fast;

 private:
  hil_idl::SensorFrame f_, ff_;
  hil_idl::PlantTruth t_;
  hil_idl::RoadSample r_;
  hil_idl::PlantState st_;
  hil_idl::ForceDemand d_;
  hil_idl::ValveCommand c_;
  hil_idl::Gains g_;
  hil_idl::RigCommand rc_;
  hil_idl::RigStatus rs_;
  hil_idl::Health h_;
};

std::vector<rec::RecordTopic> topics(bool rig, bool fast) {
  std::vector<rec::RecordTopic> v;
  const tr::QosConfig reader = hil::rig::observer_qos(data_qos());
  if (rig) {
    const char* types[] = {"SensorFrame", "PlantTruth", "RoadSample", "PlantState", "ForceDemand",
                           "ValveCommand", "Gains", "RigCommand", "RigStatus", "Health"};
    // As the recorder reads a rig (record_config.cpp): the topic's QoS, observer_qos for the reader.
    for (std::size_t i = 0; i < hil::rig::kTopics.size(); ++i) {
      const tr::QosConfig& q = bench_rig().qos_of(hil::rig::kTopics[i].topic);
      v.push_back({std::string(hil::rig::kTopics[i].name), rec::find_type(types[i]), q, hil::rig::observer_qos(q)});
    }
  }
  if (fast) v.push_back({"bench/fast", rec::find_type("SensorFrame"), data_qos(), reader});
  return v;
}

struct RunResult {
  std::uint64_t recorded = 0, lost = 0, published = 0, queue_dropped = 0;
  double seconds = 0;
  bool kept_rate = true;
};

/// Publishes for `seconds`: the rig topics at 1 kHz (if `rig`) and bench/fast
/// at `fast_hz` (in bursts every millisecond); records into `path`.
RunResult run_load(const fs::path& path, bool rig, double fast_hz, double seconds) {
  tr::set_intraprocess_delivery(false);
  RunResult res;
  tr::Participant pub(loopback("bench_pub"));
  Publishers p(pub);
  rec::RecorderOptions o;
  o.path = path.string();
  o.file.overwrite = true;
  // The recorder's participant (and so its DDS receive threads, which inherit
  // the creating thread's policy) and its writer thread, SCHED_FIFO when asked.
  std::unique_ptr<tr::Participant> recp;
  std::unique_ptr<rec::Recorder> recorder_ptr;
  std::thread maker([&] {
    if (g_rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = g_rt_priority;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    }
    recp = std::make_unique<tr::Participant>(loopback("bench_rec"));
    recorder_ptr = std::make_unique<rec::Recorder>(*recp, topics(true, true), o);
  });
  maker.join();
  rec::Recorder& recorder = *recorder_ptr;
  struct Reset {
    std::unique_ptr<rec::Recorder>& r;
    std::unique_ptr<tr::Participant>& p;
    ~Reset() {
      r.reset();
      p.reset();
    }
  } reset{recorder_ptr, recp};
  if (!recorder.wait_matched(std::chrono::seconds(15)) || !p.matched()) {
    res.kept_rate = false;
    return res;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = Clock::now();
  const auto ticks = static_cast<std::uint64_t>(seconds * 1000.0);
  double fast_owed = 0;
  std::uint64_t fk = 0;
  auto next = t0;
  std::uint64_t late_ticks = 0;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (rig) {
      p.rig_tick(k);
      res.published += 10;
    }
    fast_owed += fast_hz / 1000.0;
    while (fast_owed >= 1.0) {
      p.fast_sample(fk++);
      fast_owed -= 1.0;
      ++res.published;
    }
    next += std::chrono::milliseconds(1);
    if (Clock::now() > next + std::chrono::milliseconds(5)) ++late_ticks;
    std::this_thread::sleep_until(next);
  }
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  res.kept_rate = late_ticks < ticks / 20 && res.seconds < seconds * 1.2;
  recorder.drain(std::chrono::milliseconds(300), std::chrono::seconds(20));
  recorder.stop("bench");
  for (const auto& c : recorder.counters()) {
    res.recorded += c.recorded;
    // A DDS sample-lost event and the sequence gap it leaves are the same sample.
    res.lost += std::max(c.sequence_gap_samples, c.dds_samples_lost) + c.queue_dropped;
    res.queue_dropped += c.queue_dropped;
    if (c.sequence_gap_samples + c.queue_dropped > 0) {
      std::fprintf(stderr, "  %s: recorded %llu, missing %llu (dds sample_lost %llu, queue %llu)\n", c.name.c_str(),
                   static_cast<unsigned long long>(c.recorded),
                   static_cast<unsigned long long>(c.sequence_gap_samples),
                   static_cast<unsigned long long>(c.dds_samples_lost),
                   static_cast<unsigned long long>(c.queue_dropped));
    }
  }
  // A sample the recorder never saw at all (none after it) is lost too.
  if (res.recorded + res.lost < res.published) res.lost += res.published - res.recorded - res.lost;
  return res;
}

/// The same rows as `session` holds, inserted by a bare loop. @return rows per second
double raw_insert_rate(const fs::path& session, const fs::path& out) {
  struct Row {
    std::int64_t topic, writer, src, rcv, seq, frame;
    std::vector<std::uint8_t> data;
  };
  std::vector<Row> rows;
  {
    rec::SessionReader r(session.string());
    r.for_each_message({}, [&](const rec::MessageRecord& m) {
      rows.push_back({m.topic_id, m.writer_id, m.source_ns, m.reception_ns, static_cast<std::int64_t>(m.sequence),
                      static_cast<std::int64_t>(m.frame_seq.value_or(0)),
                      std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
      return true;
    });
  }
  if (rows.empty()) return 0;
  sqlite3* db = nullptr;
  sqlite3_open(out.c_str(), &db);
  sqlite3_exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; PRAGMA wal_autocheckpoint=4096;"
                   "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, writer_id INTEGER NOT NULL,"
                   " source_ns INTEGER NOT NULL, reception_ns INTEGER NOT NULL, sequence INTEGER NOT NULL,"
                   " frame_seq INTEGER, data BLOB NOT NULL);",
               nullptr, nullptr, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO messages(topic_id, writer_id, source_ns, reception_ns, sequence, frame_seq, data) "
                     "VALUES(?,?,?,?,?,?,?)",
                     -1, &st, nullptr);
  // One transaction per 100 ms worth of rows at the recorded rate (as the recorder commits).
  const double span_s = std::max(1e-3, static_cast<double>(rows.back().rcv - rows.front().rcv) * 1e-9);
  const auto per_tx = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(rows.size()) / span_s * 0.1));
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i % per_tx == 0) sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr);
    const Row& r = rows[i];
    sqlite3_bind_int64(st, 1, r.topic);
    sqlite3_bind_int64(st, 2, r.writer);
    sqlite3_bind_int64(st, 3, r.src);
    sqlite3_bind_int64(st, 4, r.rcv);
    sqlite3_bind_int64(st, 5, r.seq);
    sqlite3_bind_int64(st, 6, r.frame);
    sqlite3_bind_blob(st, 7, r.data.data(), static_cast<int>(r.data.size()), SQLITE_STATIC);
    sqlite3_step(st);
    sqlite3_reset(st);
    if (i % per_tx == per_tx - 1 || i + 1 == rows.size()) sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  sqlite3_finalize(st);
  sqlite3_close(db);
  return static_cast<double>(rows.size()) / s;
}

void machine(benchmark::State& state, double l1) {
  state.counters["load1"] = l1;
  state.counters["cpus"] = static_cast<double>(std::thread::hardware_concurrency());
}

void BM_RecordRigLoad(benchmark::State& state) {
  const double l1 = load1();
  const auto path = scratch("rig_load.db3");
  RunResult r;
  double raw = 0;
  for (auto _ : state) {
    r = run_load(path, true, 20000.0, g_seconds);
    raw = raw_insert_rate(path, scratch("raw.db3"));
    state.SetIterationTime(r.seconds);
  }
  const double rate = r.seconds > 0 ? static_cast<double>(r.recorded) / r.seconds : 0;
  state.counters["published"] = static_cast<double>(r.published);
  state.counters["recorded"] = static_cast<double>(r.recorded);
  state.counters["lost"] = static_cast<double>(r.lost);
  state.counters["recorded_per_s"] = rate;
  state.counters["raw_rows_per_s"] = raw;
  state.counters["ratio"] = raw > 0 ? rate / raw : 0;
  state.counters["kept_rate"] = r.kept_rate ? 1 : 0;
  state.counters["queue_dropped"] = static_cast<double>(r.queue_dropped);
  machine(state, l1);
}

void BM_RecordMaxRate(benchmark::State& state) {
  const double l1 = load1();
  double best = 0;
  double tried = 0;
  for (auto _ : state) {
    for (double hz = 20000; hz <= 160000; hz *= 2) {
      const auto r = run_load(scratch("max.db3"), false, hz, 2.0);
      tried = hz;
      if (r.lost > 0 || !r.kept_rate) break;
      best = static_cast<double>(r.recorded) / r.seconds;
    }
    state.SetIterationTime(1.0);
  }
  state.counters["max_zero_loss_per_s"] = best;
  state.counters["last_step_hz"] = tried;
  machine(state, l1);
}

std::int64_t pct(std::vector<std::int64_t> v, double p) { return hil::percentile(v, p); }

void BM_ReplayTiming(benchmark::State& state) {
  const double l1 = load1();
  const auto path = scratch("replay_src.db3");
  std::vector<std::int64_t> err;
  rec::ReplayStats st;
  for (auto _ : state) {
    run_load(path, true, 0.0, g_seconds);  // rig topics at 1 kHz
    rec::SessionReader session(path.string());
    std::vector<std::int64_t> recorded;
    const auto& t = session.topic("hil/plant_state");
    session.for_each_message({{t.id}, std::nullopt, std::nullopt}, [&](const rec::MessageRecord& m) {
      recorded.push_back(m.reception_ns);
      return true;
    });
    tr::set_intraprocess_delivery(false);
    tr::Participant pub(loopback("bench_replay"));
    tr::Participant sub(loopback("bench_sub"));
    std::mutex m;
    std::vector<std::int64_t> got;
    got.reserve(recorded.size());
    tr::Reader<hil_idl::PlantState> reader(sub, "hil/plant_state", hil::rig::observer_qos(data_qos()),
                                           [&](const hil_idl::PlantState&, const tr::SampleMeta& meta) {
                                             std::lock_guard<std::mutex> l(m);
                                             got.push_back(meta.reception_timestamp_ns);
                                           });
    rec::ReplayOptions o;
    o.topics = {"hil/plant_state"};
    o.realtime_priority = g_rt_priority;
    rec::Replayer replayer(pub, session, o);
    replayer.wait_for_readers(1, std::chrono::seconds(15));
    rec::ReplayControl c;
    st = replayer.run(c);
    replayer.wait_acknowledged(std::chrono::seconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard<std::mutex> l(m);
    const std::size_t n = std::min(got.size(), recorded.size());
    for (std::size_t i = 1; i < n; ++i) {
      err.push_back(std::abs((got[i] - got[i - 1]) - (recorded[i] - recorded[i - 1])));
    }
    state.counters["received"] = static_cast<double>(got.size());
    state.counters["recorded"] = static_cast<double>(recorded.size());
    state.SetIterationTime(st.wall_s);
  }
  state.counters["interval_err_p50_us"] = static_cast<double>(pct(err, 0.50)) * 1e-3;
  state.counters["interval_err_p99_us"] = static_cast<double>(pct(err, 0.99)) * 1e-3;
  state.counters["interval_err_max_us"] =
      err.empty() ? 0 : static_cast<double>(*std::max_element(err.begin(), err.end())) * 1e-3;
  state.counters["send_err_p99_us"] = static_cast<double>(st.interval_err_p99_ns) * 1e-3;
  state.counters["late_p99_us"] = static_cast<double>(st.late_p99_ns) * 1e-3;
  state.counters["send_err_p50_us"] = static_cast<double>(st.interval_err_p50_ns) * 1e-3;
  state.counters["sched_fifo"] = st.realtime ? 1 : 0;
  machine(state, l1);
}

BENCHMARK(BM_RecordRigLoad)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RecordMaxRate)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayTiming)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  // --seconds=N: duration of the load runs (default 5).
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--seconds=", 0) == 0) {
      g_seconds = std::stod(a.substr(10));
    } else if (a.rfind("--rt-priority=", 0) == 0) {
      g_rt_priority = std::stoi(a.substr(14));
    } else {
      rest.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(fs::temp_directory_path() / ("hil_bench_rec_" + std::to_string(::getpid())), ec);
  return 0;
}
