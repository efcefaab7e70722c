#include "hil/monitor/monitor.h"

#include "hil/rig/inputs.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "hil/monitor/histogram.h"
#include "hil/monitor/thresholds.h"
#include "hil/rig/stats.h"
#include "hil/rig/topic_types.h"
#include "hil/transport/discovery.h"
#include "hil/transport/participant.h"
#include "hil/transport/reader.h"
#include "hil/transport/types.h"

namespace hil::monitor {


namespace {

using Guid = transport::Guid;
using Prefix = transport::GuidPrefix;
using transport::prefix_of;

std::string hex(const std::uint8_t* d, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 12) s += '.';
    s += digits[d[i] >> 4];
    s += digits[d[i] & 15];
  }
  return s;
}

Json opt_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }
double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }
double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

Json pct_json(const Percentiles& p) {
  Json j;
  j["samples"] = p.count;
  if (p.count == 0) {
    j["p50_us"] = nullptr;
    j["p99_us"] = nullptr;
    j["max_us"] = nullptr;
    j["mean_us"] = nullptr;
  } else {
    j["p50_us"] = round3(us(p.p50_ns));
    j["p99_us"] = round3(us(p.p99_ns));
    j["max_us"] = round3(us(p.max_ns));
    j["mean_us"] = round3(p.mean_ns * 1e-3);
  }
  return j;
}

const char* state_text(hil_idl::ProcessState s) {
  switch (s) {
    case hil_idl::PROCESS_STARTING: return "starting";
    case hil_idl::PROCESS_RUNNING: return "running";
    case hil_idl::PROCESS_PAUSED: return "paused";
    case hil_idl::PROCESS_DEGRADED: return "degraded";
    case hil_idl::PROCESS_SAFE_STATE: return "safe_state";
    case hil_idl::PROCESS_STOPPED: return "stopped";
  }
  return "unknown";
}

struct ReaderBase {
  virtual ~ReaderBase() = default;
  virtual std::optional<transport::LivelinessStatus> liveliness() const = 0;
  virtual transport::ReaderCounters counters() const = 0;
};
template <class T>
struct TypedReader final : ReaderBase {
  template <class... A>
  explicit TypedReader(A&&... a) : r(std::forward<A>(a)...) {}
  std::optional<transport::LivelinessStatus> liveliness() const override { return r.liveliness(); }
  transport::ReaderCounters counters() const override { return r.counters(); }
  transport::Reader<T> r;
};

struct ParticipantInfo {
  std::string name;
  std::string host;
  std::optional<long long> pid;
  std::string status = "alive";  // alive | removed | dropped
  std::int64_t seen_ns = 0;
  std::int64_t gone_ns = 0;
};

struct EndpointInfo {
  Guid guid{};
  bool writer = true;
  std::string topic;
  std::string type;
  std::optional<double> deadline_s;
  std::optional<double> lease_s;
  std::string reliability;
  bool removed = false;
  bool lost = false;  // liveliness lost (writers)
  bool lost_by_heartbeat = false;
  std::int64_t lost_at_ns = 0;
  std::uint64_t lost_events = 0;
};

struct TopicStats {
  std::string name;
  std::string key;
  std::optional<rig::Topic> topic;
  std::unique_ptr<ReaderBase> reader;
  std::uint64_t window_count = 0;
  std::uint64_t total_count = 0;
  std::vector<std::int64_t> window_lat;
  Histogram total_lat;
  std::map<Guid, std::uint64_t> last_seq;
  std::uint64_t seq_gaps = 0;
  std::int32_t prev_alive = 0;
  std::int32_t prev_not_alive = 0;
  std::uint64_t liveliness_lost = 0;
};

struct ProcessInfo {
  bool have_health = false;
  hil_idl::Health health;
  std::map<std::string, std::uint64_t> base_offered;
  std::map<std::string, std::uint64_t> base_requested;
  std::uint64_t base_lost = 0;
  std::uint64_t base_rejected = 0;
  rig::FaultCounts base_rejected_by{};  ///< per reason, when the monitor first heard of the process
  std::uint64_t base_liveliness = 0;
  std::int64_t health_rx_ns = 0;
  std::int64_t health_src_ns = 0;   // the writer's stamp of the newest Health
  std::optional<double> cycle_rate_hz;
  bool have_status = false;
  hil_idl::RigStatus status;
  std::int64_t status_rx_ns = 0;
  Prefix prefix{};                  // participant of the newest Health
  bool heartbeat_lost = false;      // no Health for longer than the lease
  std::int64_t lost_at_ns = 0;
  std::uint64_t lost_events = 0;
};

struct Series {
  std::deque<std::array<double, 2>> points;
};

constexpr std::size_t kJoinSlots = 2048;

}  // namespace

// ============================================================== Impl ==

struct Monitor::Impl : public transport::DiscoveryObserver {
  explicit Impl(const MonitorOptions& o);
  ~Impl() override;

  // --- discovery (DDS threads) -------------------------------------------
  void on_participant(const transport::ParticipantEvent& e) override;
  void on_endpoint(const transport::EndpointEvent& e) override;

  template <rig::Topic t>
  void add_reader();
  transport::QosConfig reader_qos(rig::Topic t) const;
  /// The lease a process's Health must keep (the rig's timing.lease_s, else --lease).
  double lease_s() const;
  void on_sample(std::size_t idx, const transport::SampleMeta& m, std::uint64_t frame_seq);
  void join_frame(std::uint64_t seq, std::int64_t src_ns);
  void join_command(std::uint64_t seq, std::int64_t src_ns, std::int64_t rx_ns);
  void add_point(const char* name, double t, double v, bool always);
  double time_of(std::uint64_t seq) const;
  void sample_liveliness();
  void sampler_loop();

