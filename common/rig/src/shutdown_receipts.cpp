#include "hil/rig/shutdown_receipts.h"

#include "hil/rig/rig_identity.h"

#include <algorithm>

namespace hil::rig {

// RigStatus carries one count per topic in a bounded sequence: a topic more
// than it holds would make every RigStatus write fail.
static_assert(kTopicCount <= hil_idl::RIG_STATUS_MAX_TOPICS, "raise RIG_STATUS_MAX_TOPICS in idl/RigStatus.idl");

void put_counts(const FrameCounts& counts, std::vector<std::uint64_t>& out) {
  out.assign(counts.begin(), counts.end());
}

void ReceiptTracker::on_sample(Topic t, const std::array<std::uint8_t, 16>& writer_guid,
                               std::uint64_t sequence_number, std::uint64_t frame_seq) noexcept {
  PerTopic& p = topics_[index(t)];
  if (!p.any || writer_guid != p.writer) {
    // A new writer on the topic (the first, or a restarted process): follow it.
    p.any = true;
    p.writer = writer_guid;
    p.first_seq = sequence_number;
    p.max_seq = sequence_number;
    p.count = 0;
    p.lost_base = p.lost_total;
    p.max_frame = frame_seq;
  }
  ++p.count;
  p.first_seq = std::min(p.first_seq, sequence_number);  // a repair of one before the first seen
  p.max_seq = std::max(p.max_seq, sequence_number);
  p.max_frame = std::max(p.max_frame, frame_seq);
  settle(p);
}

void ReceiptTracker::on_lost(Topic t, std::uint64_t lost_total) noexcept {
  PerTopic& p = topics_[index(t)];
  p.lost_total = std::max(p.lost_total, lost_total);
  if (p.any) settle(p);
}

void ReceiptTracker::settle(PerTopic& p) noexcept {
  const std::uint64_t span = p.max_seq - p.first_seq + 1;  // sequence numbers from the first seen to the highest
  if (p.count + (p.lost_total - p.lost_base) >= span) p.receipt = std::max(p.receipt, p.max_frame + 1);
}

FrameCounts ReceiptTracker::receipts() const noexcept {
  FrameCounts r;
  for (std::size_t i = 0; i < kTopicCount; ++i) r[i] = topics_[i].read ? topics_[i].receipt : kNotRead;
  return r;
}

bool PeerTable::observe(const hil_idl::RigStatus& s, const transport::GuidPrefix& from) {
  if (!same_launch(s.rig_id(), own_rig_id_)) {
    foreign_.insert(s.process().to_string() + "@" + rig_id_text(s.rig_id()));
    return false;
  }
  if (from != transport::GuidPrefix{}) members_.insert(from);
  Peer& p = peers_[s.process().to_string()];
  p.state = s.state();
  p.observer = s.detail().to_string().rfind(std::string(kObserverDetailPrefix), 0) == 0;
  p.last_command_seq = s.last_command_seq();
  p.received = s.received_frames();
  return s.state() == hil_idl::PROCESS_STOPPED && !s.sent_frames().empty();
}

std::int32_t PeerTable::member_readers(const std::vector<transport::Guid>& readers) const {
  std::int32_t n = 0;
  for (const auto& g : readers) n += is_member(transport::prefix_of(g)) ? 1 : 0;
  return n;
}

bool PeerTable::ready(const std::string& process) const {
  const auto it = peers_.find(process);
  return it != peers_.end() &&
         (it->second.state == hil_idl::PROCESS_RUNNING || it->second.state == hil_idl::PROCESS_DEGRADED);
}

std::vector<std::string> PeerTable::ready_observers() const {
  std::vector<std::string> out;
  for (const auto& [name, p] : peers_) {
    if (p.observer && ready(name)) out.push_back(name);
  }
  return out;
}

std::vector<PeerTable::Missing> PeerTable::missing_receipts(const FrameCounts& sent) const {
  std::vector<Missing> out;
  for (const auto& [name, p] : peers_) {
    const bool cycling = p.state == hil_idl::PROCESS_RUNNING || p.state == hil_idl::PROCESS_DEGRADED ||
                         p.state == hil_idl::PROCESS_PAUSED;
    if (!p.observer || !cycling || p.received.empty()) continue;
    for (const TopicInfo& t : kTopics) {
      const auto i = static_cast<std::size_t>(t.topic);
      if (!t.data || sent[i] == 0) continue;
      const std::uint64_t got = i < p.received.size() ? p.received[i] : kNotRead;
      if (got < sent[i]) out.push_back({name, t.topic, got, sent[i]});
    }
  }
  return out;
}

std::vector<std::string> PeerTable::unacknowledged(const std::vector<std::string>& peers, std::uint64_t seq) const {
  std::vector<std::string> out;
  for (const auto& name : peers) {
    const auto it = peers_.find(name);
    if (it == peers_.end() ||
        (it->second.last_command_seq < seq && it->second.state != hil_idl::PROCESS_STOPPED)) {
      out.push_back(name);
    }
  }
  return out;
}

}  // namespace hil::rig
