#include "hil/recording/session.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/recording/types.h"
#include "hil/rig/topics.h"
#include "sqlite.h"

namespace hil::recording {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE topics(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  type_name TEXT NOT NULL,
  type_idl TEXT NOT NULL,
  serialization_format TEXT NOT NULL,
  qos TEXT NOT NULL);
CREATE TABLE writers(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  guid TEXT NOT NULL,
  first_sequence INTEGER NOT NULL,
  UNIQUE(topic_id, guid));
CREATE TABLE messages(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  writer_id INTEGER NOT NULL REFERENCES writers(id),
  source_ns INTEGER NOT NULL,
  reception_ns INTEGER NOT NULL,
  sequence INTEGER NOT NULL,
  frame_seq INTEGER,
  data BLOB NOT NULL);
CREATE TABLE losses(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  kind TEXT NOT NULL,
  writer_id INTEGER,
  first_sequence INTEGER,
  count INTEGER NOT NULL,
  detected_ns INTEGER NOT NULL);
CREATE TABLE topic_stats(
  topic_id INTEGER PRIMARY KEY REFERENCES topics(id),
  received INTEGER NOT NULL,
  recorded INTEGER NOT NULL,
  sequence_gap_samples INTEGER NOT NULL,
  dds_samples_lost INTEGER NOT NULL,
  queue_dropped INTEGER NOT NULL,
  paused_dropped INTEGER NOT NULL,
  matched_writers INTEGER NOT NULL,
  updated_ns INTEGER NOT NULL);
CREATE TABLE events(
  id INTEGER PRIMARY KEY,
  time_ns INTEGER NOT NULL,
  kind TEXT NOT NULL,
  detail TEXT NOT NULL);
)sql";

constexpr std::array<const char*, 7> kTables{"metadata", "topics", "writers", "messages",
                                             "losses",   "topic_stats", "events"};

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

/// What the file header says about the write-ahead log.
struct FileFacts {
  bool wal_mode = false;    ///< the header's read/write versions are 2: written in WAL mode
  bool wal_beside = false;  ///< a non-empty <path>-wal exists
  /// Why the content may be incomplete, for messages ("" when nothing is known).
  std::string missing_log_hint(const std::string& path) const {
    if (!wal_mode || wal_beside) return "";
    return "; it was written in WAL mode and its write-ahead log " + path +
           "-wal is not beside it (copy the -wal file with the session, or open it where it was recorded)";
  }
};

/// Checks the SQLite file header: clear messages for what is not a session.
FileFacts check_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw SessionError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw SessionError(path + ": is a directory, not a session file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw SessionError(path + ": cannot read: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SessionError(path + ": cannot open for reading");
  std::array<unsigned char, 100> h{};
  in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  const auto got = static_cast<std::size_t>(in.gcount());
  if (size == 0) throw SessionError(path + ": empty file (0 bytes): not a session file (truncated?)");
  static constexpr char kMagic[] = "SQLite format 3";  // + NUL: 16 bytes
  if (got < 16 || std::memcmp(h.data(), kMagic, 16) != 0) {
    throw SessionError(path + ": not a session file (not an SQLite database: bad header)");
  }
  if (got < 100) {
    throw SessionError(path + ": truncated session file (" + std::to_string(size) +
                       " bytes, shorter than the 100-byte SQLite header)");
  }
  std::uint32_t page_size = (std::uint32_t{h[16]} << 8) | h[17];
  if (page_size == 1) page_size = 65536;
  const std::uint32_t change_counter = be32(&h[24]);
  const std::uint32_t pages = be32(&h[28]);
  const std::uint32_t valid_for = be32(&h[92]);
  if (page_size < 512 || (page_size & (page_size - 1)) != 0) {
    throw SessionError(path + ": corrupt session file (SQLite header: page size " + std::to_string(page_size) + ")");
  }
  FileFacts facts;
  facts.wal_mode = h[18] == 2 && h[19] == 2;
  facts.wal_beside = fs::exists(path + "-wal", ec) && fs::file_size(path + "-wal", ec) > 0 && !ec;
  // With a write-ahead log beside it the main file's header is not the last
  // word: a checkpoint cut short (a full disk, a killed recorder) leaves the
  // header ahead of the pages, which SQLite still reads from the log.
  if (pages != 0 && change_counter == valid_for && !facts.wal_beside) {
    const std::uint64_t expected = std::uint64_t{pages} * page_size;
    if (size < expected) {
      throw SessionError(path + ": truncated session file (" + std::to_string(size) + " bytes; its header says " +
                         std::to_string(expected) + ")" + facts.missing_log_hint(path));
    }
  }
  return facts;
}