  Json build(double window_s);
  Json topic_json(TopicStats& ts, double window_s, Json& metrics, std::uint64_t& offered_sum,
                  std::uint64_t& requested_sum);

  MonitorOptions opt;
  std::int64_t start_mono_ns = rig::monotonic_ns();
  std::int64_t last_tick_mono_ns = start_mono_ns;
  std::uint64_t tick_count = 0;
  Prefix own_prefix{};

  mutable std::mutex mu;
  std::map<Prefix, ParticipantInfo> participants;
  std::map<Guid, EndpointInfo> endpoints;
  std::vector<TopicStats> topics;  // index = rig::Topic
  std::map<std::string, ProcessInfo> processes;

  // loop join
  struct FrameSlot {
    std::uint64_t seq = 0;
    std::int64_t src_ns = 0;
    bool used = false;
    bool answered = false;
  };
  struct CmdSlot {
    std::uint64_t seq = 0;
    std::int64_t src_ns = 0;
    std::int64_t rx_ns = 0;
    bool used = false;
  };
  std::vector<FrameSlot> frames{kJoinSlots};
  std::vector<CmdSlot> pending{kJoinSlots};
  std::uint64_t frames_seen = 0;
  std::uint64_t answered = 0;
  std::uint64_t unanswered = 0;
  std::vector<std::int64_t> loop_window, loop_rx_window;
  Histogram loop_total, loop_rx_total;

  // signals
  std::map<std::string, Series> series;
  double est_period_s = 0.0;  // from plant_truth when no rig
  std::uint64_t newest_seq = 0;

  // history
  std::deque<Json> history;
  Json last;

  std::unique_ptr<transport::Participant> participant;

  std::mutex sampler_mu;
  std::condition_variable sampler_cv;
  bool sampler_stop = false;
  std::thread sampler;
};

transport::ParticipantConfig monitor_participant(const MonitorOptions& o) {
  transport::ParticipantConfig c = o.rig ? o.rig->participant(o.name) : o.participant;
  c.name = o.name;
  return c;
}

Monitor::Impl::Impl(const MonitorOptions& o) : opt(o) {
  topics.resize(rig::kTopicCount);
  for (const auto& ti : rig::kTopics) {
    auto& ts = topics[static_cast<std::size_t>(ti.topic)];
    ts.name = std::string(ti.name);
    ts.key = std::string(ti.key);
    ts.topic = ti.topic;
  }

  // The participant starts disabled, its readers are created, then it is
  // enabled with this as its discovery observer: no remote participant is
  // discovered before the observer is in place (hil/transport/participant.h).
  participant = std::make_unique<transport::Participant>(monitor_participant(o), transport::StartMode::disabled);

  add_reader<rig::Topic::sensor_frame>();
  if (o.all_topics) {
    add_reader<rig::Topic::plant_truth>();
    add_reader<rig::Topic::road_sample>();
    add_reader<rig::Topic::plant_state>();
    add_reader<rig::Topic::force_demand>();
  }
  add_reader<rig::Topic::valve_command>();
  add_reader<rig::Topic::gains>();
  add_reader<rig::Topic::rig_command>();
  add_reader<rig::Topic::rig_status>();
  add_reader<rig::Topic::health>();

  {
    std::lock_guard<std::mutex> l(mu);
    own_prefix = participant->prefix();
  }
  participant->enable(this);
  sampler = std::thread([this] { sampler_loop(); });
}

Monitor::Impl::~Impl() {
  {
    std::lock_guard<std::mutex> l(sampler_mu);
    sampler_stop = true;
  }
  sampler_cv.notify_all();
  if (sampler.joinable()) sampler.join();
  // Readers first (their callbacks use this object), then the listener off,
  // then the participant.
  for (auto& t : topics) t.reader.reset();
  if (participant) participant->stop_discovery_reports();
  participant.reset();
}

double Monitor::Impl::lease_s() const { return opt.rig ? opt.rig->timing.lease_s : opt.lease_s; }

transport::QosConfig Monitor::Impl::reader_qos(rig::Topic t) const {
  transport::QosConfig q = opt.rig ? opt.rig->qos_of(t) : transport::QosConfig{};
  if (!opt.rig) q.lease_duration_s = opt.lease_s;
  q.reliability = opt.reliable ? transport::Reliability::reliable : transport::Reliability::best_effort;
  q.history = transport::History::keep_last;
  q.depth = 64;
  q.durability = transport::Durability::volatile_;
  q.deadline_s.reset();  // the rig's own Health counts misses; the monitor adds no timers
  q.liveliness = transport::Liveliness::automatic;
  q.data_sharing = opt.data_sharing ? transport::DataSharing::automatic : transport::DataSharing::off;
  if (t == rig::Topic::gains || t == rig::Topic::rig_status) {
    // The sets in force / every process's last state, also for a monitor that attaches late.
    q.reliability = transport::Reliability::reliable;
    q.durability = transport::Durability::transient_local;
    q.depth = 16;
  }
  return q;
}

