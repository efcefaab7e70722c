#pragma once
/// @file session.h
/// The session file: one SQLite 3 database (format 1) per recorded session.
///
///     PRAGMA application_id = 0x48494C53 ('HILS'), user_version = 1 (format version)
///     metadata(key TEXT PRIMARY KEY, value TEXT)
///         format, format_version, recorder, version, host, start_time_ns, start_time (ISO 8601 UTC),
///         end_time_ns, rig_file, rig_name, scenario, scenario_file, mode, domain_id, rate_hz,
///         step_count, controller_mode, controller_cascade, controller_tuned, initial_gains (JSON),
///         plant_process, command_line, finalized ("1" once the recorder closed the file), stop_reason
///     topics(id, name UNIQUE, type_name, type_idl, serialization_format, qos)
///         type_idl: the self-contained IDL text of the type (includes resolved);
///         serialization_format: "cdr" (the 4-byte encapsulation header, then XCDR1 little endian
///         as Fast DDS 2.9.1 sends it); qos: the topic's QoS in the rig as JSON (see qos_to_json)
///     writers(id, topic_id, guid, first_sequence)      one row per DDS writer seen on a topic
///     messages(id, topic_id, writer_id, source_ns, reception_ns, sequence, frame_seq, data)
///         id: arrival order at the recorder; source_ns: the writer's timestamp (write_w_timestamp's);
///         reception_ns: the recorder's clock at reception (ns since the Unix epoch);
///         sequence: the RTPS sequence number in its writer; frame_seq: the sample's
///         stamp.frame_seq; data: the CDR bytes
///     losses(id, topic_id, kind, writer_id, first_sequence, count, detected_ns)
///         kind: sequence_gap   count samples of writer_id missing from the file from first_sequence on
///               sample_lost    DDS's on_sample_lost total grew by count
///               queue_overflow the recorder's queue was full: count samples dropped before the file
///     topic_stats(topic_id, received, recorded, sequence_gap_samples, dds_samples_lost, queue_dropped,
///                 paused_dropped, matched_writers, updated_ns)      rewritten at every flush
///     events(id, time_ns, kind, detail)      start, pause, resume, stop, error
///     index messages_by_time(reception_ns), messages_by_topic(topic_id, reception_ns): made at close
///
/// Writes go through WAL with synchronous=NORMAL in batched transactions: a
/// process killed at any instant (SIGKILL) leaves a file that opens with every
/// transaction committed before (the file and its -wal are the session; the
/// first writer to open it folds the WAL back). A clean close checkpoints and
/// switches the file to rollback-journal mode, so it is then one self-contained
/// file.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace hil::recording {

struct TypeOps;

/// 2: PlantTruth gained faults_active and Health detected_by_check (the
/// messages of a format-1 file no longer decode: refused, by name).
inline constexpr int kSessionFormatVersion = 2;
inline constexpr std::int32_t kSessionApplicationId = 0x48494C53;  // 'HILS'

/// A session file cannot be created, written, opened or read; the message
/// names the file and says why. `code()` is the SQLite result code (0 if none).
class SessionError : public std::runtime_error {
 public:
  explicit SessionError(const std::string& message, int code = 0) : std::runtime_error(message), code_(code) {}
  int code() const noexcept { return code_; }
  /// The disk (or the file's size limit) is full.
  bool disk_full() const noexcept;

 private:
  int code_;
};

/// An unknown topic was asked for (the message lists the session's topics).
class UnknownTopicError : public SessionError {
 public:
  using SessionError::SessionError;
};

/// Writes one session file. Not thread-safe: one thread (the recorder's
/// writer thread) uses it. Every method may throw SessionError (e.g. disk full:
/// disk_full()); after one, only close() is meaningful.
class SessionWriter {
 public:
  struct Options {
    bool overwrite = false;         ///< replace an existing file (else: error)
    std::uint64_t max_bytes = 0;    ///< size cap [bytes] (reached = like a full disk); 0: none
    bool synchronous_full = false;  ///< fsync every commit (power-loss safe; slower). Default NORMAL: crash-safe
  };

  /// Creates the file and its tables. @throws SessionError naming the path
  /// (exists, directory missing, not writable, ...)
  SessionWriter(const std::string& path, const Options& options);
  ~SessionWriter();
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  void set_metadata(const std::string& key, const std::string& value);
  /// @return the topic id
  std::int64_t add_topic(const std::string& name, const std::string& type_name, const std::string& type_idl,
                         const nlohmann::json& qos);
  /// @return the writer id
  std::int64_t add_writer(std::int64_t topic_id, const std::string& guid, std::uint64_t first_sequence);

