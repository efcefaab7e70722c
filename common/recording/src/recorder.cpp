#include "hil/recording/recorder.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <ctime>

#include "hil/transport/participant.h"

#ifndef HIL_VERSION
#define HIL_VERSION "unknown"
#endif

namespace hil::recording {

namespace {

std::int64_t wall_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string iso_utc(std::int64_t ns) {
  const std::time_t secs = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[80];
  std::snprintf(out, sizeof out, "%s.%06lldZ", buf, static_cast<long long>((ns % 1'000'000'000) / 1000));
  return out;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

}  // namespace

std::string_view to_string(RecorderState s) noexcept {
  switch (s) {
    case RecorderState::recording: return "recording";
    case RecorderState::paused: return "paused";
    case RecorderState::stopped: return "stopped";
    case RecorderState::failed: return "failed";
  }
  return "?";
}

Recorder::Recorder(transport::Participant& participant, std::vector<RecordTopic> topics, RecorderOptions options)
    : participant_(participant),
      topics_(std::move(topics)),
      options_(std::move(options)),
      state_of_(std::make_unique<TopicState[]>(topics_.size())),
      queue_(options_.queue_capacity) {
  if (topics_.empty()) throw std::invalid_argument("recorder: no topics to record");
  if (topics_.size() > 0xFFFF) throw std::invalid_argument("recorder: too many topics");
  if (options_.flush_period.count() <= 0) throw std::invalid_argument("recorder: flush period must be > 0");
  for (const auto& t : topics_) {
    if (t.type == nullptr) throw std::invalid_argument("recorder: topic " + t.name + " has no known type");
  }
  rig_topic_of_.resize(topics_.size());
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    for (const auto& t : rig::kTopics) {
      if (t.data && t.name == topics_[i].name) {
        rig_topic_of_[i] = t.topic;
        receipts_.read(t.topic);
      }
    }
  }
  // Reserve every slot's buffer now: the listeners then copy without allocating.
  for (std::size_t i = 0; i < queue_.capacity(); ++i) {
    queue_.try_push([&](Slot& s) { s.bytes.reserve(options_.slot_bytes); });
  }
  while (queue_.try_pop([](Slot&) {})) {
  }
  open_session(options_.path);
  state_.store(static_cast<std::uint8_t>(options_.start_paused ? RecorderState::paused : RecorderState::recording),
               std::memory_order_release);
  if (options_.start_paused) note_event("pause", "started paused");
  thread_ = std::thread([this] { run(); });
  try {
    for (std::size_t i = 0; i < topics_.size(); ++i) {
      readers_.push_back(make_recording_reader(*topics_[i].type, participant_, topics_[i].name, topics_[i].reader_qos,
                                               *this, static_cast<std::uint16_t>(i)));
    }
  } catch (...) {
    readers_.clear();
    handle(Request::quit);
    thread_.join();
    throw;
  }
}

Recorder::~Recorder() {
  readers_.clear();  // no callback after this
  handle(Request::quit);
  if (thread_.joinable()) thread_.join();
}

void Recorder::open_session(const std::string& path) {
  auto s = std::make_unique<SessionWriter>(path, options_.file);
  const std::int64_t now = wall_ns();
  s->set_metadata("recorder", "hil-record");
  s->set_metadata("version", HIL_VERSION);
  s->set_metadata("host", host_name());
  s->set_metadata("start_time_ns", std::to_string(now));
  s->set_metadata("start_time", iso_utc(now));
  for (const auto& [k, v] : options_.metadata) s->set_metadata(k, v);
  topic_ids_.clear();
  for (const auto& t : topics_) {
    topic_ids_.push_back(s->add_topic(t.name, std::string(t.type->type_name), std::string(t.type->resolved_idl()),
                                      qos_to_json(t.qos)));
  }
  s->add_event(now, "start", path);
  writers_.clear();
  session_ = std::move(s);
  rows_in_tx_ = 0;
  next_flush_ = std::chrono::steady_clock::now() + options_.flush_period;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    path_ = path;
    error_.clear();
  }
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    // Totals restart with the file; what DDS counted before is not this file's.
    auto& st = state_of_[i];
    st.dds_lost_logged = readers_.size() == topics_.size() ? readers_[i]->counters().samples_lost : 0;
    st.queue_dropped_logged = st.queue_dropped.load();
    st.received = 0;
    st.recorded = 0;
    st.gaps = 0;
    st.paused_dropped = 0;
  }
}

rig::FrameCounts Recorder::receipts() const {
  std::lock_guard<std::mutex> lock(receipts_mutex_);
  for (std::size_t i = 0; i < topics_.size() && i < readers_.size(); ++i) {
    if (rig_topic_of_[i]) receipts_.on_lost(*rig_topic_of_[i], readers_[i]->counters().samples_lost);
  }
  return receipts_.receipts();
}

bool Recorder::wait_matched(std::chrono::nanoseconds timeout, std::int32_t writers) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (const auto& r : readers_) {
    const auto left = std::max<std::chrono::nanoseconds>(std::chrono::nanoseconds(0),
                                                         deadline - std::chrono::steady_clock::now());
    if (!r->wait_for_matched(writers, left)) return false;
  }
  return true;
}

void Recorder::on_sample(std::uint16_t topic_index, const transport::SampleMeta& meta,
                         std::optional<std::uint64_t> frame_seq, std::span<const std::uint8_t> cdr) noexcept {
  auto& st = state_of_[topic_index];
  if (frame_seq && rig_topic_of_[topic_index]) {
    std::lock_guard<std::mutex> lock(receipts_mutex_);
    receipts_.on_sample(*rig_topic_of_[topic_index], meta.writer_guid, meta.sequence_number, *frame_seq);
  }
  const auto s = static_cast<RecorderState>(state_.load(std::memory_order_acquire));
  if (s == RecorderState::paused) {
    st.paused_dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (s != RecorderState::recording) {
    st.not_recorded.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  st.received.fetch_add(1, std::memory_order_relaxed);
  const bool ok = queue_.try_push([&](Slot& slot) {
    slot.topic = topic_index;
    slot.meta = meta;
    slot.frame_seq = frame_seq;
    slot.bytes.assign(cdr.begin(), cdr.end());  // no allocation up to slot_bytes
  });
  if (!ok) st.queue_dropped.fetch_add(1, std::memory_order_relaxed);
}

void Recorder::note_event(const std::string& kind, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  events_.emplace_back(kind, detail);
}

void Recorder::pause() {
  if (state() == RecorderState::recording) handle(Request::pause);
}
void Recorder::resume() {
  if (state() == RecorderState::paused) handle(Request::resume);
}
void Recorder::stop(const std::string& reason) {
  const auto s = state();
  if (s != RecorderState::recording && s != RecorderState::paused) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    request_arg_ = reason;
  }
  handle(Request::stop);
}
void Recorder::start(const std::string& path) {
  const auto s = state();
  if (s == RecorderState::recording || s == RecorderState::paused) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    request_arg_ = path;
  }
  handle(Request::start);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!request_error_.empty()) throw SessionError(request_error_);
}

