#pragma once
/// @file endpoint.h
/// Type-erased writer and reader: the DDS entities, their listeners and
/// counters. Writer<T> / Reader<T> (writer.h, reader.h) are thin typed
/// shells over these; use those.
///
/// Every DataWriter and DataReader is created WITH its listener and a full
/// status mask (Fast DDS 2.9.1 segfaults when an offered-deadline-missed
/// reaches a participant listener of a writer without its own). Listeners
/// only count (atomics), log (spdlog, at most once per second per status
/// and endpoint) and hand data over; they hold no control logic.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hil/transport/counters.h"
#include "hil/transport/discovery.h"
#include "hil/transport/qos.h"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
class Topic;
class TypeSupport;
class ReadCondition;
}  // namespace eprosima::fastdds::dds

namespace hil::transport {

class Participant;

namespace detail {

class ParticipantCore;

class WriterCore {
 public:
  /// @throws hil::ConfigError if `qos` is invalid
  /// @throws std::runtime_error naming the topic if DDS refuses the topic or writer
  WriterCore(const Participant& participant, const std::string& topic_name,
             const eprosima::fastdds::dds::TypeSupport& type, const QosConfig& qos);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  /// Real-time path: no allocation for bounded types, no logging, no throw.
  bool write(const void* sample) noexcept;
  bool write_w_timestamp(const void* sample, std::int64_t source_timestamp_ns) noexcept;
  bool assert_liveliness() noexcept;
  /// Notes that a sample of frame `frame_seq` was written (Writer<T> calls
  /// it for stamped types). Real-time path: one relaxed atomic store.
  void note_frame(std::uint64_t frame_seq) noexcept {
    if (frame_seq + 1 > frames_sent_.load(std::memory_order_relaxed)) {
      frames_sent_.store(frame_seq + 1, std::memory_order_relaxed);
    }
  }
  /// 1 + the highest frame_seq written (0: none): a stopping process's
  /// sent_frames (hil/rig/shutdown_receipts.h).
  std::uint64_t frames_sent() const noexcept { return frames_sent_.load(std::memory_order_relaxed); }

  WriterCounters counters() const noexcept;
  std::int32_t matched_readers() const noexcept;
  /// The GUIDs of the readers matched now (their prefix: their participant).
  std::vector<Guid> matched_reader_guids() const;
  /// Blocks until at least `count` readers are matched or `timeout` passes.
  bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const;
  /// Blocks until every matched reliable reader has acknowledged every sample
  /// written, or `timeout` passes (false). Immediate for best-effort writers.
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) const;

  const std::string& topic_name() const noexcept { return topic_name_; }
  const std::string& type_name() const noexcept { return type_name_; }
  const QosConfig& qos() const noexcept { return qos_; }
  eprosima::fastdds::dds::DataWriter* native() const noexcept { return writer_; }

  struct Listener;  // defined in endpoint.cpp

 private:
  std::shared_ptr<ParticipantCore> participant_;
  std::string topic_name_;
  std::string type_name_;
  QosConfig qos_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> failed_{0};
  std::atomic<std::uint64_t> frames_sent_{0};
};

class ReaderCore {
 public:
  /// Called on the DDS listener thread with each valid sample (only when a
  /// callback was given at construction).
  using DataCallback = std::function<void(const void* sample, const SampleMeta& meta)>;

  /// With `on_data`, the listener takes every sample (into one sample
  /// allocated here with the type's createData) and calls `on_data`; do not
  /// also take()/wait() then.
  /// @throws hil::ConfigError if `qos` is invalid
  /// @throws std::runtime_error naming the topic if DDS refuses the topic, reader or condition
  ReaderCore(const Participant& participant, const std::string& topic_name,
             const eprosima::fastdds::dds::TypeSupport& type, const QosConfig& qos, DataCallback on_data);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Takes the next valid sample into `sample` (skipping DDS's data-less
  /// notifications). Real-time path. @return false if there is none
  bool take(void* sample, SampleMeta* meta) noexcept;

  /// Blocks until an untaken sample is available, `timeout` passes or
  /// interrupt() is called. Only one thread may wait on a reader.
  /// Allocation-free. @return true if a sample is available
  bool wait(std::chrono::nanoseconds timeout) noexcept;
  /// Takes the next valid sample, waiting up to `timeout` for one (data-less
  /// notifications do not end the wait). Allocation-free.
  /// @return false on timeout or interrupt()
  bool wait_take(void* sample, SampleMeta* meta, std::chrono::nanoseconds timeout) noexcept;
  /// Wakes a wait() in progress (or the next one): it returns false.
  void interrupt() noexcept;

  ReaderCounters counters() const noexcept;
  std::int32_t matched_writers() const noexcept;
  bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const;
  /// Its writers' liveliness now. @return nullopt if DDS refused
  std::optional<LivelinessStatus> liveliness() const;

  const std::string& topic_name() const noexcept { return topic_name_; }
  const std::string& type_name() const noexcept { return type_name_; }
  const QosConfig& qos() const noexcept { return qos_; }
  eprosima::fastdds::dds::DataReader* native() const noexcept { return reader_; }
  /// ReadCondition "any untaken sample" of this reader, to attach to a
  /// caller's own WaitSet (see Waiter).
  eprosima::fastdds::dds::ReadCondition* read_condition() const noexcept { return read_condition_; }

  struct Listener;  // defined in endpoint.cpp
  struct Waiting;   // defined in endpoint.cpp

 private:
  std::shared_ptr<ParticipantCore> participant_;
  std::string topic_name_;
  std::string type_name_;
  QosConfig qos_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastdds::dds::ReadCondition* read_condition_ = nullptr;
  std::unique_ptr<Waiting> waiting_;
  std::atomic<std::uint64_t> taken_{0};
};

}  // namespace detail
}  // namespace hil::transport
