#pragma once
/// @file types.h
/// What the recorder, the exporters and the replayer know about each rig type
/// (hil_idl::*), by registered type name and at run time: its IDL text, how to
/// decode its CDR bytes and walk its fields, how to subscribe to it for
/// recording and how to publish it again.
///
/// A session stores every sample as the CDR bytes (with the 4-byte
/// encapsulation header) that the type's fastddsgen PubSubType produces, so
/// any CDR reader with the IDL (the `type_idl` of the session's topics table,
/// an MCAP `omgidl` schema) decodes it without this code.
///
/// Field names are the IDL member names, nested with '.', fixed arrays
/// indexed: "stamp.frame_seq", "raw[3]", "f_d_n".

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/transport/counters.h"
#include "hil/transport/qos.h"

namespace hil::transport {
class Participant;
namespace detail {
class ReaderCore;
class WriterCore;
}  // namespace detail
}  // namespace hil::transport

namespace hil::recording {

/// Receives the fields of one decoded sample in declaration order.
class FieldSink {
 public:
  virtual ~FieldSink() = default;
  virtual void begin_struct(std::string_view name) = 0;
  virtual void end_struct() = 0;
  /// A fixed array (`fixed`, e.g. double raw[8]) or a bounded sequence;
  /// its elements are then visited with an empty name.
  virtual void begin_array(std::string_view name, std::size_t size, bool fixed) = 0;
  virtual void end_array() = 0;
  virtual void f64(std::string_view name, double v) = 0;
  virtual void i64(std::string_view name, std::int64_t v) = 0;
  virtual void u64(std::string_view name, std::uint64_t v) = 0;
  virtual void boolean(std::string_view name, bool v) = 0;
  virtual void text(std::string_view name, std::string_view v) = 0;
  /// An enum: its numeric value (as CDR carries it) and its IDL label.
  virtual void enumeration(std::string_view name, std::int64_t value, std::string_view label) {
    (void)label;
    i64(name, value);
  }
};

/// One flattened field value.
struct Field {
  enum class Kind : std::uint8_t { f64, i64, u64, boolean, text };
  std::string name;
  Kind kind = Kind::f64;
  double f = 0.0;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  bool b = false;
  std::string s;  ///< text; a sequence as JSON text

  bool numeric() const noexcept { return kind != Kind::text; }
  /// The value as a double (booleans 0/1; text: NaN).
  double as_double() const noexcept;
  /// CSV text: doubles with 17 significant digits (round-trip exact),
  /// integers exact, booleans 0/1, text quoted when it needs to be.
  std::string csv() const;
};

/// Runtime descriptor of one rig type. Obtain with find_type().
struct TypeOps {
  std::string_view type_name;  ///< registered DDS name, "hil_idl::PlantState"

  /// IDL of the type's file as written / self-contained (every include first).
  std::string_view idl() const noexcept;
  std::string_view resolved_idl() const noexcept;

  /// Decodes `cdr` and walks its fields. @return false if the bytes do not decode
  bool (*walk)(std::span<const std::uint8_t> cdr, FieldSink& sink);
  /// The stamp's frame_seq of an encoded sample (nullopt if it does not decode).
  std::optional<std::uint64_t> (*frame_seq)(std::span<const std::uint8_t> cdr);
  /// Largest serialized size [bytes] (the PubSubType's m_typeSize).
  std::size_t max_size;
};

/// Every type known here (the rig's topic types and hil_idl::FrameStamp).
std::span<const TypeOps* const> known_types() noexcept;
/// The type `name` ("hil_idl::PlantState" or "PlantState"), or nullptr.
const TypeOps* find_type(std::string_view name) noexcept;

/// Flattened fields of an encoded sample: nested names with '.', fixed arrays
/// as name[i], a sequence as one text field holding its JSON.
/// @return false if the bytes do not decode (`out` is then unspecified)
bool flatten(const TypeOps& type, std::span<const std::uint8_t> cdr, std::vector<Field>& out);

/// How to_json() renders what JSON cannot carry exactly.
struct JsonStyle {
  /// 64-bit integers as decimal strings (JavaScript numbers lose them beyond 2^53).
  bool int64_as_string = false;
  /// NaN / Infinity / -Infinity as those strings (JSON has no such numbers).
  bool non_finite_as_string = true;
};
/// The sample as nested JSON (structs as objects, arrays and sequences as arrays).
/// @return nullopt if the bytes do not decode
std::optional<nlohmann::json> to_json(const TypeOps& type, std::span<const std::uint8_t> cdr,
                                      const JsonStyle& style = {});

/// Receives samples taken by a RecordingReader, on the DDS listener thread:
/// must only hand them over (no blocking, no logging).
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  /// `cdr` is valid only during the call.
  virtual void on_sample(std::uint16_t topic_index, const transport::SampleMeta& meta,
                         std::optional<std::uint64_t> frame_seq, std::span<const std::uint8_t> cdr) noexcept = 0;
};

/// A callback-mode reader of one topic that serialises every sample back to
/// CDR (the type's PubSubType, padding zeroed so equal samples give equal
/// bytes) and hands it to a SampleSink.
class RecordingReader {
 public:
  virtual ~RecordingReader() = default;
  virtual transport::ReaderCounters counters() const noexcept = 0;
  virtual std::int32_t matched_writers() const noexcept = 0;
  virtual bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const = 0;
  virtual const std::string& topic_name() const noexcept = 0;
};

/// A writer of one topic that publishes encoded samples (decoded into the
/// type, written with write_w_timestamp).
class ReplayWriter {
 public:
  virtual ~ReplayWriter() = default;
  /// Real-time path: decodes into a preallocated sample and writes it with
  /// `source_timestamp_ns` (>= 0). @return false if it does not decode or DDS refused
  virtual bool write(std::span<const std::uint8_t> cdr, std::int64_t source_timestamp_ns) noexcept = 0;
  virtual std::int32_t matched_readers() const noexcept = 0;
  virtual bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const = 0;
  virtual transport::WriterCounters counters() const noexcept = 0;
  virtual const std::string& topic_name() const noexcept = 0;
  /// Waits until every reader acknowledged what was written (reliable). @return false on timeout
  virtual bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) = 0;
};

/// @throws std::invalid_argument for a type without an implementation here
/// @throws std::runtime_error / hil::ConfigError as hil::transport does
std::unique_ptr<RecordingReader> make_recording_reader(const TypeOps& type, transport::Participant& participant,
                                                       const std::string& topic, const transport::QosConfig& qos,
                                                       SampleSink& sink, std::uint16_t topic_index);
std::unique_ptr<ReplayWriter> make_replay_writer(const TypeOps& type, transport::Participant& participant,
                                                 const std::string& topic, const transport::QosConfig& qos);

/// QosConfig <-> JSON (the `qos` column of the topics table):
/// {"reliability":"reliable","history":"keep_last","depth":8,"durability":"volatile",
///  "deadline_s":null,"liveliness":"automatic","lease_duration_s":2.0,"data_sharing":null}
nlohmann::json qos_to_json(const transport::QosConfig& qos);
/// @throws std::invalid_argument naming the bad key
transport::QosConfig qos_from_json(const nlohmann::json& j);

}  // namespace hil::recording