template <rig::Topic t>
void Monitor::Impl::add_reader() {
  using T = rig::IdlType<t>;
  constexpr auto idx = static_cast<std::size_t>(t);
  auto cb = [this](const T& s, const transport::SampleMeta& m) {
    std::uint64_t seq = 0;
    if constexpr (requires { s.stamp(); }) seq = s.stamp().frame_seq();
    std::lock_guard<std::mutex> l(mu);
    on_sample(idx, m, seq);
    if constexpr (t == rig::Topic::sensor_frame) {
      join_frame(seq, m.source_timestamp_ns);
    } else if constexpr (t == rig::Topic::valve_command) {
      join_command(seq, m.source_timestamp_ns, m.reception_timestamp_ns);
      add_point("i_sv_m", time_of(seq), s.i_sv_m(), false);
    } else if constexpr (t == rig::Topic::plant_truth) {
      if (seq > 0 && s.t_s() > 0) est_period_s = s.t_s() / static_cast<double>(seq);
      add_point("z_s_m", s.t_s(), s.z_s_m(), false);
      add_point("f_a_n", s.t_s(), s.f_a_n(), false);
    } else if constexpr (t == rig::Topic::force_demand) {
      add_point("f_d_n", time_of(seq), s.f_d_n(), false);
    } else if constexpr (t == rig::Topic::gains) {
      const double x = time_of(seq);
      add_point("lambda1", x, s.lambda1(), true);
      add_point("lambda2", x, s.lambda2(), true);
      add_point("lambda3", x, s.lambda3(), true);
      add_point("lambda4", x, s.lambda4(), true);
      add_point("lambda5", x, s.lambda5(), true);
    } else if constexpr (t == rig::Topic::health) {
      auto& p = processes[s.process().to_string()];
      if (!p.have_health) {
        for (const auto& tc : s.deadline_missed_offered()) p.base_offered[tc.topic().to_string()] = tc.count();
        for (const auto& tc : s.deadline_missed_requested()) p.base_requested[tc.topic().to_string()] = tc.count();
        p.base_lost = s.samples_lost();
        p.base_rejected = s.rejected_inputs();
        const auto& by = s.rejected_by_reason();
        for (std::size_t i = 0; i < by.size() && i < rig::kInputFaultCount; ++i) p.base_rejected_by[i] = by[i];
        p.base_liveliness = s.liveliness_changes();
      } else if (m.reception_timestamp_ns > p.health_rx_ns) {
        const double dt = static_cast<double>(m.reception_timestamp_ns - p.health_rx_ns) * 1e-9;
        if (dt > 0 && s.cycle_count() >= p.health.cycle_count()) {
          p.cycle_rate_hz = static_cast<double>(s.cycle_count() - p.health.cycle_count()) / dt;
        }
      }
      const double rx_gap_s = static_cast<double>(m.reception_timestamp_ns - p.health_rx_ns) * 1e-9;
      if (p.have_health && p.heartbeat_lost && rx_gap_s > lease_s()) {
        // The first Health after the gap (not a second one before the
        // sampler clears the flag). Which side stalled: the writer (its
        // stamps as far apart) or the path to the monitor (stamps a status
        // period apart, arrivals not).
        spdlog::warn("{}: Health again after {:.3f} s at the monitor, {:.3f} s between their writes",
                     s.process().to_string(), rx_gap_s,
                     static_cast<double>(m.source_timestamp_ns - p.health_src_ns) * 1e-9);
      }
      p.health = s;
      p.have_health = true;
      p.health_rx_ns = m.reception_timestamp_ns;
      p.health_src_ns = m.source_timestamp_ns;
      std::memcpy(p.prefix.data(), m.writer_guid.data(), 12);
    } else if constexpr (t == rig::Topic::rig_status) {
      auto& p = processes[s.process().to_string()];
      p.status = s;
      p.have_status = true;
      p.status_rx_ns = m.reception_timestamp_ns;
    }
  };
  topics[idx].reader = std::make_unique<TypedReader<T>>(*participant, std::string(rig::topic_name(t)),
                                                        reader_qos(t), cb);
}

void Monitor::Impl::on_sample(std::size_t idx, const transport::SampleMeta& m, std::uint64_t) {
  auto& ts = topics[idx];
  ++ts.window_count;
  ++ts.total_count;
  const std::int64_t lat = m.reception_timestamp_ns - m.source_timestamp_ns;
  ts.window_lat.push_back(lat);
  ts.total_lat.record(lat);
  auto [it, fresh] = ts.last_seq.try_emplace(m.writer_guid, m.sequence_number);
  if (!fresh) {
    if (m.sequence_number > it->second + 1) ts.seq_gaps += m.sequence_number - it->second - 1;
    it->second = std::max(it->second, m.sequence_number);
  }
}

void Monitor::Impl::join_frame(std::uint64_t seq, std::int64_t src_ns) {
  ++frames_seen;
  newest_seq = std::max(newest_seq, seq);
  auto& f = frames[seq % kJoinSlots];
  if (f.used && !f.answered && f.seq != seq) ++unanswered;
  f = {seq, src_ns, true, false};
  auto& c = pending[seq % kJoinSlots];
  if (c.used && c.seq == seq) {
    join_command(seq, c.src_ns, c.rx_ns);
    c.used = false;
  }
}

void Monitor::Impl::join_command(std::uint64_t seq, std::int64_t src_ns, std::int64_t rx_ns) {
  auto& f = frames[seq % kJoinSlots];
  if (f.used && f.seq == seq) {
    if (f.answered) return;  // a second command for the same frame: the first one counts
    f.answered = true;
    ++answered;
    const std::int64_t loop = src_ns - f.src_ns;
    const std::int64_t rx = rx_ns - f.src_ns;
    loop_window.push_back(loop);
    loop_rx_window.push_back(rx);
    loop_total.record(loop);
    loop_rx_total.record(rx);
    return;
  }
  pending[seq % kJoinSlots] = {seq, src_ns, rx_ns, true};
}