std::string rc_text(int rc) { return sqlite3_errstr(rc); }

}  // namespace

bool SessionError::disk_full() const noexcept { return (code_ & 0xff) == SQLITE_FULL; }

std::string guid_hex(const std::array<std::uint8_t, 16>& guid) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s(32, '0');
  for (std::size_t i = 0; i < 16; ++i) {
    s[2 * i] = kHex[guid[i] >> 4];
    s[2 * i + 1] = kHex[guid[i] & 15];
  }
  return s;
}

double TopicSummary::rate_hz() const noexcept {
  if (count < 2 || last_ns <= first_ns) return 0.0;
  return static_cast<double>(count - 1) / (static_cast<double>(last_ns - first_ns) * 1e-9);
}

// ---- writer --------------------------------------------------------------------

struct SessionWriter::Impl {
  std::string path;
  sql::Db db;
  sql::Stmt insert_message;
  sql::Stmt insert_loss;
  sql::Stmt insert_event;
  sql::Stmt put_stats;
  sql::Stmt put_metadata;
  bool closed = false;
};

SessionWriter::SessionWriter(const std::string& path, const Options& options) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  std::error_code ec;
  const fs::path p(path);
  if (path.empty()) throw SessionError("session file: empty path");
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) {
    throw SessionError(path + ": cannot create the session file: directory " + parent.string() + " does not exist");
  }
  if (fs::exists(p, ec)) {
    if (!options.overwrite) {
      throw SessionError(path + ": exists; not overwritten (choose another file or pass --overwrite)");
    }
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix, ec);
  }
  try {
    impl_->db = sql::Db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
    auto& db = impl_->db;
    db.exec("PRAGMA page_size = 4096");
    db.exec("PRAGMA application_id = " + std::to_string(kSessionApplicationId));
    db.exec("PRAGMA user_version = " + std::to_string(kSessionFormatVersion));
    const std::string mode = db.scalar_text("PRAGMA journal_mode = WAL");
    if (mode != "wal") throw SessionError(path + ": cannot use write-ahead logging (journal mode " + mode + ")");
    db.exec(options.synchronous_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
    db.exec("PRAGMA wal_autocheckpoint = 4096");
    if (options.max_bytes > 0) {
      const std::uint64_t pages = std::max<std::uint64_t>(options.max_bytes / 4096, 16);
      db.exec("PRAGMA max_page_count = " + std::to_string(pages));
    }
    db.exec(std::string("BEGIN;") + kSchema + "COMMIT;");
    impl_->insert_message = db.prepare(
        "INSERT INTO messages(topic_id, writer_id, source_ns, reception_ns, sequence, frame_seq, data) "
        "VALUES(?,?,?,?,?,?,?)");
    impl_->insert_loss = db.prepare(
        "INSERT INTO losses(topic_id, kind, writer_id, first_sequence, count, detected_ns) VALUES(?,?,?,?,?,?)");
    impl_->insert_event = db.prepare("INSERT INTO events(time_ns, kind, detail) VALUES(?,?,?)");
    impl_->put_stats = db.prepare(
        "INSERT OR REPLACE INTO topic_stats(topic_id, received, recorded, sequence_gap_samples, dds_samples_lost, "
        "queue_dropped, paused_dropped, matched_writers, updated_ns) VALUES(?,?,?,?,?,?,?,?,?)");
    impl_->put_metadata = db.prepare("INSERT OR REPLACE INTO metadata(key, value) VALUES(?,?)");
  } catch (const SessionError& e) {
    impl_->db.close();
    throw SessionError(std::string("cannot create the session file: ") + e.what(), e.code());
  }
  set_metadata("format", "hil-session");
  set_metadata("format_version", std::to_string(kSessionFormatVersion));
}

SessionWriter::~SessionWriter() { close(); }

const std::string& SessionWriter::path() const noexcept { return impl_->path; }

void SessionWriter::set_metadata(const std::string& key, const std::string& value) {
  impl_->put_metadata.bind(1, key).bind(2, value).run();
}

std::int64_t SessionWriter::add_topic(const std::string& name, const std::string& type_name,
                                      const std::string& type_idl, const nlohmann::json& qos) {
  auto s = impl_->db.prepare(
      "INSERT INTO topics(name, type_name, type_idl, serialization_format, qos) VALUES(?,?,?,?,?)");
  s.bind(1, name).bind(2, type_name).bind(3, type_idl).bind(4, "cdr").bind(5, qos.dump()).run();
  return sqlite3_last_insert_rowid(impl_->db.native());
}

