// The monitor: its participant and readers, what each sample updates, the API.
#include "monitor_impl.h"

namespace hil::monitor {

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
      newest_seq = std::max(newest_seq, seq);
      loop.on_frame(seq, m.source_timestamp_ns);
    } else if constexpr (t == rig::Topic::valve_command) {
      loop.on_command(seq, m.source_timestamp_ns, m.reception_timestamp_ns);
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
        const auto& found = s.detected_by_check();
        for (std::size_t i = 0; i < found.size() && i < ingest::kPlausibilityCheckCount; ++i) {
          p.base_detected_by[i] = found[i];
        }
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
