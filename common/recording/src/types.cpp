#include "hil/recording/types.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>


#include "hil/recording/cdr.h"
#include "hil/transport/idl_text.h"
#include "hil/transport/reader.h"
#include "hil/transport/types.h"
#include "hil/transport/writer.h"

namespace hil::recording {

namespace {

// ---- field walks, one per IDL struct (declaration order) -------------------

std::string_view label(hil_idl::ProcessState s) noexcept {
  static constexpr std::array<std::string_view, 6> kNames{"PROCESS_STARTING", "PROCESS_RUNNING",
                                                          "PROCESS_PAUSED",   "PROCESS_DEGRADED",
                                                          "PROCESS_SAFE_STATE", "PROCESS_STOPPED"};
  const auto i = static_cast<std::size_t>(s);
  return i < kNames.size() ? kNames[i] : std::string_view("?");
}

std::string_view label(hil_idl::RigCommandKind k) noexcept {
  static constexpr std::array<std::string_view, 7> kNames{"RIG_CMD_START",        "RIG_CMD_STOP",
                                                          "RIG_CMD_PAUSE",        "RIG_CMD_RESUME",
                                                          "RIG_CMD_RECORD_START", "RIG_CMD_RECORD_STOP",
                                                          "RIG_CMD_SHUTDOWN"};
  const auto i = static_cast<std::size_t>(k);
  return i < kNames.size() ? kNames[i] : std::string_view("?");
}

void walk_stamp(std::string_view name, const hil_idl::FrameStamp& s, FieldSink& f) {
  f.begin_struct(name);
  f.u64("frame_seq", s.frame_seq());
  f.i64("frame_stamp_ns", s.frame_stamp_ns());
  f.end_struct();
}

void walk_fields(const hil_idl::FrameStamp& s, FieldSink& f) {
  f.u64("frame_seq", s.frame_seq());
  f.i64("frame_stamp_ns", s.frame_stamp_ns());
}

void walk_fields(const hil_idl::SensorFrame& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.f64("t_s", s.t_s());
  f.begin_array("raw", s.raw().size(), true);
  for (double v : s.raw()) f.f64("", v);
  f.end_array();
}

void walk_fields(const hil_idl::PlantState& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.f64("t_s", s.t_s());
  f.f64("z_s_m", s.z_s_m());
  f.f64("dz_s_mps", s.dz_s_mps());
  f.f64("ddz_s_mps2", s.ddz_s_mps2());
  f.f64("z_u_m", s.z_u_m());
  f.f64("dz_u_mps", s.dz_u_mps());
  f.f64("ddz_u_mps2", s.ddz_u_mps2());
  f.f64("f_a_n", s.f_a_n());
  f.f64("x_sp_m", s.x_sp_m());
  f.boolean("valid", s.valid());
  f.u64("reject_mask", s.reject_mask());
}

void walk_fields(const hil_idl::PlantTruth& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.f64("t_s", s.t_s());
  f.f64("z_r_m", s.z_r_m());
  f.f64("dz_r_mps", s.dz_r_mps());
  f.f64("z_s_m", s.z_s_m());
  f.f64("dz_s_mps", s.dz_s_mps());
  f.f64("ddz_s_mps2", s.ddz_s_mps2());
  f.f64("z_u_m", s.z_u_m());
  f.f64("dz_u_mps", s.dz_u_mps());
  f.f64("ddz_u_mps2", s.ddz_u_mps2());
  f.f64("f_a_n", s.f_a_n());
  f.f64("x_sp_m", s.x_sp_m());
  f.f64("x_v_m", s.x_v_m());
  f.f64("i_sv_applied_m", s.i_sv_applied_m());
  f.f64("tyre_load_n", s.tyre_load_n());
  f.f64("bypass_opening", s.bypass_opening());
  f.u64("faults_active", s.faults_active());
}

void walk_fields(const hil_idl::RoadSample& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.f64("t_s", s.t_s());
  f.f64("z_r_m", s.z_r_m());
  f.f64("dz_r_mps", s.dz_r_mps());
}

void walk_fields(const hil_idl::ForceDemand& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.f64("f_d_n", s.f_d_n());
  f.f64("df_d_nps", s.df_d_nps());
  f.f64("ddf_d_nps2", s.ddf_d_nps2());
  f.f64("s", s.s());
  f.boolean("saturated", s.saturated());
}

void walk_fields(const hil_idl::ValveCommand& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.f64("i_sv_m", s.i_sv_m());
  f.f64("s_f_nps", s.s_f_nps());
  f.boolean("limited", s.limited());
  f.f64("bypass_cmd", s.bypass_cmd());
}

void walk_fields(const hil_idl::Gains& s, FieldSink& f) {
  f.u64("gains_seq", s.gains_seq());
  walk_stamp("stamp", s.stamp(), f);
  f.f64("lambda1", s.lambda1());
  f.f64("lambda2", s.lambda2());
  f.f64("lambda3", s.lambda3());
  f.f64("lambda4", s.lambda4());
  f.f64("lambda5", s.lambda5());
  f.f64("eps_force", s.eps_force());
  f.f64("phi_force", s.phi_force());
  f.f64("eps_valve", s.eps_valve());
  f.f64("phi_valve", s.phi_valve());
}

void walk_fields(const hil_idl::RigCommand& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.u64("command_seq", s.command_seq());
  f.enumeration("kind", static_cast<std::int64_t>(s.kind()), label(s.kind()));
  f.text("target", s.target().to_string());
  f.text("argument", s.argument().to_string());
}

void walk_fields(const hil_idl::RigStatus& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.text("process", s.process().to_string());
  f.enumeration("state", static_cast<std::int64_t>(s.state()), label(s.state()));
  f.u64("cycle_count", s.cycle_count());
  f.u64("last_command_seq", s.last_command_seq());
  f.u64("deadline_missed", s.deadline_missed());
  f.u64("samples_lost", s.samples_lost());
  f.u64("rejected_inputs", s.rejected_inputs());
  f.u64("held_cycles", s.held_cycles());
  f.text("detail", s.detail().to_string());
  f.u64("rig_id", s.rig_id());
  f.begin_array("sent_frames", s.sent_frames().size(), false);
  for (const auto n : s.sent_frames()) f.u64("", n);
  f.end_array();
  f.begin_array("received_frames", s.received_frames().size(), false);
  for (const auto n : s.received_frames()) f.u64("", n);
  f.end_array();
  f.u64("cpu_demotions", s.cpu_demotions());
}

void walk_counts(std::string_view name, const std::vector<hil_idl::TopicCount>& v, FieldSink& f) {
  f.begin_array(name, v.size(), false);
  for (const auto& c : v) {
    f.begin_struct("");
    f.text("topic", c.topic().to_string());
    f.u64("count", c.count());
    f.end_struct();
  }
  f.end_array();
}

void walk_fields(const hil_idl::Health& s, FieldSink& f) {
  walk_stamp("stamp", s.stamp(), f);
  f.text("process", s.process().to_string());
  f.enumeration("state", static_cast<std::int64_t>(s.state()), label(s.state()));
  f.u64("cycle_count", s.cycle_count());
  walk_counts("deadline_missed_offered", s.deadline_missed_offered(), f);
  walk_counts("deadline_missed_requested", s.deadline_missed_requested(), f);
  f.u64("liveliness_changes", s.liveliness_changes());
  f.u64("samples_lost", s.samples_lost());
  f.u64("rejected_inputs", s.rejected_inputs());
  f.i64("compute_p50_ns", s.compute_p50_ns());
  f.i64("compute_p99_ns", s.compute_p99_ns());
  f.i64("compute_max_ns", s.compute_max_ns());
  f.f64("cpu_percent", s.cpu_percent());
  f.u64("rss_bytes", s.rss_bytes());
  f.begin_array("rejected_by_reason", s.rejected_by_reason().size(), false);
  for (const auto c : s.rejected_by_reason()) f.u64("", c);
  f.end_array();
  f.u64("last_rejection", s.last_rejection());
  f.begin_array("detected_by_check", s.detected_by_check().size(), false);
  for (const auto c : s.detected_by_check()) f.u64("", c);
  f.end_array();
  f.u64("last_detection", s.last_detection());
}

std::uint64_t frame_of(const hil_idl::FrameStamp& s) { return s.frame_seq(); }
template <class T>
std::uint64_t frame_of(const T& s) {
  return s.stamp().frame_seq();
}

// ---- decoding --------------------------------------------------------------

template <class T>
bool walk_cdr(std::span<const std::uint8_t> cdr, FieldSink& sink) {
  thread_local typename transport::TopicTraits<T>::PubSubType type;
  T sample;
  if (!decode_cdr(type, cdr, sample)) return false;
  walk_fields(sample, sink);
  return true;
}

template <class T>
std::optional<std::uint64_t> frame_seq_cdr(std::span<const std::uint8_t> cdr) {
  thread_local typename transport::TopicTraits<T>::PubSubType type;
  T sample;
  if (!decode_cdr(type, cdr, sample)) return std::nullopt;
  return frame_of(sample);
}

template <class T>
std::size_t max_size_of() {
  typename transport::TopicTraits<T>::PubSubType type;
  return type.m_typeSize;
}

template <class T>
TypeOps make_ops() {
  return TypeOps{transport::TopicTraits<T>::type_name, &walk_cdr<T>, &frame_seq_cdr<T>, max_size_of<T>()};
}

// ---- recording reader / replay writer ----------------------------------------

template <class T>
class TypedRecordingReader final : public RecordingReader {
 public:
  using PubSub = typename transport::TopicTraits<T>::PubSubType;

