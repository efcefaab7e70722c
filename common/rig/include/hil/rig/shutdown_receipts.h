#pragma once
/// @file shutdown_receipts.h
/// Whom a stopping rig process waits for (issue 20, case 5).
///
/// A writer that is deleted can no longer resend what a reader lost, so a
/// process keeps its writers until the readers that record the run have
/// what it wrote. Fast DDS's wait_for_acknowledgments waits for every
/// matched reader, the rig's and anyone else's, and 2.9.1 cannot tell them
/// apart (DataWriter::get_matched_subscriptions returns RETCODE_UNSUPPORTED):
/// one foreign reader that matched and never acknowledged held every process
/// for its whole budget. So the rig acknowledges at application level, over
/// RigStatus (idl/RigStatus.idl):
///  - a process that stops publishes STOPPED with `sent_frames`: per data
///    topic (one writer each, topics.h), 1 + the last frame_seq it wrote;
///  - each of the rig's observers (a RigStatus whose detail starts with
///    "observer", of this launch) answers with `received_frames`: per topic,
///    1 + the highest frame_seq it received while no sample before it was
///    missing (ReceiptTracker: a sample lost in transport holds the receipt
///    back until its repair arrives; kNotRead for a topic it does not read);
///  - the stopping process waits until every observer's receipt covers what
///    it sent, or its budget ends;
///  - the plant's SHUTDOWN counts as acknowledged by a peer once the peer's
///    RigStatus shows last_command_seq >= the command's, or the peer stopped.
/// A reader that publishes no receipt (hil monitor, a foreign participant)
/// is never waited for. Pure bookkeeping: no DDS, no clock.

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <hil_idl/RigStatus.h>
#include "hil/rig/topics.h"
#include "hil/transport/discovery.h"

namespace hil::rig {

/// One entry per rig topic, in the order of Topic.
using FrameCounts = std::array<std::uint64_t, kTopicCount>;
/// received_frames entry of a topic an observer does not read.
inline constexpr std::uint64_t kNotRead = std::numeric_limits<std::uint64_t>::max();

/// `counts` into a RigStatus sequence (sent_frames or received_frames).
void put_counts(const FrameCounts& counts, std::vector<std::uint64_t>& out);

/// An observer's side: its receipts from what its readers took. Per topic
/// the writer that delivered last is followed (a restarted process is a new
/// writer, numbered from 1 again); its samples are "hole-free" while every
/// RTPS sequence number from its first one seen up to the highest has either
/// arrived or been reported lost by DDS (a GAP: the writer no longer has
/// it, no repair will come). The receipt is 1 + the highest frame_seq seen
/// at a hole-free moment.
class ReceiptTracker {
 public:
  /// Topics not marked read() report kNotRead.
  void read(Topic t) noexcept { topics_[index(t)].read = true; }
  /// One sample taken. Not thread-safe: one caller at a time.
  void on_sample(Topic t, const std::array<std::uint8_t, 16>& writer_guid, std::uint64_t sequence_number,
                 std::uint64_t frame_seq) noexcept;
  /// The topic reader's total of samples DDS reported lost (monotonic).
  void on_lost(Topic t, std::uint64_t lost_total) noexcept;
  FrameCounts receipts() const noexcept;

 private:
  struct PerTopic {
    bool read = false;
    bool any = false;
    std::array<std::uint8_t, 16> writer{};
    std::uint64_t first_seq = 0;   ///< first sequence number seen from this writer
    std::uint64_t max_seq = 0;
    std::uint64_t count = 0;       ///< samples taken from this writer
    std::uint64_t lost_total = 0;  ///< the reader's lost total, now
    std::uint64_t lost_base = 0;   ///< ... when this writer became the followed one
    std::uint64_t max_frame = 0;
    std::uint64_t receipt = 0;
  };
  static std::size_t index(Topic t) noexcept { return static_cast<std::size_t>(t); }
  static void settle(PerTopic& p) noexcept;
  std::array<PerTopic, kTopicCount> topics_{};
};

/// When an observer publishes its receipts (its RigStatus' received_frames):
/// at once when a stopping process asks, then at each growth for
/// kAnswerWindow_ns after the last ask (longer than a stopping process's
/// budget), kMinInterval_ns apart at most, so that a stopping writer learns
/// of a repaired tail without a status per sample, and a process that
/// stopped mid-run (and restarted) does not leave the observer publishing
/// at 100 Hz for the rest of the run. The rule of every observer (hil
/// record through ServiceRuntime, the launcher's RunCollector).
class ReceiptAnswers {
 public:
  static constexpr std::int64_t kMinInterval_ns = 10'000'000;
  static constexpr std::int64_t kAnswerWindow_ns = 3'000'000'000;

