// What the monitor learns from discovery, and liveliness: writers' liveliness
// changes and the Health lease of every process.
#include "monitor_impl.h"

namespace hil::monitor {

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

}  // namespace hil::monitor