void Recorder::handle(Request r) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!thread_.joinable()) return;
  cv_.wait(lock, [&] { return request_ == Request::none; });
  request_ = r;
  request_done_ = false;
  request_error_.clear();
  cv_.notify_all();
  cv_.wait(lock, [&] { return request_done_; });
}

std::string Recorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::string Recorder::path() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return path_;
}

std::vector<RecorderTopicCounters> Recorder::counters() const {
  std::vector<RecorderTopicCounters> out;
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    const auto& st = state_of_[i];
    RecorderTopicCounters c;
    c.name = topics_[i].name;
    c.received = st.received.load();
    c.recorded = st.recorded.load();
    c.sequence_gap_samples = st.gaps.load();
    c.dds_samples_lost = st.dds_lost.load();
    c.queue_dropped = st.queue_dropped.load();
    c.paused_dropped = st.paused_dropped.load();
    c.not_recorded = st.not_recorded.load();
    if (i < readers_.size()) c.matched_writers = readers_[i]->matched_writers();
    out.push_back(c);
  }
  return out;
}

bool Recorder::drain(std::chrono::milliseconds quiet, std::chrono::milliseconds max,
                     const std::function<void()>& each_tick) {
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + max;
  auto total_received = [&] {
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < topics_.size(); ++i) n += state_of_[i].received.load();
    return n;
  };
  std::uint64_t seen = total_received();
  auto quiet_since = Clock::now();
  while (Clock::now() < end) {
    flush_now_.store(true, std::memory_order_relaxed);
    cv_.notify_all();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (each_tick) each_tick();
    const std::uint64_t now_received = total_received();
    if (now_received != seen) {
      seen = now_received;
      quiet_since = Clock::now();
      continue;
    }
    const bool idle = queue_.size_approx() == 0 && committed_.load() == popped_.load();
    if (idle && Clock::now() - quiet_since >= quiet) return true;
  }
  return false;
}

