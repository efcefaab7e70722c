#pragma once
// The monitor's parts (private to hil_monitor): what it knows of the rig
// (participants, endpoints, per-topic statistics, processes, signals) and
// Monitor::Impl, whose member functions live in one file per job:
//   monitor.cpp    the participant, the readers, what each sample updates, the API
//   discovery.cpp  discovery events, writers' liveliness and the Health lease
//   series.cpp     the signal series of the page
//   snapshot.cpp   the JSON snapshot (schema/snapshot.schema.json)
// The loop join is a class of its own (hil/monitor/loop_join.h).
#include "hil/monitor/monitor.h"

#include "hil/ingest/plausibility.h"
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
#include "hil/monitor/loop_join.h"

namespace hil::monitor {

namespace impl {

using Guid = transport::Guid;
using Prefix = transport::GuidPrefix;
using transport::prefix_of;

inline std::string hex(const std::uint8_t* d, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 12) s += '.';
    s += digits[d[i] >> 4];
    s += digits[d[i] & 15];
  }
  return s;
}

inline Json opt_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }
inline double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }
inline double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

inline Json pct_json(const Percentiles& p) {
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

inline const char* state_text(hil_idl::ProcessState s) {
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
  std::array<std::uint64_t, ingest::kPlausibilityCheckCount> base_detected_by{};  ///< plausibility findings, likewise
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

}  // namespace impl

using namespace impl;  // the parts' own vocabulary, in this private header only

// ============================================================== Impl ==

struct Monitor::Impl final : public transport::DiscoveryObserver {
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
  void add_point(const char* name, double t, double v, bool always);
  /// The rig's period [s], else the one estimated from plant_truth (1 ms until then).
  double period_s() const;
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

  LoopJoin loop;  // sensor frame -> valve command by frame_seq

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

}  // namespace hil::monitor
