#pragma once
/// @file counters.h
/// Snapshots of what the listeners of one writer / reader counted. Taking a
/// snapshot is a handful of relaxed atomic loads: real-time safe.

#include <array>
#include <cstdint>

namespace hil::transport {

struct WriterCounters {
  std::uint64_t samples_written = 0;           ///< successful write() calls
  std::uint64_t write_failures = 0;            ///< write() calls DDS refused
  std::uint64_t offered_deadline_missed = 0;   ///< deadline periods without a write (total)
  std::uint64_t liveliness_lost = 0;           ///< times this writer failed to assert liveliness within its lease
  std::uint64_t offered_incompatible_qos = 0;  ///< readers found with incompatible QoS (total)
  std::uint32_t last_incompatible_policy = 0;  ///< QosPolicyId_t of the last incompatibility (0: none)
  std::uint64_t publication_matched = 0;       ///< reader matches ever (total_count)
  std::int32_t matched_readers = 0;            ///< readers matched now
};

struct ReaderCounters {
  std::uint64_t samples_taken = 0;               ///< valid samples handed to the owner
  std::uint64_t requested_deadline_missed = 0;   ///< deadline periods without a sample (total)
  std::uint64_t liveliness_changed = 0;          ///< liveliness-changed events (a writer became alive or not alive)
  std::int32_t alive_writers = 0;                ///< matched writers alive now
  std::int32_t not_alive_writers = 0;            ///< matched writers whose liveliness is lost now
  std::uint64_t samples_lost = 0;                ///< samples never received (total)
  std::uint64_t samples_rejected = 0;            ///< samples rejected for resource limits (total)
  std::uint64_t requested_incompatible_qos = 0;  ///< writers found with incompatible QoS (total)
  std::uint32_t last_incompatible_policy = 0;    ///< QosPolicyId_t of the last incompatibility (0: none)
  std::uint64_t subscription_matched = 0;        ///< writer matches ever (total_count)
  std::int32_t matched_writers = 0;              ///< writers matched now
};

/// Metadata of one taken sample (from DDS SampleInfo).
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;     ///< writer's timestamp (write_w_timestamp's, else its clock at write)
  std::int64_t reception_timestamp_ns = 0;  ///< reader's clock at reception
  std::uint64_t sequence_number = 0;        ///< RTPS sequence number of the sample in its writer (1, 2, ...)
  std::array<std::uint8_t, 16> writer_guid{};  ///< GUID of the writer (prefix + entity id)
};

}  // namespace hil::transport