// ---- writer thread ---------------------------------------------------------------

void Recorder::run() {
  using Clock = std::chrono::steady_clock;
  for (;;) {
    Request r = Request::none;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      r = request_;
    }
    if (r != Request::none) {
      if (r == Request::quit) {
        pop_batch(SIZE_MAX);
        if (session_) finish_session("recorder closed");
        std::lock_guard<std::mutex> lock(mutex_);
        request_ = Request::none;
        request_done_ = true;
        cv_.notify_all();
        return;
      }
      std::string error;
      try {
        switch (r) {
          case Request::pause:
            pop_batch(SIZE_MAX);
            state_.store(static_cast<std::uint8_t>(RecorderState::paused), std::memory_order_release);
            note_event("pause", "");
            break;
          case Request::resume:
            for (auto& [k, w] : writers_) w.resync = true;  // the pause's drops are not gaps
            note_event("resume", "");
            state_.store(static_cast<std::uint8_t>(RecorderState::recording), std::memory_order_release);
            break;
          case Request::stop: {
            std::string reason;
            {
              std::lock_guard<std::mutex> lock(mutex_);
              reason = request_arg_;
            }
            finish_session(reason);
            break;
          }
          case Request::start: {
            std::string path;
            {
              std::lock_guard<std::mutex> lock(mutex_);
              path = request_arg_;
            }
            open_session(path);
            state_.store(static_cast<std::uint8_t>(RecorderState::recording), std::memory_order_release);
            spdlog::info("recording to {}", path);
            break;
          }
          default: break;
        }
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      request_error_ = error;
      request_ = Request::none;
      request_done_ = true;
      cv_.notify_all();
      continue;
    }

    const std::size_t n = pop_batch(4096);
    const auto now = Clock::now();
    if (session_ && (now >= next_flush_ || rows_in_tx_ >= options_.max_batch || flush_now_.exchange(false))) flush();
    if (n == 0) {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(1), [&] { return request_ != Request::none; });
    }
  }
}

std::size_t Recorder::pop_batch(std::size_t max) {
  std::size_t n = 0;
  while (n < max && queue_.try_pop([&](Slot& s) { write_slot(s); })) {
    ++n;
    popped_.fetch_add(1, std::memory_order_relaxed);
  }
  if (n > 0 && !session_) committed_.store(popped_.load());
  return n;
}