  TypedRecordingReader(transport::Participant& p, const std::string& topic, const transport::QosConfig& qos,
                       SampleSink& sink, std::uint16_t index)
      : sink_(sink), index_(index), encoder_(type_.m_typeSize) {
    reader_ = std::make_unique<transport::Reader<T>>(
        p, topic, qos, [this](const T& sample, const transport::SampleMeta& meta) { on_data(sample, meta); });
  }
  ~TypedRecordingReader() override { reader_.reset(); }

  transport::ReaderCounters counters() const noexcept override { return reader_->counters(); }
  std::int32_t matched_writers() const noexcept override { return reader_->matched_writers(); }
  bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const override {
    return reader_->wait_for_matched(count, timeout);
  }
  const std::string& topic_name() const noexcept override { return reader_->topic_name(); }

 private:
  // DDS listener thread; calls for one reader do not overlap.
  void on_data(const T& sample, const transport::SampleMeta& meta) noexcept {
    const auto bytes = encoder_.encode(type_, &sample);
    if (bytes.empty()) return;  // cannot happen for a sample DDS just deserialised with the same type
    sink_.on_sample(index_, meta, frame_of(sample), bytes);
  }

  SampleSink& sink_;
  std::uint16_t index_;
  PubSub type_;
  transport::CdrEncoder encoder_;
  std::unique_ptr<transport::Reader<T>> reader_;  // last: its listener uses the members above
};

template <class T>
class TypedReplayWriter final : public ReplayWriter {
 public:
  TypedReplayWriter(transport::Participant& p, const std::string& topic, const transport::QosConfig& qos)
      : writer_(p, topic, qos) {}