  void begin();
  void add_message(std::int64_t topic_id, std::int64_t writer_id, std::int64_t source_ns, std::int64_t reception_ns,
                   std::uint64_t sequence, std::optional<std::uint64_t> frame_seq, std::span<const std::uint8_t> data);
  void add_loss(std::int64_t topic_id, std::string_view kind, std::optional<std::int64_t> writer_id,
                std::optional<std::uint64_t> first_sequence, std::uint64_t count, std::int64_t detected_ns);
  void add_event(std::int64_t time_ns, std::string_view kind, std::string_view detail);
  struct StatsRow {
    std::int64_t topic_id = 0;
    std::uint64_t received = 0, recorded = 0, sequence_gap_samples = 0, dds_samples_lost = 0, queue_dropped = 0,
                  paused_dropped = 0;
    std::int32_t matched_writers = 0;
  };
  void put_stats(const StatsRow& row, std::int64_t now_ns);
  void commit();
  /// Rolls back an open transaction (after an error); never throws.
  void rollback() noexcept;
  bool in_transaction() const noexcept { return in_tx_; }

  /// Indexes, metadata finalized = 1, checkpoint, rollback-journal mode, close.
  void finalize();
  /// Closes without finalizing (what a crash leaves, minus the crash).
  void close() noexcept;

  const std::string& path() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool in_tx_ = false;
};

struct TopicRecord {
  std::int64_t id = 0;
  std::string name;
  std::string type_name;
  std::string type_idl;
  std::string serialization_format;
  std::string qos_json;
  const TypeOps* type = nullptr;  ///< nullptr if this build does not know the type
};

/// One message; `data` is valid during the callback only.
struct MessageRecord {
  std::int64_t id = 0;
  std::int64_t topic_id = 0;
  std::int64_t writer_id = 0;
  std::int64_t source_ns = 0;
  std::int64_t reception_ns = 0;
  std::uint64_t sequence = 0;
  std::optional<std::uint64_t> frame_seq;
  std::span<const std::uint8_t> data;
};

struct LossRecord {
  std::int64_t topic_id = 0;
  std::string kind;
  std::optional<std::int64_t> writer_id;
  std::optional<std::uint64_t> first_sequence;
  std::uint64_t count = 0;
  std::int64_t detected_ns = 0;
};

struct EventRecord {
  std::int64_t time_ns = 0;
  std::string kind;
  std::string detail;
};

/// What one topic holds, from the messages and losses tables (and the last
/// flushed topic_stats row).
struct TopicSummary {
  const TopicRecord* topic = nullptr;
  std::uint64_t count = 0;
  std::int64_t first_ns = 0;  ///< reception time of the first / last message (0 if none)
  std::int64_t last_ns = 0;
  std::uint64_t writers = 0;
  std::uint64_t sequence_gap_samples = 0;  ///< losses: samples missing between recorded ones
  std::uint64_t dds_samples_lost = 0;      ///< losses: DDS on_sample_lost
  std::uint64_t queue_dropped = 0;         ///< losses: recorder queue full
  std::uint64_t paused_dropped = 0;        ///< topic_stats: dropped on purpose while paused
  std::uint64_t received = 0;              ///< topic_stats: samples DDS handed over

  /// Messages per second between the first and the last (0 for < 2 messages).
  double rate_hz() const noexcept;
  std::uint64_t lost() const noexcept { return sequence_gap_samples + queue_dropped; }
};

/// Reads a session file (read-only; never changes it).
class SessionReader {
 public:
  /// @throws SessionError with a clear reason: no such file, not a session
  /// (not SQLite / another SQLite database), truncated, corrupt, newer format
  explicit SessionReader(const std::string& path);
  ~SessionReader();
  SessionReader(const SessionReader&) = delete;
  SessionReader& operator=(const SessionReader&) = delete;

  const std::string& path() const noexcept;
  const std::map<std::string, std::string>& metadata() const noexcept;
  std::optional<std::string> metadata(const std::string& key) const;
  /// The recorder closed the file (false after a crash or SIGKILL).
  bool finalized() const;

  const std::vector<TopicRecord>& topics() const noexcept;
  const TopicRecord* find_topic(std::string_view name) const noexcept;
  const TopicRecord* find_topic(std::int64_t id) const noexcept;
  /// The topic `name` ("hil/plant_state"; a rig topic's key "plant_state" also works).
  /// @throws UnknownTopicError listing the session's topics
  const TopicRecord& topic(std::string_view name) const;

  struct Range {
    std::vector<std::int64_t> topic_ids;   ///< empty: every topic
    std::optional<std::int64_t> from_ns;   ///< reception_ns >= from_ns
    std::optional<std::int64_t> to_ns;     ///< reception_ns <= to_ns
  };
  /// Messages in reception order (reception_ns, then id); `f` returns false to stop.
  /// @throws SessionError if the file is corrupt where it is read
  void for_each_message(const Range& range, const std::function<bool(const MessageRecord&)>& f) const;
  std::uint64_t message_count(const Range& range = {}) const;

  std::vector<TopicSummary> summaries() const;
  std::vector<LossRecord> losses() const;
  std::vector<EventRecord> events() const;
  /// reception_ns of the first and last message (0, 0 if none).
  std::pair<std::int64_t, std::int64_t> time_range() const;

  /// SQLite's quick_check: "ok" or the problems it found.
  std::string integrity_check() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// GUID bytes as 32 hex digits.
std::string guid_hex(const std::array<std::uint8_t, 16>& guid);

}  // namespace hil::recording