  /// Whether to publish now. `asked`: a stopping process asked since the
  /// last call; `receipts_now()`: the current receipts (called only within
  /// the answer window).
  template <class ReceiptsNow>
  bool due(bool asked, std::int64_t now_ns, ReceiptsNow&& receipts_now) {
    if (asked) {
      wanted_until_ns_ = now_ns + kAnswerWindow_ns;
      return true;
    }
    return now_ns < wanted_until_ns_ && now_ns - published_ns_ >= kMinInterval_ns && receipts_now() != published_;
  }
  /// The receipts just published, and when.
  void published(const FrameCounts& receipts, std::int64_t now_ns) noexcept {
    published_ = receipts;
    published_ns_ = now_ns;
  }

 private:
  std::int64_t wanted_until_ns_ = std::numeric_limits<std::int64_t>::min();  ///< growth is answered until then
  FrameCounts published_{};
  std::int64_t published_ns_ = 0;
};

class PeerTable {
 public:
  /// @param own_rig_id  this process's launch (rig_identity.h); 0: started by hand
  explicit PeerTable(std::uint64_t own_rig_id) : own_rig_id_(own_rig_id) {}

  /// Takes one RigStatus, keeping the newest per process; another launch's
  /// (non-zero id other than ours, both non-zero) is ignored. `from`: the
  /// participant that wrote it, a member of this rig from then on.
  /// @return true if it asks for receipts: a process that stopped and lists sent_frames
  bool observe(const hil_idl::RigStatus& status, const transport::GuidPrefix& from = {});

  /// Whether the participant `prefix` published a RigStatus of this rig (a
  /// loop process or an observer: every reader the rig's writers wait for),
  /// unlike a foreign reader (a hil monitor, a probe) that publishes none.
  bool is_member(const transport::GuidPrefix& prefix) const { return members_.count(prefix) > 0; }
  /// How many of `readers` belong to members.
  std::int32_t member_readers(const std::vector<transport::Guid>& readers) const;

  /// Whether `process` last reported itself running (RUNNING or DEGRADED).
  bool ready(const std::string& process) const;
  /// The observers that last reported themselves running.
  std::vector<std::string> ready_observers() const;
  /// "<process>@<rig id>" of every RigStatus of another launch seen.
  const std::set<std::string>& foreign() const noexcept { return foreign_; }

  struct Missing {
    std::string observer;
    Topic topic;
    std::uint64_t received;  ///< 1 + its highest frame_seq (0: none)
    std::uint64_t sent;      ///< 1 + our last frame_seq
  };
  /// Every (observer, data topic) whose receipt does not yet cover `sent`
  /// (0 entries: nothing sent on that topic). Observers that stopped, are
  /// in the safe state, or publish no receipts are not waited for.
  std::vector<Missing> missing_receipts(const FrameCounts& sent) const;

  /// The processes of `peers` that have not acknowledged command `seq` yet
  /// (never seen counts as not acknowledged).
  std::vector<std::string> unacknowledged(const std::vector<std::string>& peers, std::uint64_t seq) const;

 private:
  struct Peer {
    hil_idl::ProcessState state = hil_idl::PROCESS_STARTING;
    bool observer = false;
    std::uint64_t last_command_seq = 0;
    std::vector<std::uint64_t> received;
  };
  std::uint64_t own_rig_id_;
  std::map<std::string, Peer> peers_;
  std::set<transport::GuidPrefix> members_;
  std::set<std::string> foreign_;
};

}  // namespace hil::rig