double Monitor::Impl::time_of(std::uint64_t seq) const {
  const double period = opt.rig ? opt.rig->period_s() : (est_period_s > 0 ? est_period_s : 1e-3);
  return static_cast<double>(seq) * period;
}

void Monitor::Impl::add_point(const char* name, double t, double v, bool always) {
  const double period = opt.rig ? opt.rig->period_s() : (est_period_s > 0 ? est_period_s : 1e-3);
  const double spacing = opt.signal_window_s / static_cast<double>(std::max<std::size_t>(opt.signal_points, 2));
  auto& s = series[name].points;
  if (!always && !s.empty() && t > s.back()[0] && t - s.back()[0] < spacing - 0.5 * period) return;
  if (!s.empty() && t < s.back()[0] - 1.0) s.clear();  // rig time went back: a new run
  s.push_back({t, std::isfinite(v) ? v : std::nan("")});
  while (s.size() > 1 && (s.front()[0] < t - opt.signal_window_s || s.size() > opt.signal_points)) s.pop_front();
}

// ----------------------------------------------------------- discovery --

void Monitor::Impl::on_participant(const transport::ParticipantEvent& e) {
  using Kind = transport::ParticipantEvent::Kind;
  std::lock_guard<std::mutex> l(mu);
  if (e.prefix == own_prefix) return;
  auto& pi = participants[e.prefix];
  const std::int64_t now = rig::realtime_ns();
  switch (e.kind) {
    case Kind::discovered:
    case Kind::changed:
      pi.name = e.name;
      if (pi.seen_ns == 0) pi.seen_ns = now;
      pi.status = "alive";
      pi.host = e.host;
      if (e.pid) pi.pid = *e.pid;
      break;
    case Kind::removed:
      pi.status = "removed";
      pi.gone_ns = now;
      break;
    case Kind::dropped:
      pi.status = "dropped";
      pi.gone_ns = now;
      break;
  }
  if (pi.status != "alive") {
    // Its endpoints go (a writer lost before keeps its count, not its row).
    for (auto& [g, ep] : endpoints) {
      if (prefix_of(g) == e.prefix) {
        ep.removed = true;
        ep.lost = false;
      }
    }
  }
}

void Monitor::Impl::on_endpoint(const transport::EndpointEvent& ev) {
  std::lock_guard<std::mutex> l(mu);
  if (prefix_of(ev.guid) == own_prefix) return;
  auto& e = endpoints[ev.guid];
  e.guid = ev.guid;
  e.writer = ev.writer;
  if (ev.removed) {
    e.removed = true;
    return;
  }
  e.removed = false;
  e.topic = ev.topic;
  e.type = ev.type;
  e.deadline_s = ev.deadline_s;
  e.lease_s = ev.lease_s;
  e.reliability = ev.reliable ? "reliable" : "best_effort";
}

// ----------------------------------------------------------- liveliness --

void Monitor::Impl::sample_liveliness() {
  const std::int64_t now = rig::realtime_ns();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    auto& ts = topics[i];
    if (!ts.reader) continue;
    const auto live = ts.reader->liveliness();
    if (!live) continue;
    const transport::LivelinessStatus& st = *live;
    std::lock_guard<std::mutex> l(mu);
    const Guid handle_guid = st.last_writer;
    auto find_writer = [&]() -> EndpointInfo* {
      if (auto it = endpoints.find(handle_guid); it != endpoints.end() && it->second.writer) return &it->second;
      // One live writer of this topic: it is the one.
      EndpointInfo* only = nullptr;
      int n = 0;
      for (auto& [g, e] : endpoints) {
        if (e.writer && !e.removed && e.topic == ts.name) {
          only = &e;
          ++n;
        }
      }
      return n == 1 ? only : nullptr;
    };
    if (st.not_alive_count > ts.prev_not_alive) {
      ts.liveliness_lost += static_cast<std::uint64_t>(st.not_alive_count - ts.prev_not_alive);
      if (EndpointInfo* e = find_writer(); e != nullptr && !e->lost) {
        e->lost = true;
        e->lost_at_ns = now;
        ++e->lost_events;
      }
    } else if (st.alive_count > ts.prev_alive && st.not_alive_count < ts.prev_not_alive) {
      if (auto it = endpoints.find(handle_guid); it != endpoints.end()) it->second.lost = false;
    }
    ts.prev_alive = st.alive_count;
    ts.prev_not_alive = st.not_alive_count;
  }

  // Heartbeat lease: Fast DDS 2.9.1 readers do not time out AUTOMATIC
  // writers on their own lease (only when the participant's lease, 20 s by
  // default, expires), so the monitor applies the topics' lease to each
  // process's periodic Health: none for longer than the lease = liveliness
  // lost, for the process and every writer of its participant. A process
  // that leaves cleanly (participant removed) is "gone", not lost.
  std::lock_guard<std::mutex> l(mu);
  const double lease = lease_s();
  const auto lease_ns = static_cast<std::int64_t>(lease * 1e9);
  for (auto& [name, p] : processes) {
    if (!p.have_health) continue;
    const auto part = participants.find(p.prefix);
    const bool removed = part != participants.end() && part->second.status == "removed";
    const bool late = now - p.health_rx_ns > lease_ns;
    if (late && !removed && !p.heartbeat_lost) {
      spdlog::warn("{}: no Health for {:.3f} s (lease {:.3f} s): liveliness lost", name,
                   static_cast<double>(now - p.health_rx_ns) * 1e-9, lease);
      p.heartbeat_lost = true;
      p.lost_at_ns = now;
      ++p.lost_events;
      for (auto& [g, e] : endpoints) {
        if (!e.writer || e.lost || prefix_of(g) != p.prefix) continue;
        e.lost = true;
        e.lost_by_heartbeat = true;
        e.lost_at_ns = now;
        ++e.lost_events;
      }
    } else if (!late && p.heartbeat_lost) {
      p.heartbeat_lost = false;
      for (auto& [g, e] : endpoints) {
        if (e.lost_by_heartbeat && prefix_of(g) == p.prefix) {
          e.lost = false;
          e.lost_by_heartbeat = false;
        }
      }
    }
  }
}