  bool write(std::span<const std::uint8_t> cdr, std::int64_t source_timestamp_ns) noexcept override {
    if (!decode_cdr(type_, cdr, sample_)) return false;
    return writer_.write(sample_, source_timestamp_ns < 0 ? 0 : source_timestamp_ns);
  }
  std::int32_t matched_readers() const noexcept override { return writer_.matched_readers(); }
  bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const override {
    return writer_.wait_for_matched(count, timeout);
  }
  transport::WriterCounters counters() const noexcept override { return writer_.counters(); }
  const std::string& topic_name() const noexcept override { return writer_.topic_name(); }
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) override {
    return writer_.core().wait_for_acknowledgments(timeout);
  }

 private:
  transport::Writer<T> writer_;
  typename transport::TopicTraits<T>::PubSubType type_;
  T sample_;
};

// ---- registry ----------------------------------------------------------------

struct Entry {
  TypeOps ops;
  std::unique_ptr<RecordingReader> (*reader)(transport::Participant&, const std::string&, const transport::QosConfig&,
                                             SampleSink&, std::uint16_t);
  std::unique_ptr<ReplayWriter> (*writer)(transport::Participant&, const std::string&, const transport::QosConfig&);
};

template <class T>
Entry make_entry() {
  return Entry{make_ops<T>(),
               [](transport::Participant& p, const std::string& topic, const transport::QosConfig& q, SampleSink& s,
                  std::uint16_t i) -> std::unique_ptr<RecordingReader> {
                 return std::make_unique<TypedRecordingReader<T>>(p, topic, q, s, i);
               },
               [](transport::Participant& p, const std::string& topic,
                  const transport::QosConfig& q) -> std::unique_ptr<ReplayWriter> {
                 return std::make_unique<TypedReplayWriter<T>>(p, topic, q);
               }};
}

const std::array<Entry, 11>& entries() {
  static const std::array<Entry, 11> kEntries{
      make_entry<hil_idl::SensorFrame>(),  make_entry<hil_idl::PlantTruth>(), make_entry<hil_idl::RoadSample>(),
      make_entry<hil_idl::PlantState>(),   make_entry<hil_idl::ForceDemand>(), make_entry<hil_idl::ValveCommand>(),
      make_entry<hil_idl::Gains>(),        make_entry<hil_idl::RigCommand>(), make_entry<hil_idl::RigStatus>(),
      make_entry<hil_idl::Health>(),       make_entry<hil_idl::FrameStamp>()};
  return kEntries;
}

const std::array<const TypeOps*, 11>& pointers() {
  static const std::array<const TypeOps*, 11> kPointers = [] {
    std::array<const TypeOps*, 11> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = &entries()[i].ops;
    return a;
  }();
  return kPointers;
}

const Entry* find_entry(const TypeOps& type) {
  for (const auto& e : entries()) {
    if (&e.ops == &type) return &e;
  }
  return nullptr;
}

// ---- flattening and JSON -------------------------------------------------------

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Builds nested JSON.
class JsonSink final : public FieldSink {
 public:
  explicit JsonSink(const JsonStyle& style) : style_(style) { stack_.push_back(nlohmann::json::object()); }

