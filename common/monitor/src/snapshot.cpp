// The monitor's JSON snapshot (schema/snapshot.schema.json).
#include "monitor_impl.h"

namespace hil::monitor {

namespace {

/// Counts per reason code since the monitor's baseline (codes 1..n-1; a count
/// below its baseline: a restarted process, counted from 0), keyed by name;
/// and the name of the last code (null for 0 or out of range).
template <class Code, std::size_t N, class Seq, class KeyOf>
Json counts_since(const Seq& now, const std::array<std::uint64_t, N>& base, KeyOf key_of) {
  Json by = Json::object();
  for (std::size_t i = 1; i < now.size() && i < N; ++i) {
    const std::uint64_t count = now[i] >= base[i] ? now[i] - base[i] : now[i];
    if (count > 0) by[key_of(static_cast<Code>(i))] = count;
  }
  return by;
}
template <class Code, std::size_t N, class KeyOf>
Json last_code(std::uint32_t code, KeyOf key_of) {
  return code == 0 || code >= N ? Json(nullptr) : Json(key_of(static_cast<Code>(code)));
}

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
  Json loop_j;
  // Copies: exact percentiles reorder their input.
  std::vector<std::int64_t> window = loop.window_ns(), rx_window = loop.rx_window_ns();
  loop_j["from"] = "hil/sensor_frame";
  loop_j["to"] = "hil/valve_command";
  const Percentiles lw = exact_percentiles(window);
  const Percentiles lt = loop.total().percentiles();
  const Percentiles lrx = loop.rx_total().percentiles();
  loop_j["window"] = pct_json(lw);
  loop_j["total"] = pct_json(lt);
  loop_j["rx_window"] = pct_json(exact_percentiles(rx_window));
  loop_j["rx_total"] = pct_json(lrx);
  loop_j["frames"] = loop.frames();
  loop_j["answered"] = loop.answered();
  loop_j["unanswered"] = loop.unanswered();
  Json hist;
  const auto& edges = display_edges_ns();
  Json edges_us = Json::array();
  for (const auto e : edges) edges_us.push_back(round3(us(e)));
  hist["edges_us"] = std::move(edges_us);
  hist["counts"] = loop.total().bin(edges);
  hist["window_counts"] = [&] {
    Histogram h;
    for (const auto v : loop.window_ns()) h.record(v);
    return h.bin(edges);
  }();
  loop_j["histogram"] = std::move(hist);
  loop.clear_window();
  s["loop"] = std::move(loop_j);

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
      const auto rig_key = [](rig::InputFault f) { return rig::key_of(f); };
      const auto check_key = [](ingest::PlausibilityCheck c) { return ingest::key_of(c); };
      pj["rejected_by_reason"] = counts_since<rig::InputFault>(h.rejected_by_reason(), p->base_rejected_by, rig_key);
      pj["last_rejection"] = last_code<rig::InputFault, rig::kInputFaultCount>(h.last_rejection(), rig_key);
      // Plausibility findings (ingest.checks) per check, since the monitor joined.
      pj["detected_by_check"] =
          counts_since<ingest::PlausibilityCheck>(h.detected_by_check(), p->base_detected_by, check_key);
      pj["last_detection"] =
          last_code<ingest::PlausibilityCheck, ingest::kPlausibilityCheckCount>(h.last_detection(), check_key);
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
      pj["detected_by_check"] = nullptr;
      pj["last_detection"] = nullptr;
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
  m["unanswered_frames"] = loop.unanswered();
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

}  // namespace hil::monitor