void Monitor::Impl::sampler_loop() {
  std::unique_lock<std::mutex> l(sampler_mu);
  while (!sampler_stop) {
    l.unlock();
    sample_liveliness();
    l.lock();
    sampler_cv.wait_for(l, std::chrono::milliseconds(20), [this] { return sampler_stop; });
  }
}

// ------------------------------------------------------------ snapshot --

namespace {

Json endpoint_json(const EndpointInfo& e, const std::map<Prefix, ParticipantInfo>& parts) {
  Json j;
  const auto it = parts.find(prefix_of(e.guid));
  j["process"] = it != parts.end() && !it->second.name.empty() ? Json(it->second.name) : Json(nullptr);
  j["host"] = it != parts.end() && !it->second.host.empty() ? Json(it->second.host) : Json(nullptr);
  j["guid"] = hex(e.guid.data(), e.guid.size());
  j["reliability"] = e.reliability;
  j["deadline_s"] = opt_json(e.deadline_s);
  j["lease_s"] = opt_json(e.lease_s);
  if (e.writer) {
    j["liveliness"] = e.lost ? "lost" : (e.removed ? "removed" : "alive");
    j["liveliness_lost_at_ns"] = e.lost_events > 0 ? Json(e.lost_at_ns) : Json(nullptr);
  }
  return j;
}

}  // namespace

Json Monitor::Impl::topic_json(TopicStats& ts, double window_s, Json& metrics, std::uint64_t& offered_sum,
                               std::uint64_t& requested_sum) {
  Json j;
  j["name"] = ts.name;
  j["key"] = ts.key;
  std::string type;
  Json writers = Json::array();
  Json readers = Json::array();
  std::optional<double> offered_deadline;
  std::uint64_t writer_lost_events = 0;
  for (const auto& [g, e] : endpoints) {
    if (e.topic != ts.name || prefix_of(g) == own_prefix) continue;
    if (e.writer) writer_lost_events += e.lost_events;
    if (e.removed && !(e.writer && e.lost)) continue;
    if (type.empty()) type = e.type;
    if (e.writer) {
      writers.push_back(endpoint_json(e, participants));
      if (e.deadline_s) offered_deadline = offered_deadline ? std::min(*offered_deadline, *e.deadline_s) : e.deadline_s;
    } else {
      readers.push_back(endpoint_json(e, participants));
    }
  }
  // Writers that lost liveliness and were then dropped stay listed as lost until the participant goes.
  j["type"] = type.empty() ? Json(nullptr) : Json(type);

  std::optional<double> configured;
  if (opt.rig && ts.topic) {
    const auto& r = *opt.rig;
    const rig::TopicInfo& info = rig::info(*ts.topic);
    if (*ts.topic == rig::Topic::gains) {
      if (r.tuned()) configured = r.scenario.sim.rate_hz;
    } else if (info.data) {
      configured = r.scenario.sim.rate_hz;
    } else if (*ts.topic == rig::Topic::health || *ts.topic == rig::Topic::rig_status) {
      // one per status period per process
      configured = static_cast<double>(std::max<std::size_t>(1, writers.size())) / r.timing.status_period_s;
    }
  }
  j["configured_rate_hz"] = opt_json(configured);
  const double rate = window_s > 0 ? static_cast<double>(ts.window_count) / window_s : 0.0;
  j["rate_hz"] = round3(rate);
  j["samples"] = ts.window_count;
  j["samples_total"] = ts.total_count;
  j["deadline_s"] = opt_json(offered_deadline ? offered_deadline
                                         : (opt.rig && ts.topic ? opt.rig->qos_of(*ts.topic).deadline_s
                                                                : std::optional<double>{}));
  j["latency_us"] = pct_json(exact_percentiles(ts.window_lat));
  j["latency_total_us"] = pct_json(ts.total_lat.percentiles());

  std::uint64_t offered = 0, requested = 0, offered_total = 0, requested_total = 0;
  for (const auto& [name, p] : processes) {
    if (!p.have_health) continue;
    for (const auto& tc : p.health.deadline_missed_offered()) {
      if (tc.topic().to_string() != ts.name) continue;
      const auto b = p.base_offered.count(ts.name) ? p.base_offered.at(ts.name) : 0;
      offered += tc.count() >= b ? tc.count() - b : tc.count();
      offered_total += tc.count();
    }
    for (const auto& tc : p.health.deadline_missed_requested()) {
      if (tc.topic().to_string() != ts.name) continue;
      const auto b = p.base_requested.count(ts.name) ? p.base_requested.at(ts.name) : 0;
      requested += tc.count() >= b ? tc.count() - b : tc.count();
      requested_total += tc.count();
    }
  }
  Json dl;
  dl["offered"] = offered;
  dl["requested"] = requested;
  dl["offered_total"] = offered_total;
  dl["requested_total"] = requested_total;
  j["deadline_missed"] = dl;
  offered_sum += offered;
  requested_sum += requested;

  const auto c = ts.reader ? ts.reader->counters() : transport::ReaderCounters{};
  Json lost;
  lost["monitor_gaps"] = ts.seq_gaps;
  lost["monitor_lost"] = c.samples_lost;
  j["lost"] = lost;
  const std::uint64_t live_lost = std::max(ts.liveliness_lost, writer_lost_events);
  j["liveliness_lost"] = live_lost;
  j["alive_writers"] = c.alive_writers;
  j["not_alive_writers"] = c.not_alive_writers;
  j["writers"] = std::move(writers);
  j["readers"] = std::move(readers);

  metrics["deadline_miss." + ts.key] = offered + requested;
  metrics["liveliness_lost." + ts.key] = live_lost;
  metrics["rate_hz." + ts.key] = round3(rate);
  metrics["latency_p99_ms." + ts.key] =
      ts.total_lat.count() > 0 ? Json(round3(static_cast<double>(ts.total_lat.percentile(0.99)) * 1e-6))
                               : Json(nullptr);
  ts.window_count = 0;
  ts.window_lat.clear();
  return j;
}

