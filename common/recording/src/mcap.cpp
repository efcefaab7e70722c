#include "hil/recording/mcap.h"

#include <array>
#include <stdexcept>

#include "hil/recording/types.h"

#ifndef HIL_VERSION
#define HIL_VERSION "unknown"
#endif

namespace hil::recording {

namespace {

constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

/// Little-endian record builder.
class Buf {
 public:
  explicit Buf(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void str_map(const std::map<std::string, std::string>& m) {
    std::uint32_t n = 0;
    for (const auto& [k, v] : m) n += static_cast<std::uint32_t>(8 + k.size() + v.size());
    u32(n);
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
  }
  std::size_t size() const { return out_.size(); }
  /// Opcode + 8-byte length placeholder; returns the length's position.
  std::size_t begin(std::uint8_t op) {
    u8(op);
    const std::size_t at = out_.size();
    u64(0);
    return at;
  }
  void end(std::size_t at) {
    const std::uint64_t len = out_.size() - at - 8;
    for (int i = 0; i < 8; ++i) out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(len >> (8 * i));
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

}  // namespace

std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept {
  const auto& t = crc_table();
  std::uint32_t c = crc ^ 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) c = t[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

McapWriter::McapWriter(const std::string& path, const Options& options) : path_(path), options_(options) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot create the MCAP file");
  std::vector<std::uint8_t> rec(kMagic.begin(), kMagic.end());
  Buf b(rec);
  const auto at = b.begin(kHeader);
  b.str(options_.profile);
  b.str(options_.library);
  b.end(at);
  write_data(rec);
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (...) {
    }
  }
}

void McapWriter::check() {
  if (!out_) throw std::runtime_error(path_ + ": write error (disk full?)");
}

void McapWriter::write_data(const std::vector<std::uint8_t>& record) {
  out_.write(reinterpret_cast<const char*>(record.data()), static_cast<std::streamsize>(record.size()));
  check();
  data_crc_ = crc32(data_crc_, record);
  offset_ += record.size();
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 is "no schema"
  schemas_.push_back({id, name, encoding, std::string(data)});
  std::vector<std::uint8_t> rec;
  Buf b(rec);
  const auto at = b.begin(kSchema);
  b.u16(id);
  b.str(name);
  b.str(encoding);
  b.str(data);  // uint32 length-prefixed bytes
  b.end(at);
  write_data(rec);
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  std::vector<std::uint8_t> rec;
  Buf b(rec);
  const auto at = b.begin(kChannel);
  b.u16(id);
  b.u16(schema_id);
  b.str(topic);
  b.str(message_encoding);
  b.str_map(metadata);
  b.end(at);
  write_data(rec);
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  flush_chunk();
  std::vector<std::uint8_t> rec;
  Buf b(rec);
  const auto at = b.begin(kMetadata);
  b.str(name);
  b.str_map(metadata);
  b.end(at);
  metadata_indexes_.push_back({offset_, rec.size(), name});
  write_data(rec);
  ++metadata_count_;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                               std::uint64_t publish_time, std::span<const std::uint8_t> data) {
  if (chunk_.empty()) {
    chunk_start_time_ = log_time;
    chunk_end_time_ = log_time;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time);
  chunk_end_time_ = std::max(chunk_end_time_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  Buf b(chunk_);
  const auto at = b.begin(kMessage);
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time);
  b.u64(publish_time);
  b.bytes(data);
  b.end(at);
  if (message_count_ == 0) {
    first_time_ = log_time;
    last_time_ = log_time;
  }
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci{};
  ci.start_time = chunk_start_time_;
  ci.end_time = chunk_end_time_;
  ci.chunk_start = offset_;
  ci.size = chunk_.size();
  std::vector<std::uint8_t> rec;
  rec.reserve(chunk_.size() + 64);
  Buf b(rec);
  const auto at = b.begin(kChunk);
  b.u64(chunk_start_time_);
  b.u64(chunk_end_time_);
  b.u64(chunk_.size());              // uncompressed_size
  b.u32(crc32(0, chunk_));           // uncompressed_crc
  b.str("");                         // compression: none
  b.u64(chunk_.size());              // records: uint64 length-prefixed
  b.bytes(chunk_);
  b.end(at);
  ci.chunk_length = rec.size();
  write_data(rec);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::vector<std::uint8_t> mi;
    Buf m(mi);
    const auto mat = m.begin(kMessageIndex);
    m.u16(channel);
    m.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      m.u64(t);
      m.u64(off);
    }
    m.end(mat);
    ci.index_offsets[channel] = offset_;
    write_data(mi);
  }
  ci.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  ++chunk_count_;
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  if (closed_) return;
  flush_chunk();
  {
    std::vector<std::uint8_t> rec;
    Buf b(rec);
    const auto at = b.begin(kDataEnd);
    b.u32(data_crc_);  // CRC of everything before this record (magic included)
    b.end(at);
    out_.write(reinterpret_cast<const char*>(rec.data()), static_cast<std::streamsize>(rec.size()));
    check();
    offset_ += rec.size();
  }
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> summary;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, auto&& write_records) {
    const std::size_t before = summary.size();
    write_records();
    if (summary.size() > before) groups.push_back({op, summary_start + before, summary.size() - before});
  };
  Buf s(summary);
  group(kSchema, [&] {
    for (const auto& sc : schemas_) {
      const auto at = s.begin(kSchema);
      s.u16(sc.id);
      s.str(sc.name);
      s.str(sc.encoding);
      s.str(sc.data);
      s.end(at);
    }
  });
  group(kChannel, [&] {
    for (const auto& ch : channels_) {
      const auto at = s.begin(kChannel);
      s.u16(ch.id);
      s.u16(ch.schema_id);
      s.str(ch.topic);
      s.str(ch.encoding);
      s.str_map(ch.metadata);
      s.end(at);
    }
  });
  group(kStatistics, [&] {
    const auto at = s.begin(kStatistics);
    s.u64(message_count_);
    s.u16(static_cast<std::uint16_t>(schemas_.size()));
    s.u32(static_cast<std::uint32_t>(channels_.size()));
    s.u32(0);  // attachments
    s.u32(metadata_count_);
    s.u32(chunk_count_);
    s.u64(message_count_ > 0 ? first_time_ : 0);
    s.u64(message_count_ > 0 ? last_time_ : 0);
    s.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
    for (const auto& [id, n] : channel_counts_) {
      s.u16(id);
      s.u64(n);
    }
    s.end(at);
  });
  group(kChunkIndex, [&] {
    for (const auto& ci : chunk_indexes_) {
      const auto at = s.begin(kChunkIndex);
      s.u64(ci.start_time);
      s.u64(ci.end_time);
      s.u64(ci.chunk_start);
      s.u64(ci.chunk_length);
      s.u32(static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
      for (const auto& [ch, off] : ci.index_offsets) {
        s.u16(ch);
        s.u64(off);
      }
      s.u64(ci.index_length);
      s.str("");     // compression
      s.u64(ci.size);  // compressed size
      s.u64(ci.size);  // uncompressed size
      s.end(at);
    }
  });
  group(kMetadataIndex, [&] {
    for (const auto& mi : metadata_indexes_) {
      const auto at = s.begin(kMetadataIndex);
      s.u64(mi.offset);
      s.u64(mi.length);
      s.str(mi.name);
      s.end(at);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    const auto at = s.begin(kSummaryOffset);
    s.u8(g.op);
    s.u64(g.start);
    s.u64(g.length);
    s.end(at);
  }
  // Footer: the summary CRC covers the summary and summary offset sections and
  // the footer up to (and including) summary_offset_start.
  s.u8(kFooter);
  s.u64(20);  // content: two uint64 and the uint32 CRC
  s.u64(summary_start);
  s.u64(summary_offset_start);
  s.u32(crc32(0, summary));
  summary.insert(summary.end(), kMagic.begin(), kMagic.end());
  out_.write(reinterpret_cast<const char*>(summary.data()), static_cast<std::streamsize>(summary.size()));
  out_.flush();
  check();
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write error while closing");
  closed_ = true;
}

McapExportResult export_mcap(const SessionReader& session, const std::string& path,
                             const McapExportOptions& options) {
  std::vector<const TopicRecord*> topics;
  if (options.topics.empty()) {
    for (const auto& t : session.topics()) topics.push_back(&t);
  } else {
    for (const auto& name : options.topics) topics.push_back(&session.topic(name));
  }
  McapWriter::Options wo;
  wo.library = std::string("hil-bag ") + HIL_VERSION;
  wo.chunk_size = options.chunk_size;
  McapWriter w(path, wo);
  std::map<std::string, std::uint16_t> schema_ids;
  std::map<std::int64_t, std::uint16_t> channel_of;
  for (const auto* t : topics) {
    auto it = schema_ids.find(t->type_name);
    if (it == schema_ids.end()) {
      it = schema_ids.emplace(t->type_name, w.add_schema(t->type_name, "omgidl", t->type_idl)).first;
    }
    channel_of[t->id] = w.add_channel(it->second, t->name, t->serialization_format,
                                      {{"type_name", t->type_name}, {"qos", t->qos_json}});
  }
  w.add_metadata("hil.session", session.metadata());
  SessionReader::Range range;
  for (const auto* t : topics) range.topic_ids.push_back(t->id);
  McapExportResult r;
  std::vector<Field> fields;
  session.for_each_message(range, [&](const MessageRecord& m) {
    const TopicRecord* t = session.find_topic(m.topic_id);
    if (t->type != nullptr && !flatten(*t->type, m.data, fields)) {
      r.undecodable.add(t->name, m.id);
      return true;
    }
    w.write_message(channel_of.at(m.topic_id), static_cast<std::uint32_t>(m.sequence),
                    static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.reception_ns)),
                    static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.source_ns)), m.data);
    return true;
  });
  w.close();
  r.messages = w.message_count();
  r.chunks = w.chunk_count();
  r.channels = static_cast<std::uint32_t>(topics.size());
  return r;
}

}  // namespace hil::recording