  void begin_struct(std::string_view name) override {
    names_.emplace_back(name);
    stack_.push_back(nlohmann::json::object());
  }
  void end_struct() override { pop(); }
  void begin_array(std::string_view name, std::size_t, bool) override {
    names_.emplace_back(name);
    stack_.push_back(nlohmann::json::array());
  }
  void end_array() override { pop(); }
  void f64(std::string_view name, double v) override {
    if (!std::isfinite(v) && style_.non_finite_as_string) {
      put(name, std::isnan(v) ? "NaN" : (v > 0 ? "Infinity" : "-Infinity"));
    } else {
      put(name, v);
    }
  }
  void i64(std::string_view name, std::int64_t v) override {
    if (style_.int64_as_string) {
      put(name, std::to_string(v));
    } else {
      put(name, v);
    }
  }
  void u64(std::string_view name, std::uint64_t v) override {
    if (style_.int64_as_string) {
      put(name, std::to_string(v));
    } else {
      put(name, v);
    }
  }
  void boolean(std::string_view name, bool v) override { put(name, v); }
  void text(std::string_view name, std::string_view v) override { put(name, std::string(v)); }
  void enumeration(std::string_view name, std::int64_t value, std::string_view) override { put(name, value); }

  nlohmann::json result() { return std::move(stack_.front()); }

 private:
  void put(std::string_view name, nlohmann::json v) {
    auto& top = stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
    } else {
      top[std::string(name)] = std::move(v);
    }
  }
  void pop() {
    nlohmann::json v = std::move(stack_.back());
    stack_.pop_back();
    const std::string name = std::move(names_.back());
    names_.pop_back();
    put(name, std::move(v));
  }

  JsonStyle style_;
  std::vector<nlohmann::json> stack_;
  std::vector<std::string> names_;
};

/// Flat fields; a sequence becomes one text field with its JSON.
class FlatSink final : public FieldSink {
 public:
  explicit FlatSink(std::vector<Field>& out) : out_(out) {}

