#pragma once
/// @file recorder.h
/// Recorder: subscribes to a set of topics on a participant and writes every
/// sample into a session file (session.h), losing nothing it can help and
/// hiding nothing it could not.
///
///   DDS listener threads ──try_push──▶ BoundedQueue ──▶ writer thread ──▶ SQLite (WAL)
///
///  - A listener only serialises the sample back to CDR into a preallocated
///    slot and publishes it: no lock, no allocation (for samples up to the
///    slot's reserved size), no I/O, never blocks. A full queue drops the
///    sample and counts it (queue_overflow).
///  - The writer thread inserts in batched transactions and commits at least
///    every `flush_period` (and after `max_batch` rows): a recorder killed at
///    any instant leaves a file holding everything up to its last commit.
///  - Per topic and writer it checks the RTPS sequence numbers: a gap is a
///    `sequence_gap` row in the losses table; DDS's sample-lost total and the
///    queue drops are recorded too (losses, topic_stats).
///  - A write error (disk full, file size cap, I/O error) logs the reason,
///    closes the file as far as it got and turns the recorder `failed`: its
///    readers keep taking samples (and count them not recorded), so the rig's
///    writers never wait on it.
///
/// Readers use the QoS given per topic (observer_qos(): deep history, no data
/// sharing), so a late recorder never stalls the rig either.
///
/// Threading: the control methods (pause ... stop, start) may be called from
/// any one thread; they return once the writer thread has applied them.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "hil/recording/bounded_queue.h"
#include "hil/rig/shutdown_receipts.h"
#include "hil/recording/session.h"
#include "hil/recording/types.h"
#include "hil/transport/qos.h"

namespace hil::transport {
class Participant;
}

namespace hil::recording {

/// One topic to record.
struct RecordTopic {
  std::string name;                 ///< DDS topic name
  const TypeOps* type = nullptr;    ///< its type (find_type)
  transport::QosConfig qos;         ///< the topic's QoS in the rig (stored in the session)
  transport::QosConfig reader_qos;  ///< what the recorder's reader requests
};

struct RecorderOptions {
  std::string path;                                   ///< session file
  SessionWriter::Options file;                        ///< overwrite, size cap, sync
  std::chrono::milliseconds flush_period{100};        ///< commit at least this often (> 0)
  std::size_t queue_capacity = 65536;                 ///< samples (rounded up to a power of 2)
  std::size_t slot_bytes = 512;                       ///< bytes reserved per queue slot
  std::size_t max_batch = 20000;                      ///< rows per transaction before an early commit
  bool start_paused = false;                          ///< open the file but drop samples until resume()
  std::map<std::string, std::string> metadata;        ///< written into the metadata table
};

enum class RecorderState : std::uint8_t { recording, paused, stopped, failed };
std::string_view to_string(RecorderState s) noexcept;

struct RecorderTopicCounters {
  std::string name;
  std::uint64_t received = 0;              ///< samples handed over while recording
  std::uint64_t recorded = 0;              ///< rows written (committed or about to be)
  std::uint64_t sequence_gap_samples = 0;  ///< samples missing between recorded ones
  std::uint64_t dds_samples_lost = 0;      ///< DDS on_sample_lost total
  std::uint64_t queue_dropped = 0;         ///< dropped: queue full
  std::uint64_t paused_dropped = 0;        ///< dropped on purpose while paused
  std::uint64_t not_recorded = 0;          ///< arrived while stopped / failed
  std::int32_t matched_writers = 0;
};

class Recorder final : public SampleSink {
 public:
  /// Opens the session file, writes its topics and metadata, starts the
  /// writer thread and creates one reader per topic.
  /// @throws SessionError if the file cannot be created (path, permissions, exists)
  /// @throws std::runtime_error / hil::ConfigError if DDS refuses a reader
  Recorder(transport::Participant& participant, std::vector<RecordTopic> topics, RecorderOptions options);
  ~Recorder() override;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Waits until every topic has at least `writers` matched writers.
  bool wait_matched(std::chrono::nanoseconds timeout, std::int32_t writers = 1) const;