std::int64_t SessionWriter::add_writer(std::int64_t topic_id, const std::string& guid, std::uint64_t first_sequence) {
  auto s = impl_->db.prepare("INSERT INTO writers(topic_id, guid, first_sequence) VALUES(?,?,?)");
  s.bind(1, topic_id).bind(2, guid).bind(3, first_sequence).run();
  return sqlite3_last_insert_rowid(impl_->db.native());
}

void SessionWriter::begin() {
  if (in_tx_) return;
  impl_->db.exec("BEGIN");
  in_tx_ = true;
}

void SessionWriter::add_message(std::int64_t topic_id, std::int64_t writer_id, std::int64_t source_ns,
                                std::int64_t reception_ns, std::uint64_t sequence,
                                std::optional<std::uint64_t> frame_seq, std::span<const std::uint8_t> data) {
  auto& s = impl_->insert_message;
  s.bind(1, topic_id).bind(2, writer_id).bind(3, source_ns).bind(4, reception_ns).bind(5, sequence);
  s.bind(6, frame_seq);
  s.bind_blob_static(7, data);
  s.run();
}

void SessionWriter::add_loss(std::int64_t topic_id, std::string_view kind, std::optional<std::int64_t> writer_id,
                             std::optional<std::uint64_t> first_sequence, std::uint64_t count,
                             std::int64_t detected_ns) {
  auto& s = impl_->insert_loss;
  s.bind(1, topic_id).bind(2, kind).bind(3, writer_id).bind(4, first_sequence).bind(5, count).bind(6, detected_ns);
  s.run();
}

void SessionWriter::add_event(std::int64_t time_ns, std::string_view kind, std::string_view detail) {
  impl_->insert_event.bind(1, time_ns).bind(2, kind).bind(3, detail).run();
}

void SessionWriter::put_stats(const StatsRow& r, std::int64_t now_ns) {
  auto& s = impl_->put_stats;
  s.bind(1, r.topic_id).bind(2, r.received).bind(3, r.recorded).bind(4, r.sequence_gap_samples);
  s.bind(5, r.dds_samples_lost).bind(6, r.queue_dropped).bind(7, r.paused_dropped).bind(8, r.matched_writers);
  s.bind(9, now_ns).run();
}

void SessionWriter::commit() {
  if (!in_tx_) return;
  impl_->db.exec("COMMIT");
  in_tx_ = false;
}