  void begin_struct(std::string_view name) override {
    if (seq_) {
      seq_->begin_struct(name);
      return;
    }
    prefix_.push_back(join(name) + ".");
  }
  void end_struct() override {
    if (seq_) {
      seq_->end_struct();
      return;
    }
    prefix_.pop_back();
  }
  void begin_array(std::string_view name, std::size_t, bool fixed) override {
    if (seq_) {
      seq_->begin_array(name, 0, fixed);
      ++seq_depth_;
      return;
    }
    if (!fixed) {
      seq_name_ = join(name);
      seq_ = std::make_unique<JsonSink>(JsonStyle{});
      seq_->begin_array("v", 0, false);
      seq_depth_ = 0;
      return;
    }
    array_name_ = join(name);
    index_ = 0;
    in_array_ = true;
  }
  void end_array() override {
    if (seq_) {
      if (seq_depth_ > 0) {
        --seq_depth_;
        seq_->end_array();
        return;
      }
      seq_->end_array();
      nlohmann::json j = seq_->result();
      seq_.reset();
      Field f;
      f.name = seq_name_;
      f.kind = Field::Kind::text;
      f.s = j["v"].dump();
      out_.push_back(std::move(f));
      return;
    }
    in_array_ = false;
  }
  void f64(std::string_view name, double v) override {
    if (seq_) return seq_->f64(name, v);
    Field f = make(name, Field::Kind::f64);
    f.f = v;
    out_.push_back(std::move(f));
  }
  void i64(std::string_view name, std::int64_t v) override {
    if (seq_) return seq_->i64(name, v);
    Field f = make(name, Field::Kind::i64);
    f.i = v;
    out_.push_back(std::move(f));
  }
  void u64(std::string_view name, std::uint64_t v) override {
    if (seq_) return seq_->u64(name, v);
    Field f = make(name, Field::Kind::u64);
    f.u = v;
    out_.push_back(std::move(f));
  }
  void boolean(std::string_view name, bool v) override {
    if (seq_) return seq_->boolean(name, v);
    Field f = make(name, Field::Kind::boolean);
    f.b = v;
    out_.push_back(std::move(f));
  }
  void text(std::string_view name, std::string_view v) override {
    if (seq_) return seq_->text(name, v);
    Field f = make(name, Field::Kind::text);
    f.s = std::string(v);
    out_.push_back(std::move(f));
  }

 private:
  std::string join(std::string_view name) const {
    std::string p;
    for (const auto& s : prefix_) p += s;
    return p + std::string(name);
  }
  Field make(std::string_view name, Field::Kind kind) {
    Field f;
    f.kind = kind;
    if (in_array_) {
      f.name = array_name_ + "[" + std::to_string(index_++) + "]";
    } else {
      f.name = join(name);
    }
    return f;
  }

  std::vector<Field>& out_;
  std::vector<std::string> prefix_;
  std::string array_name_;
  std::size_t index_ = 0;
  bool in_array_ = false;
  std::unique_ptr<JsonSink> seq_;
  std::string seq_name_;
  int seq_depth_ = 0;
};

std::string_view text_of(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return {};
  if (!it->is_string()) throw std::invalid_argument(std::string("qos.") + key + ": must be a string");
  return it->get_ref<const std::string&>();
}

}  // namespace

double Field::as_double() const noexcept {
  switch (kind) {
    case Kind::f64: return f;
    case Kind::i64: return static_cast<double>(i);
    case Kind::u64: return static_cast<double>(u);
    case Kind::boolean: return b ? 1.0 : 0.0;
    case Kind::text: return std::nan("");
  }
  return std::nan("");
}

std::string Field::csv() const {
  switch (kind) {
    case Kind::f64: return format_double(f);
    case Kind::i64: return std::to_string(i);
    case Kind::u64: return std::to_string(u);
    case Kind::boolean: return b ? "1" : "0";
    case Kind::text: {
      if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
      std::string q = "\"";
      for (char c : s) {
        if (c == '"') q += '"';
        q += c;
      }
      return q + "\"";
    }
  }
  return {};
}

std::string_view TypeOps::idl() const noexcept { return transport::idl_text_for(type_name); }
std::string_view TypeOps::resolved_idl() const noexcept { return transport::resolved_idl_text_for(type_name); }

std::span<const TypeOps* const> known_types() noexcept { return pointers(); }

const TypeOps* find_type(std::string_view name) noexcept {
  constexpr std::string_view kModule = "hil_idl::";
  for (const auto* t : pointers()) {
    if (t->type_name == name || t->type_name.substr(kModule.size()) == name) return t;
  }
  return nullptr;
}

