#pragma once
/// @file mcap.h
/// An MCAP (https://mcap.dev/spec, major version 0) writer and the export of
/// a session to it, so Foxglove and PlotJuggler open a recording unchanged.
///
/// File layout written:
///
///     Magic Header
///     Schema* Channel* Metadata("hil.session")                 data section, outside chunks
///     ( Chunk(compression "", records: Message*) MessageIndex* )*
///     DataEnd(data_section_crc)
///     Schema* Channel* Statistics ChunkIndex* MetadataIndex    summary section
///     SummaryOffset*                                           one per group above
///     Footer(summary_start, summary_offset_start, summary_crc) Magic
///
/// Schemas: encoding `omgidl`, name = the type name ("hil_idl::PlantState"),
/// data = the self-contained IDL text. Channels: message encoding `cdr`,
/// metadata {type_name, qos (JSON)}. Messages: log_time = reception time,
/// publish_time = source time [ns], sequence = the RTPS sequence number (mod 2^32),
/// data = the CDR bytes with their encapsulation header.
/// CRC-32 (IEEE, as zlib): every chunk's uncompressed records, the data
/// section, the summary section (through the Footer's summary_offset_start).

#include <cstdint>
#include <fstream>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hil/recording/session.h"
#include "hil/recording/undecodable.h"

namespace hil::recording {

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32): `crc` = the running value
/// (start with 0), returns the updated one.
std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept;

class McapWriter {
 public:
  struct Options {
    std::string profile;                ///< Header profile ("" : none)
    std::string library = "hil";        ///< Header library
    std::size_t chunk_size = 1u << 20;  ///< close a chunk once its records reach this many bytes
  };

  /// @throws std::runtime_error naming the path if it cannot be created
  McapWriter(const std::string& path, const Options& options);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Before the first message. @return the id
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);

  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, std::span<const std::uint8_t> data);

  /// Last chunk, summary, footer; flushes and closes. @throws std::runtime_error on a write error
  void close();

  std::uint64_t message_count() const noexcept { return message_count_; }
  std::uint32_t chunk_count() const noexcept { return chunk_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, chunk_start, chunk_length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };

  void write_data(const std::vector<std::uint8_t>& record);
  void flush_chunk();
  void check();

  std::string path_;
  Options options_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
  std::uint32_t chunk_count_ = 0;
  std::uint32_t metadata_count_ = 0;
  // open chunk
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool closed_ = false;
};

struct McapExportOptions {
  std::vector<std::string> topics;  ///< empty: every topic
  std::size_t chunk_size = 1u << 20;
};

struct McapExportResult {
  std::uint64_t messages = 0;
  /// Messages of a known type whose bytes do not decode as it: left out (an
  /// MCAP reader would fail on them), named by the caller's warning.
  UndecodableLog undecodable;
  std::uint32_t chunks = 0;
  std::uint32_t channels = 0;
};

/// @throws UnknownTopicError, SessionError, std::runtime_error (output)
McapExportResult export_mcap(const SessionReader& session, const std::string& path,
                             const McapExportOptions& options = {});

}  // namespace hil::recording