void SessionWriter::rollback() noexcept {
  if (!in_tx_) return;
  in_tx_ = false;
  if (impl_->db.native() != nullptr && sqlite3_get_autocommit(impl_->db.native()) == 0) {
    sqlite3_exec(impl_->db.native(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

void SessionWriter::finalize() {
  commit();
  auto& db = impl_->db;
  db.exec("CREATE INDEX IF NOT EXISTS messages_by_time ON messages(reception_ns)");
  db.exec("CREATE INDEX IF NOT EXISTS messages_by_topic ON messages(topic_id, reception_ns)");
  set_metadata("finalized", "1");
  db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  db.scalar_text("PRAGMA journal_mode = DELETE");
  close();
}

void SessionWriter::close() noexcept {
  if (impl_->closed) return;
  rollback();
  impl_->insert_message = sql::Stmt();
  impl_->insert_loss = sql::Stmt();
  impl_->insert_event = sql::Stmt();
  impl_->put_stats = sql::Stmt();
  impl_->put_metadata = sql::Stmt();
  impl_->db.close();
  impl_->closed = true;
}

// ---- reader --------------------------------------------------------------------

struct SessionReader::Impl {
  std::string path;
  sql::Db db;
  std::map<std::string, std::string> metadata;
  std::vector<TopicRecord> topics;

  /// Runs `f`, turning SQLite errors into a message that says the file is damaged.
  template <class F>
  auto guarded(const char* what, F&& f) const {
    try {
      return f();
    } catch (const SessionError& e) {
      const int primary = e.code() & 0xff;
      if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB || primary == SQLITE_IOERR) {
        throw SessionError(path + ": corrupt or truncated session file (" + rc_text(e.code()) + " while " + what +
                               ")",
                           e.code());
      }
      throw;
    }
  }
};

SessionReader::SessionReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const FileFacts facts = check_file(path);
  impl_->db = sql::Db(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
  auto& db = impl_->db;
  impl_->guarded("reading the schema", [&] {
    const std::int64_t app = db.scalar_i64("PRAGMA application_id");
    const std::int64_t version = db.scalar_i64("PRAGMA user_version");
    std::vector<std::string> missing;
    for (const char* t : kTables) {
      auto s = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
      s.bind(1, t);
      if (!s.step() || s.i64(0) == 0) missing.emplace_back(t);
    }
    if (app != kSessionApplicationId || !missing.empty()) {
      std::string m;
      for (const auto& t : missing) m += (m.empty() ? "" : ", ") + t;
      throw SessionError(path + ": not a session file (an SQLite database" +
                         (missing.empty() ? std::string(" with another application id")
                                          : " without the table(s) " + m) +
                         ")" + facts.missing_log_hint(path));
    }
    if (version > kSessionFormatVersion) {
      throw SessionError(path + ": session format " + std::to_string(version) + " is newer than this build reads (" +
                         std::to_string(kSessionFormatVersion) + ")");
    }
    if (version < kSessionFormatVersion) {
      throw SessionError(path + ": session format " + std::to_string(version) + " is older than this build reads (" +
                         std::to_string(kSessionFormatVersion) +
                         ": hil/plant_truth and hil/health gained fields since); record the run again");
    }
    return 0;
  });
  impl_->guarded("reading the metadata", [&] {
    auto s = db.prepare("SELECT key, value FROM metadata");
    while (s.step()) impl_->metadata[s.text(0)] = s.text(1);
    auto t = db.prepare("SELECT id, name, type_name, type_idl, serialization_format, qos FROM topics ORDER BY id");
    while (t.step()) {
      TopicRecord r;
      r.id = t.i64(0);
      r.name = t.text(1);
      r.type_name = t.text(2);
      r.type_idl = t.text(3);
      r.serialization_format = t.text(4);
      r.qos_json = t.text(5);
      r.type = find_type(r.type_name);
      impl_->topics.push_back(std::move(r));
    }
    return 0;
  });
}

SessionReader::~SessionReader() = default;

const std::string& SessionReader::path() const noexcept { return impl_->path; }
const std::map<std::string, std::string>& SessionReader::metadata() const noexcept { return impl_->metadata; }

std::optional<std::string> SessionReader::metadata(const std::string& key) const {
  const auto it = impl_->metadata.find(key);
  if (it == impl_->metadata.end()) return std::nullopt;
  return it->second;
}

bool SessionReader::finalized() const { return metadata("finalized").value_or("") == "1"; }

const std::vector<TopicRecord>& SessionReader::topics() const noexcept { return impl_->topics; }

const TopicRecord* SessionReader::find_topic(std::string_view name) const noexcept {
  for (const auto& t : impl_->topics) {
    if (t.name == name) return &t;
  }
  if (const auto key = rig::topic_from_key(name)) {
    const auto full = rig::topic_name(*key);
    for (const auto& t : impl_->topics) {
      if (t.name == full) return &t;
    }
  }
  return nullptr;
}

const TopicRecord* SessionReader::find_topic(std::int64_t id) const noexcept {
  for (const auto& t : impl_->topics) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

const TopicRecord& SessionReader::topic(std::string_view name) const {
  if (const auto* t = find_topic(name)) return *t;
  std::string known;
  for (const auto& t : impl_->topics) known += (known.empty() ? "" : ", ") + t.name;
  throw UnknownTopicError(impl_->path + ": no topic '" + std::string(name) + "' in this session (it has: " +
                          (known.empty() ? std::string("none") : known) + ")");
}

namespace {
std::string range_sql(const SessionReader::Range& r) {
  std::string where;
  if (!r.topic_ids.empty()) {
    where += " topic_id IN (";
    for (std::size_t i = 0; i < r.topic_ids.size(); ++i) where += (i ? "," : "") + std::to_string(r.topic_ids[i]);
    where += ")";
  }
  if (r.from_ns) where += std::string(where.empty() ? "" : " AND") + " reception_ns >= " + std::to_string(*r.from_ns);
  if (r.to_ns) where += std::string(where.empty() ? "" : " AND") + " reception_ns <= " + std::to_string(*r.to_ns);
  return where.empty() ? std::string() : " WHERE" + where;
}
}  // namespace

void SessionReader::for_each_message(const Range& range, const std::function<bool(const MessageRecord&)>& f) const {
  impl_->guarded("reading messages", [&] {
    auto s = impl_->db.prepare(
        "SELECT id, topic_id, writer_id, source_ns, reception_ns, sequence, frame_seq, data FROM messages" +
        range_sql(range) + " ORDER BY reception_ns, id");
    MessageRecord m;
    while (s.step()) {
      m.id = s.i64(0);
      m.topic_id = s.i64(1);
      m.writer_id = s.i64(2);
      m.source_ns = s.i64(3);
      m.reception_ns = s.i64(4);
      m.sequence = static_cast<std::uint64_t>(s.i64(5));
      m.frame_seq = s.is_null(6) ? std::nullopt : std::optional<std::uint64_t>(static_cast<std::uint64_t>(s.i64(6)));
      m.data = s.blob(7);
      if (!f(m)) break;
    }
    return 0;
  });
}

std::uint64_t SessionReader::message_count(const Range& range) const {
  return impl_->guarded("counting messages", [&] {
    return static_cast<std::uint64_t>(impl_->db.scalar_i64("SELECT count(*) FROM messages" + range_sql(range)));
  });
}

std::vector<TopicSummary> SessionReader::summaries() const {
  return impl_->guarded("summarising topics", [&] {
    std::vector<TopicSummary> out;
    for (const auto& t : impl_->topics) {
      TopicSummary s;
      s.topic = &t;
      auto q = impl_->db.prepare(
          "SELECT count(*), coalesce(min(reception_ns), 0), coalesce(max(reception_ns), 0), "
          "count(DISTINCT writer_id) FROM messages WHERE topic_id = ?");
      q.bind(1, t.id);
      if (q.step()) {
        s.count = static_cast<std::uint64_t>(q.i64(0));
        s.first_ns = q.i64(1);
        s.last_ns = q.i64(2);
        s.writers = static_cast<std::uint64_t>(q.i64(3));
      }
      auto l = impl_->db.prepare("SELECT kind, coalesce(sum(count), 0) FROM losses WHERE topic_id = ? GROUP BY kind");
      l.bind(1, t.id);
      while (l.step()) {
        const std::string kind = l.text(0);
        const auto n = static_cast<std::uint64_t>(l.i64(1));
        if (kind == "sequence_gap") s.sequence_gap_samples = n;
        if (kind == "sample_lost") s.dds_samples_lost = n;
        if (kind == "queue_overflow") s.queue_dropped = n;
      }
      auto st = impl_->db.prepare("SELECT received, paused_dropped FROM topic_stats WHERE topic_id = ?");
      st.bind(1, t.id);
      if (st.step()) {
        s.received = static_cast<std::uint64_t>(st.i64(0));
        s.paused_dropped = static_cast<std::uint64_t>(st.i64(1));
      }
      out.push_back(s);
    }
    return out;
  });
}

std::vector<LossRecord> SessionReader::losses() const {
  return impl_->guarded("reading losses", [&] {
    std::vector<LossRecord> out;
    auto s = impl_->db.prepare(
        "SELECT topic_id, kind, writer_id, first_sequence, count, detected_ns FROM losses ORDER BY id");
    while (s.step()) {
      LossRecord r;
      r.topic_id = s.i64(0);
      r.kind = s.text(1);
      if (!s.is_null(2)) r.writer_id = s.i64(2);
      if (!s.is_null(3)) r.first_sequence = static_cast<std::uint64_t>(s.i64(3));
      r.count = static_cast<std::uint64_t>(s.i64(4));
      r.detected_ns = s.i64(5);
      out.push_back(r);
    }
    return out;
  });
}

std::vector<EventRecord> SessionReader::events() const {
  return impl_->guarded("reading events", [&] {
    std::vector<EventRecord> out;
    auto s = impl_->db.prepare("SELECT time_ns, kind, detail FROM events ORDER BY id");
    while (s.step()) out.push_back({s.i64(0), s.text(1), s.text(2)});
    return out;
  });
}

std::pair<std::int64_t, std::int64_t> SessionReader::time_range() const {
  return impl_->guarded("reading the time range", [&] {
    auto s = impl_->db.prepare("SELECT coalesce(min(reception_ns), 0), coalesce(max(reception_ns), 0) FROM messages");
    s.step();
    return std::pair<std::int64_t, std::int64_t>{s.i64(0), s.i64(1)};
  });
}

std::string SessionReader::integrity_check() const {
  try {
    auto s = impl_->db.prepare("PRAGMA quick_check");
    std::string out;
    while (s.step()) out += (out.empty() ? "" : "; ") + s.text(0);
    return out;
  } catch (const SessionError& e) {
    return e.what();
  }
}

}  // namespace hil::recording