bool flatten(const TypeOps& type, std::span<const std::uint8_t> cdr, std::vector<Field>& out) {
  out.clear();
  FlatSink sink(out);
  return type.walk(cdr, sink);
}

std::optional<nlohmann::json> to_json(const TypeOps& type, std::span<const std::uint8_t> cdr,
                                      const JsonStyle& style) {
  JsonSink sink(style);
  if (!type.walk(cdr, sink)) return std::nullopt;
  return sink.result();
}

std::unique_ptr<RecordingReader> make_recording_reader(const TypeOps& type, transport::Participant& participant,
                                                       const std::string& topic, const transport::QosConfig& qos,
                                                       SampleSink& sink, std::uint16_t topic_index) {
  const Entry* e = find_entry(type);
  if (e == nullptr) throw std::invalid_argument("no recording reader for type " + std::string(type.type_name));
  return e->reader(participant, topic, qos, sink, topic_index);
}

std::unique_ptr<ReplayWriter> make_replay_writer(const TypeOps& type, transport::Participant& participant,
                                                 const std::string& topic, const transport::QosConfig& qos) {
  const Entry* e = find_entry(type);
  if (e == nullptr) throw std::invalid_argument("no replay writer for type " + std::string(type.type_name));
  return e->writer(participant, topic, qos);
}

nlohmann::json qos_to_json(const transport::QosConfig& q) {
  nlohmann::json j;
  j["reliability"] = std::string(transport::to_string(q.reliability));
  j["history"] = std::string(transport::to_string(q.history));
  j["depth"] = q.depth;
  j["durability"] = std::string(transport::to_string(q.durability));
  j["deadline_s"] = q.deadline_s ? nlohmann::json(*q.deadline_s) : nlohmann::json(nullptr);
  j["liveliness"] = std::string(transport::to_string(q.liveliness));
  j["lease_duration_s"] = q.lease_duration_s ? nlohmann::json(*q.lease_duration_s) : nlohmann::json(nullptr);
  j["data_sharing"] =
      q.data_sharing ? nlohmann::json(std::string(transport::to_string(*q.data_sharing))) : nlohmann::json(nullptr);
  return j;
}

transport::QosConfig qos_from_json(const nlohmann::json& j) {
  using namespace transport;
  if (!j.is_object()) throw std::invalid_argument("qos: must be a JSON object");
  QosConfig q;
  const auto pick = [](std::string_view v, auto... options) {
    for (const auto& [name, value] : {options...}) {
      if (v == name) return value;
    }
    throw std::invalid_argument("qos: unknown value '" + std::string(v) + "'");
  };
  if (auto v = text_of(j, "reliability"); !v.empty()) {
    q.reliability = pick(v, std::pair{"reliable", Reliability::reliable}, std::pair{"best_effort", Reliability::best_effort});
  }
  if (auto v = text_of(j, "history"); !v.empty()) {
    q.history = pick(v, std::pair{"keep_last", History::keep_last}, std::pair{"keep_all", History::keep_all});
  }
  if (j.contains("depth") && j["depth"].is_number_integer()) q.depth = j["depth"].get<std::int32_t>();
  if (auto v = text_of(j, "durability"); !v.empty()) {
    q.durability =
        pick(v, std::pair{"volatile", Durability::volatile_}, std::pair{"transient_local", Durability::transient_local});
  }
  if (j.contains("deadline_s") && j["deadline_s"].is_number()) q.deadline_s = j["deadline_s"].get<double>();
  if (auto v = text_of(j, "liveliness"); !v.empty()) {
    q.liveliness = pick(v, std::pair{"automatic", Liveliness::automatic},
                        std::pair{"manual_by_participant", Liveliness::manual_by_participant},
                        std::pair{"manual_by_topic", Liveliness::manual_by_topic});
  }
  if (j.contains("lease_duration_s") && j["lease_duration_s"].is_number()) {
    q.lease_duration_s = j["lease_duration_s"].get<double>();
  }
  if (auto v = text_of(j, "data_sharing"); !v.empty()) {
    q.data_sharing = pick(v, std::pair{"auto", DataSharing::automatic}, std::pair{"off", DataSharing::off});
  }
  return q;
}

}  // namespace hil::recording