Json Monitor::Impl::build(double window_s) {
  std::lock_guard<std::mutex> l(mu);
  const std::int64_t now_rt = rig::realtime_ns();
  Json s;
  s["schema"] = kSchemaName;
  s["version"] = kSchemaVersion;
  s["seq"] = tick_count;
  s["time_ns"] = now_rt;
  s["uptime_s"] = round3(static_cast<double>(rig::monotonic_ns() - start_mono_ns) * 1e-9);
  s["window_s"] = round3(window_s);

  Json rigj;
  if (opt.rig) {
    const auto& r = *opt.rig;
    rigj["name"] = r.name;
    rigj["source"] = r.source;
    rigj["mode"] = std::string(rig::to_string(r.mode));
    rigj["domain_id"] = r.domain_id;
    rigj["rate_hz"] = r.scenario.sim.rate_hz;
    rigj["period_s"] = r.period_s();
    rigj["lease_s"] = r.timing.lease_s;
  } else {
    rigj["name"] = nullptr;
    rigj["source"] = nullptr;
    rigj["mode"] = nullptr;
    rigj["domain_id"] = participant->domain_id();
    rigj["rate_hz"] = est_period_s > 0 ? Json(round3(1.0 / est_period_s)) : Json(nullptr);
    rigj["period_s"] = est_period_s > 0 ? Json(est_period_s) : Json(nullptr);
    rigj["lease_s"] = opt.lease_s;
  }
  s["rig"] = rigj;

  Json metrics;
  Json topics_j = Json::array();
  std::uint64_t offered_sum = 0, requested_sum = 0, liveliness_sum = 0, gaps = 0;
  for (auto& ts : topics) {
    topics_j.push_back(topic_json(ts, window_s, metrics, offered_sum, requested_sum));
    liveliness_sum += topics_j.back()["liveliness_lost"].get<std::uint64_t>();
    gaps += ts.seq_gaps;
  }
  // Topics someone else has (not the rig's): discovery only.
  std::map<std::string, Json> others;
  for (const auto& [g, e] : endpoints) {
    if (e.removed || e.topic.empty() || prefix_of(g) == own_prefix) continue;
    bool rig_topic = false;
    for (const auto& ti : rig::kTopics) rig_topic = rig_topic || ti.name == e.topic;
    if (rig_topic) continue;
    auto& o = others[e.topic];
    if (o.is_null()) {
      o["name"] = e.topic;
      o["type"] = e.type;
      o["writers"] = Json::array();
      o["readers"] = Json::array();
    }
    o[e.writer ? "writers" : "readers"].push_back(endpoint_json(e, participants));
  }
  Json other_j = Json::array();
  for (auto& [n, o] : others) other_j.push_back(std::move(o));
  s["topics"] = std::move(topics_j);
  s["other_topics"] = std::move(other_j);

  // ---- loop
  Json loop;
  loop["from"] = "hil/sensor_frame";
  loop["to"] = "hil/valve_command";
  loop["window"] = pct_json(exact_percentiles(loop_window));
  loop["total"] = pct_json(loop_total.percentiles());
  loop["rx_window"] = pct_json(exact_percentiles(loop_rx_window));
  loop["rx_total"] = pct_json(loop_rx_total.percentiles());
  loop["frames"] = frames_seen;
  loop["answered"] = answered;
  loop["unanswered"] = unanswered;
  Json hist;
  const auto& edges = display_edges_ns();
  Json edges_us = Json::array();
  for (const auto e : edges) edges_us.push_back(round3(us(e)));
  hist["edges_us"] = std::move(edges_us);
  hist["counts"] = loop_total.bin(edges);
  hist["window_counts"] = [&] {
    Histogram h;
    for (const auto v : loop_window) h.record(v);
    return h.bin(edges);
  }();
  loop["histogram"] = std::move(hist);
  const Percentiles lt = loop_total.percentiles();
  const Percentiles lw = [&] {
    std::vector<std::int64_t> copy = loop_window;
    return exact_percentiles(copy);
  }();
  const Percentiles lrx = loop_rx_total.percentiles();
  loop_window.clear();
  loop_rx_window.clear();
  s["loop"] = std::move(loop);

  // ---- processes: participants by name + Health / RigStatus by process name
  std::map<std::string, const ParticipantInfo*> by_name;
  for (const auto& [p, pi] : participants) {
    if (pi.name.empty() || p == own_prefix) continue;
    auto& slot = by_name[pi.name];
    // the newest alive one wins (a restarted process has a new participant)
    if (slot == nullptr || (slot->status != "alive" && pi.status == "alive") ||
        (pi.status == slot->status && pi.seen_ns > slot->seen_ns)) {
      slot = &pi;
    }
  }
  std::map<std::string, bool> writer_lost;
  for (const auto& [g, e] : endpoints) {
    if (!e.writer || !e.lost) continue;
    const auto it = participants.find(prefix_of(g));
    if (it != participants.end()) writer_lost[it->second.name] = true;
  }
  std::vector<std::string> names;
  for (const auto& [n, pi] : by_name) names.push_back(n);
  for (const auto& [n, p] : processes) {
    if (!by_name.count(n)) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  Json procs = Json::array();
  std::uint64_t alive_count = 0, lost_sum = 0, rejected_sum = 0, safe = 0, degraded = 0;
  const double status_period = opt.rig ? opt.rig->timing.status_period_s : 0.5;
  for (const auto& n : names) {
    Json pj;
    const ParticipantInfo* pi = by_name.count(n) ? by_name[n] : nullptr;
    const ProcessInfo* p = processes.count(n) ? &processes.at(n) : nullptr;
    pj["name"] = n;
    pj["host"] = pi != nullptr ? Json(pi->host) : Json(nullptr);
    pj["pid"] = pi != nullptr && pi->pid ? Json(*pi->pid) : Json(nullptr);
    pj["participant"] = pi != nullptr ? Json(pi->status) : Json(nullptr);
    std::string state = "unknown";
    if (p != nullptr && p->have_status && (!p->have_health || p->status_rx_ns >= p->health_rx_ns)) {
      state = state_text(p->status.state());
    } else if (p != nullptr && p->have_health) {
      state = state_text(p->health.state());
    }
    pj["state"] = state;
    pj["detail"] = p != nullptr && p->have_status ? Json(p->status.detail().to_string()) : Json(nullptr);
    std::string liveliness = "alive";
    if (p != nullptr && p->heartbeat_lost) {
      liveliness = "lost";
    } else if (writer_lost.count(n)) {
      liveliness = "lost";
    } else if (pi != nullptr && pi->status == "dropped") {
      liveliness = "lost";
    } else if (pi != nullptr && pi->status == "removed") {
      liveliness = "gone";
    } else if (pi == nullptr) {
      liveliness = "unknown";
    }
    pj["liveliness"] = liveliness;
    pj["liveliness_lost_at_ns"] = p != nullptr && p->lost_events > 0 ? Json(p->lost_at_ns) : Json(nullptr);
    if (liveliness == "alive") ++alive_count;
    if (state == "safe_state") ++safe;
    if (state == "degraded") ++degraded;
    if (p != nullptr && p->have_health) {
      const auto& h = p->health;
      const double age = static_cast<double>(now_rt - p->health_rx_ns) * 1e-9;
      pj["health_age_s"] = round3(age);
      pj["health_stale"] = age > 3.0 * status_period;
      pj["frame_seq"] = h.stamp().frame_seq();
      pj["cycles"] = h.cycle_count();
      pj["cycle_rate_hz"] = p->cycle_rate_hz ? Json(round3(*p->cycle_rate_hz)) : Json(nullptr);
      Json ct;
      ct["p50_us"] = round3(us(h.compute_p50_ns()));
      ct["p99_us"] = round3(us(h.compute_p99_ns()));
      ct["max_us"] = round3(us(h.compute_max_ns()));
      pj["compute_us"] = ct;
      pj["cpu_percent"] = round3(h.cpu_percent());
      pj["rss_bytes"] = h.rss_bytes();
      const std::uint64_t lost = h.samples_lost() >= p->base_lost ? h.samples_lost() - p->base_lost : 0;
      const std::uint64_t rej = h.rejected_inputs() >= p->base_rejected ? h.rejected_inputs() - p->base_rejected : 0;
      pj["samples_lost"] = lost;
      pj["rejected_inputs"] = rej;
      // Why, per reason (the same baseline as rejected_inputs), and the last one's reason.
      Json by = Json::object();
      const auto& reasons = h.rejected_by_reason();
      for (std::size_t i = 1; i < reasons.size() && i < rig::kInputFaultCount; ++i) {
        const std::uint64_t base = p->base_rejected_by[i];
        const std::uint64_t count = reasons[i] >= base ? reasons[i] - base : reasons[i];
        if (count > 0) by[rig::key_of(static_cast<rig::InputFault>(i))] = count;
      }
      pj["rejected_by_reason"] = by;
      pj["last_rejection"] = h.last_rejection() == 0 || h.last_rejection() >= rig::kInputFaultCount
                                 ? Json(nullptr)
                                 : Json(rig::key_of(static_cast<rig::InputFault>(h.last_rejection())));
      pj["liveliness_changes"] = h.liveliness_changes();
      lost_sum += lost;
      rejected_sum += rej;
      Json dm = Json::object();
      std::uint64_t off = 0, req = 0;
      for (const auto& tc : h.deadline_missed_offered()) {
        const std::string t = tc.topic().to_string();
        const auto b = p->base_offered.count(t) ? p->base_offered.at(t) : 0;
        off += tc.count() >= b ? tc.count() - b : tc.count();  // smaller: a restarted process
      }
      for (const auto& tc : h.deadline_missed_requested()) {
        const std::string t = tc.topic().to_string();
        const auto b = p->base_requested.count(t) ? p->base_requested.at(t) : 0;
        req += tc.count() >= b ? tc.count() - b : tc.count();
      }
      dm["offered"] = off;
      dm["requested"] = req;
      pj["deadline_missed"] = dm;
    } else {
      pj["health_age_s"] = nullptr;
      pj["health_stale"] = nullptr;
      pj["frame_seq"] = nullptr;
      pj["cycles"] = nullptr;
      pj["cycle_rate_hz"] = nullptr;
      pj["compute_us"] = nullptr;
      pj["cpu_percent"] = nullptr;
      pj["rss_bytes"] = nullptr;
      pj["samples_lost"] = nullptr;
      pj["rejected_inputs"] = nullptr;
      pj["rejected_by_reason"] = nullptr;
      pj["last_rejection"] = nullptr;
      pj["liveliness_changes"] = nullptr;
      pj["deadline_missed"] = nullptr;
    }
    pj["held_cycles"] = p != nullptr && p->have_status ? Json(p->status.held_cycles()) : Json(nullptr);
    procs.push_back(std::move(pj));
  }
  s["processes"] = std::move(procs);

  // ---- flat metrics (the --fail-on vocabulary)
  const auto ms = [](const Percentiles& p, std::int64_t v) {
    return p.count > 0 ? Json(round3(static_cast<double>(v) * 1e-6)) : Json(nullptr);
  };
  Json m;
  m["deadline_miss"] = offered_sum + requested_sum;
  m["deadline_miss_offered"] = offered_sum;
  m["deadline_miss_requested"] = requested_sum;
  m["liveliness_lost"] = liveliness_sum;
  m["loop_p50_ms"] = ms(lt, lt.p50_ns);
  m["loop_p99_ms"] = ms(lt, lt.p99_ns);
  m["loop_max_ms"] = ms(lt, lt.max_ns);
  m["loop_window_p99_ms"] = ms(lw, lw.p99_ns);
  m["loop_rx_p99_ms"] = ms(lrx, lrx.p99_ns);
  m["loop_samples"] = lt.count;
  m["unanswered_frames"] = unanswered;
  m["processes"] = names.size();
  m["processes_alive"] = alive_count;
  m["safe_state"] = safe;
  m["degraded"] = degraded;
  m["samples_lost"] = lost_sum;
  m["rejected_inputs"] = rejected_sum;
  m["monitor_gaps"] = gaps;
  for (auto& [k, v] : metrics.items()) m[k] = v;
  s["metrics"] = std::move(m);
  return s;
}

// ============================================================ Monitor ==

Monitor::Monitor(MonitorOptions options) : options_(std::move(options)), impl_(std::make_unique<Impl>(options_)) {}

Monitor::~Monitor() = default;

Json Monitor::tick() {
  const std::int64_t now = rig::monotonic_ns();
  const double window_s = static_cast<double>(now - impl_->last_tick_mono_ns) * 1e-9;
  impl_->last_tick_mono_ns = now;
  Json s = impl_->build(window_s);
  std::lock_guard<std::mutex> l(impl_->mu);
  ++impl_->tick_count;
  Json h;
  h["t_s"] = s["uptime_s"];
  h["loop_p50_us"] = s["loop"]["window"]["p50_us"];
  h["loop_p99_us"] = s["loop"]["window"]["p99_us"];
  h["loop_max_us"] = s["loop"]["window"]["max_us"];
  h["loop_rx_p99_us"] = s["loop"]["rx_window"]["p99_us"];
  h["deadline_missed"] = s["metrics"]["deadline_miss"];
  impl_->history.push_back(std::move(h));
  while (impl_->history.size() > options_.history_points) impl_->history.pop_front();
  impl_->last = s;
  return s;
}

Json Monitor::snapshot() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->last;
}

Json Monitor::history() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  Json out;
  for (const char* k : {"t_s", "loop_p50_us", "loop_p99_us", "loop_max_us", "loop_rx_p99_us", "deadline_missed"}) {
    Json a = Json::array();
    for (const auto& h : impl_->history) a.push_back(h[k]);
    out[k] = std::move(a);
  }
  return out;
}

Json Monitor::signals() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  Json out;
  out["window_s"] = options_.signal_window_s;
  Json ser = Json::object();
  for (const char* k : {"z_s_m", "f_a_n", "f_d_n", "i_sv_m", "lambda1", "lambda2", "lambda3", "lambda4", "lambda5"}) {
    Json a = Json::array();
    if (const auto it = impl_->series.find(k); it != impl_->series.end()) {
      for (const auto& p : it->second.points) {
        a.push_back(Json::array({p[0], std::isfinite(p[1]) ? Json(p[1]) : Json(nullptr)}));
      }
    }
    ser[k] = std::move(a);
  }
  out["series"] = std::move(ser);
  return out;
}

double Monitor::uptime_s() const { return static_cast<double>(rig::monotonic_ns() - impl_->start_mono_ns) * 1e-9; }

}  // namespace hil::monitor