  void pause();
  void resume();
  /// Commits what is queued, finalises the file and stops recording (the
  /// readers stay; what arrives is counted not recorded). No-op unless
  /// recording or paused.
  void stop(const std::string& reason);
  /// A new session at `path` (after stop() or a failure).
  /// @throws SessionError if it cannot be created (the recorder stays stopped)
  void start(const std::string& path);

  /// Waits until the queue is empty and committed and nothing new arrived
  /// for `quiet`, at most `max`, calling `each_tick` every 5 ms meanwhile
  /// (hil record answers receipt requests there). @return true if it got quiet
  bool drain(std::chrono::milliseconds quiet, std::chrono::milliseconds max,
             const std::function<void()>& each_tick = {});

  RecorderState state() const noexcept { return static_cast<RecorderState>(state_.load(std::memory_order_acquire)); }
  /// Why the recorder failed ("" if it did not).
  std::string error() const;
  /// The current (or last) session file.
  std::string path() const;
  std::vector<RecorderTopicCounters> counters() const;
  std::uint64_t recorded() const noexcept { return recorded_total_.load(std::memory_order_relaxed); }
  std::size_t queued() const noexcept { return queue_.size_approx(); }
  const std::vector<RecordTopic>& topics() const noexcept { return topics_; }
  /// Shutdown receipts of the rig's data topics it reads (hil/rig/shutdown_receipts.h):
  /// what arrived, in any state (paused, stopped), so the rig's writers stay until then.
  rig::FrameCounts receipts() const;

  void on_sample(std::uint16_t topic_index, const transport::SampleMeta& meta, std::optional<std::uint64_t> frame_seq,
                 std::span<const std::uint8_t> cdr) noexcept override;

 private:
  struct Slot {
    std::uint16_t topic = 0;
    transport::SampleMeta meta;
    std::optional<std::uint64_t> frame_seq;
    std::vector<std::uint8_t> bytes;
  };
  struct TopicState {
    std::atomic<std::uint64_t> received{0}, recorded{0}, gaps{0}, dds_lost{0}, queue_dropped{0}, paused_dropped{0},
        not_recorded{0};
    // writer thread only:
    std::uint64_t dds_lost_logged = 0;
    std::uint64_t queue_dropped_logged = 0;
  };
  struct WriterState {
    std::int64_t id = 0;
    std::uint64_t last_seq = 0;
    bool resync = false;
  };
  enum class Request : std::uint8_t { none, pause, resume, stop, start, quit };

  void run();
  void open_session(const std::string& path);
  void write_slot(Slot& s);
  void flush();
  void fail(const std::string& why) noexcept;
  void finish_session(const std::string& reason);
  std::size_t pop_batch(std::size_t max);
  void handle(Request r);
  void note_event(const std::string& kind, const std::string& detail);

  transport::Participant& participant_;
  std::vector<RecordTopic> topics_;
  RecorderOptions options_;
  std::unique_ptr<TopicState[]> state_of_;
  BoundedQueue<Slot> queue_;
  std::atomic<std::uint8_t> state_{0};
  std::atomic<std::uint64_t> recorded_total_{0};
  std::atomic<std::uint64_t> popped_{0};
  std::atomic<std::uint64_t> committed_{0};
  std::atomic<bool> flush_now_{false};

  // writer thread
  std::unique_ptr<SessionWriter> session_;
  std::unordered_map<std::string, WriterState> writers_;
  std::vector<std::int64_t> topic_ids_;
  std::size_t rows_in_tx_ = 0;
  std::chrono::steady_clock::time_point next_flush_{};
  std::vector<std::pair<std::string, std::string>> events_;  // pending (kind, detail), under mutex_

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Request request_ = Request::none;
  std::string request_arg_;
  std::string request_error_;
  bool request_done_ = false;
  std::string error_;
  std::string path_;

  std::vector<std::unique_ptr<RecordingReader>> readers_;
  std::vector<std::optional<rig::Topic>> rig_topic_of_;  // per topic index: the rig data topic it is
  mutable std::mutex receipts_mutex_;
  mutable rig::ReceiptTracker receipts_;  // under receipts_mutex_
  std::thread thread_;
};

}  // namespace hil::recording