void Recorder::write_slot(Slot& s) {
  auto& st = state_of_[s.topic];
  if (!session_) {
    st.not_recorded.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  try {
    const std::int64_t topic_id = topic_ids_[s.topic];
    std::string key(reinterpret_cast<const char*>(s.meta.writer_guid.data()), s.meta.writer_guid.size());
    key.push_back(static_cast<char>(s.topic & 0xFF));
    key.push_back(static_cast<char>(s.topic >> 8));
    session_->begin();
    auto it = writers_.find(key);
    if (it == writers_.end()) {
      WriterState w;
      w.id = session_->add_writer(topic_id, guid_hex(s.meta.writer_guid), s.meta.sequence_number);
      w.last_seq = s.meta.sequence_number;
      it = writers_.emplace(std::move(key), w).first;
    } else {
      WriterState& w = it->second;
      if (s.meta.sequence_number > w.last_seq + 1 && !w.resync) {
        const std::uint64_t gap = s.meta.sequence_number - w.last_seq - 1;
        session_->add_loss(topic_id, "sequence_gap", w.id, w.last_seq + 1, gap, wall_ns());
        st.gaps.fetch_add(gap, std::memory_order_relaxed);
      }
      w.resync = false;
      w.last_seq = std::max(w.last_seq, s.meta.sequence_number);
    }
    session_->add_message(topic_id, it->second.id, s.meta.source_timestamp_ns, s.meta.reception_timestamp_ns,
                          s.meta.sequence_number, s.frame_seq, s.bytes);
    ++rows_in_tx_;
    st.recorded.fetch_add(1, std::memory_order_relaxed);
    recorded_total_.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void Recorder::flush() {
  if (!session_) return;
  try {
    const std::int64_t now = wall_ns();
    session_->begin();
    for (std::size_t i = 0; i < topics_.size(); ++i) {
      auto& st = state_of_[i];
      const auto c = readers_.size() == topics_.size() ? readers_[i]->counters() : transport::ReaderCounters{};
      if (c.samples_lost > st.dds_lost_logged) {
        const std::uint64_t d = c.samples_lost - st.dds_lost_logged;
        session_->add_loss(topic_ids_[i], "sample_lost", std::nullopt, std::nullopt, d, now);
        st.dds_lost.fetch_add(d, std::memory_order_relaxed);
        st.dds_lost_logged = c.samples_lost;
      }
      const std::uint64_t qd = st.queue_dropped.load(std::memory_order_relaxed);
      if (qd > st.queue_dropped_logged) {
        session_->add_loss(topic_ids_[i], "queue_overflow", std::nullopt, std::nullopt, qd - st.queue_dropped_logged,
                           now);
        st.queue_dropped_logged = qd;
      }
      SessionWriter::StatsRow row;
      row.topic_id = topic_ids_[i];
      row.received = st.received.load();
      row.recorded = st.recorded.load();
      row.sequence_gap_samples = st.gaps.load();
      row.dds_samples_lost = st.dds_lost.load();
      row.queue_dropped = qd;
      row.paused_dropped = st.paused_dropped.load();
      row.matched_writers = c.matched_writers;
      session_->put_stats(row, now);
    }
    std::vector<std::pair<std::string, std::string>> events;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      events.swap(events_);
    }
    for (const auto& [k, d] : events) session_->add_event(now, k, d);
    const std::uint64_t popped = popped_.load();
    session_->commit();
    rows_in_tx_ = 0;
    committed_.store(popped);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  next_flush_ = std::chrono::steady_clock::now() + options_.flush_period;
}

void Recorder::fail(const std::string& why) noexcept {
  const std::string path = session_ ? session_->path() : std::string();
  state_.store(static_cast<std::uint8_t>(RecorderState::failed), std::memory_order_release);
  const std::uint64_t recorded = recorded_total_.load();
  if (session_) {
    session_->close();  // rolls back the open transaction
    session_.reset();
  }
  rows_in_tx_ = 0;
  committed_.store(popped_.load());
  try {
    std::string msg = "recording stopped: " + why + " (" + path + "; " + std::to_string(recorded) +
                      " messages written, those of the last transaction lost); the rig keeps running";
    spdlog::error("{}", msg);
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::move(msg);
  } catch (...) {
  }
}

void Recorder::finish_session(const std::string& reason) {
  state_.store(static_cast<std::uint8_t>(RecorderState::stopped), std::memory_order_release);
  pop_batch(SIZE_MAX);
  if (!session_) return;
  try {
    note_event("stop", reason);
    flush();
    if (!session_) return;  // flush failed
    const std::int64_t now = wall_ns();
    session_->set_metadata("end_time_ns", std::to_string(now));
    session_->set_metadata("stop_reason", reason);
    session_->finalize();
    spdlog::info("session {} closed ({} messages): {}", session_->path(), recorded_total_.load(), reason);
    session_.reset();
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

}  // namespace hil::recording
