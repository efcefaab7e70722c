#include "hil/transport/endpoint.h"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include "hil/transport/participant.h"

namespace hil::transport::detail {

namespace dds = eprosima::fastdds::dds;

namespace {

std::int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// At most one log line per second per status and endpoint; the lines in
/// between are counted and reported with the next one.
class LogLimiter {
 public:
  /// @return true if a line may be logged now; `suppressed` = lines dropped since the last
  bool allow(std::uint64_t& suppressed) noexcept {
    const std::int64_t now = steady_ns();
    std::int64_t next = next_ns_.load(std::memory_order_relaxed);
    if (now < next || !next_ns_.compare_exchange_strong(next, now + 1'000'000'000, std::memory_order_relaxed)) {
      suppressed_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    suppressed = suppressed_.exchange(0, std::memory_order_relaxed);
    return true;
  }

 private:
  std::atomic<std::int64_t> next_ns_{0};
  std::atomic<std::uint64_t> suppressed_{0};
};

/// Stores max(current, v): DDS totals only grow, callbacks may race.
template <class T, class V>
void store_max(std::atomic<T>& a, V v) noexcept {
  const T value = static_cast<T>(v);
  T cur = a.load(std::memory_order_relaxed);
  while (cur < value && !a.compare_exchange_weak(cur, value, std::memory_order_relaxed)) {
  }
}

/// Waits for a matched count, woken by the listener.
class MatchWaiter {
 public:
  void set(std::int32_t current) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_.store(current, std::memory_order_relaxed);
    }
    cv_.notify_all();
  }
  std::int32_t current() const noexcept { return current_.load(std::memory_order_relaxed); }
  bool wait_for(std::int32_t count, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return current_.load(std::memory_order_relaxed) >= count; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<std::int32_t> current_{0};
};

void fill_meta(const dds::SampleInfo& info, SampleMeta& meta) noexcept {
  meta.source_timestamp_ns = info.source_timestamp.to_ns();
  meta.reception_timestamp_ns = info.reception_timestamp.to_ns();
  meta.sequence_number = info.sample_identity.sequence_number().to64long();
  const auto& guid = info.sample_identity.writer_guid();
  std::memcpy(meta.writer_guid.data(), guid.guidPrefix.value, 12);
  std::memcpy(meta.writer_guid.data() + 12, guid.entityId.value, 4);
}

eprosima::fastrtps::Duration_t to_dds(std::chrono::nanoseconds d) noexcept {
  if (d.count() <= 0) return eprosima::fastrtps::Duration_t(0, 0);
  const auto ns = d.count();
  const auto sec = ns / 1'000'000'000;
  if (sec >= 2'000'000'000) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(sec),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000));
}

const char* policy_name(dds::QosPolicyId_t id) noexcept {
  switch (id) {
    case dds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case dds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case dds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case dds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case dds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case dds::DESTINATIONORDER_QOS_POLICY_ID:
      return "destination_order";
    case dds::PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case dds::LATENCYBUDGET_QOS_POLICY_ID:
      return "latency_budget";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data_representation";
    case dds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return "type_consistency";
    default:
      return "other";
  }
}

}  // namespace

// ---------------------------------------------------------------- writer --

struct WriterCore::Listener final : public dds::DataWriterListener {
  explicit Listener(std::string topic) : topic_(std::move(topic)) {}

  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    store_max(matched_total_, s.total_count);
    {
      // Which readers (get_matched_subscriptions is RETCODE_UNSUPPORTED in 2.9.1).
      eprosima::fastrtps::rtps::GUID_t g;
      eprosima::fastrtps::rtps::iHandle2GUID(g, s.last_subscription_handle);
      Guid guid{};
      std::memcpy(guid.data(), g.guidPrefix.value, 12);
      std::memcpy(guid.data() + 12, g.entityId.value, 4);
      std::lock_guard<std::mutex> lock(readers_mutex_);
      if (s.current_count_change > 0) readers_.insert(guid);
      if (s.current_count_change < 0) readers_.erase(guid);
    }
    match_.set(s.current_count);
    spdlog::debug("hil::transport: writer '{}': {} reader(s) matched ({:+d})", topic_, s.current_count,
                  s.current_count_change);
  }
  void on_offered_deadline_missed(dds::DataWriter*, const dds::OfferedDeadlineMissedStatus& s) override {
    store_max(deadline_missed_, s.total_count);
    std::uint64_t dropped = 0;
    if (log_deadline_.allow(dropped)) {
      spdlog::warn("hil::transport: writer '{}': offered deadline missed (total {}, {} more not logged)", topic_,
                   s.total_count, dropped);
    }
  }
  void on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& s) override {
    store_max(incompatible_, s.total_count);
    last_policy_.store(static_cast<std::uint32_t>(s.last_policy_id), std::memory_order_relaxed);
    std::uint64_t dropped = 0;
    if (log_incompatible_.allow(dropped)) {
      spdlog::error("hil::transport: writer '{}': reader with incompatible QoS ({}; total {}, {} more not logged)",
                    topic_, policy_name(s.last_policy_id), s.total_count, dropped);
    }
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
    store_max(liveliness_lost_, s.total_count);
    std::uint64_t dropped = 0;
    if (log_liveliness_.allow(dropped)) {
      spdlog::warn("hil::transport: writer '{}': liveliness lost (total {}, {} more not logged)", topic_,
                   s.total_count, dropped);
    }
  }

  const std::string topic_;
  std::atomic<std::uint64_t> matched_total_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> incompatible_{0};
  std::atomic<std::uint32_t> last_policy_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  MatchWaiter match_;
  mutable std::mutex readers_mutex_;
  std::set<Guid> readers_;  // the matched readers
  LogLimiter log_deadline_, log_incompatible_, log_liveliness_;
};

WriterCore::WriterCore(const Participant& participant, const std::string& topic_name, const dds::TypeSupport& type,
                       const QosConfig& qos)
    : participant_(participant.core()), topic_name_(topic_name), type_name_(type.get_type_name()), qos_(qos) {
  if (!participant_) throw std::invalid_argument("hil::transport: writer '" + topic_name + "': moved-from participant");
  throw_if_any(qos.validate(), "writer '" + topic_name + "' QoS");
  dds::Topic* topic = participant_->topic(topic_name, type);
  listener_ = std::make_unique<Listener>(topic_name);
  dds::DataWriterQos wqos = to_writer_qos(qos, participant_->publisher()->get_default_datawriter_qos());
  if (!participant_->data_sharing_allowed()) wqos.data_sharing().off();
  // Full mask: this writer's listener gets every status (see the file comment).
  writer_ = participant_->publisher()->create_datawriter(topic, wqos, listener_.get(), dds::StatusMask::all());
  if (writer_ == nullptr) {
    const std::string msg = "hil::transport: participant '" + participant_->name() + "': cannot create writer of '" +
                            topic_name + "' (type '" + type_name_ + "'; inconsistent QoS? Fast DDS logs the reason)";
    spdlog::error("{}", msg);
    throw std::runtime_error(msg);
  }
}

WriterCore::~WriterCore() {
  if (writer_ != nullptr) {
    if (participant_->publisher()->delete_datawriter(writer_) != ReturnCode_t::RETCODE_OK) {
      spdlog::error("hil::transport: writer '{}': delete_datawriter failed", topic_name_);
    }
    writer_ = nullptr;
  }
}

bool WriterCore::write(const void* sample) noexcept {
  // DDS takes void* but does not modify the sample.
  if (writer_->write(const_cast<void*>(sample))) {
    written_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  failed_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool WriterCore::write_w_timestamp(const void* sample, std::int64_t source_timestamp_ns) noexcept {
  if (source_timestamp_ns < 0) {
    failed_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const eprosima::fastrtps::Time_t ts(static_cast<std::int32_t>(source_timestamp_ns / 1'000'000'000),
                                      static_cast<std::uint32_t>(source_timestamp_ns % 1'000'000'000));
  if (writer_->write_w_timestamp(const_cast<void*>(sample), dds::HANDLE_NIL, ts) == ReturnCode_t::RETCODE_OK) {
    written_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  failed_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool WriterCore::assert_liveliness() noexcept { return writer_->assert_liveliness() == ReturnCode_t::RETCODE_OK; }

WriterCounters WriterCore::counters() const noexcept {
  WriterCounters c;
  c.samples_written = written_.load(std::memory_order_relaxed);
  c.write_failures = failed_.load(std::memory_order_relaxed);
  c.offered_deadline_missed = listener_->deadline_missed_.load(std::memory_order_relaxed);
  c.liveliness_lost = listener_->liveliness_lost_.load(std::memory_order_relaxed);
  c.offered_incompatible_qos = listener_->incompatible_.load(std::memory_order_relaxed);
  c.last_incompatible_policy = listener_->last_policy_.load(std::memory_order_relaxed);
  c.publication_matched = listener_->matched_total_.load(std::memory_order_relaxed);
  c.matched_readers = listener_->match_.current();
  return c;
}

std::int32_t WriterCore::matched_readers() const noexcept { return listener_->match_.current(); }

std::vector<Guid> WriterCore::matched_reader_guids() const {
  std::lock_guard<std::mutex> lock(listener_->readers_mutex_);
  return {listener_->readers_.begin(), listener_->readers_.end()};
}

bool WriterCore::wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
  return listener_->match_.wait_for(count, timeout);
}

bool WriterCore::wait_for_acknowledgments(std::chrono::nanoseconds timeout) const {
  const double s = std::max(0.0, std::chrono::duration<double>(timeout).count());
  return writer_->wait_for_acknowledgments(to_duration(s)) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

// ---------------------------------------------------------------- reader --

struct ReaderCore::Listener final : public dds::DataReaderListener {
  Listener(std::string topic, const dds::TypeSupport& type, DataCallback cb, std::atomic<std::uint64_t>& taken)
      : topic_(std::move(topic)), type_(type), on_data_(std::move(cb)), taken_(taken) {
    if (on_data_) buffer_ = type_->createData();
  }
  ~Listener() override {
    if (buffer_ != nullptr) type_->deleteData(buffer_);
  }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  void on_data_available(dds::DataReader* reader) override {
    if (!on_data_) return;
    dds::SampleInfo info;
    SampleMeta meta;
    while (reader->take_next_sample(buffer_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      fill_meta(info, meta);
      taken_.fetch_add(1, std::memory_order_relaxed);
      on_data_(buffer_, meta);
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    store_max(matched_total_, s.total_count);
    match_.set(s.current_count);
    spdlog::debug("hil::transport: reader '{}': {} writer(s) matched ({:+d})", topic_, s.current_count,
                  s.current_count_change);
  }
  void on_requested_deadline_missed(dds::DataReader*, const dds::RequestedDeadlineMissedStatus& s) override {
    store_max(deadline_missed_, s.total_count);
    std::uint64_t dropped = 0;
    if (log_deadline_.allow(dropped)) {
      spdlog::warn("hil::transport: reader '{}': requested deadline missed (total {}, {} more not logged)", topic_,
                   s.total_count, dropped);
    }
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
    liveliness_changed_.fetch_add(1, std::memory_order_relaxed);
    alive_.store(s.alive_count, std::memory_order_relaxed);
    not_alive_.store(s.not_alive_count, std::memory_order_relaxed);
    std::uint64_t dropped = 0;
    if (s.not_alive_count_change > 0 && log_liveliness_.allow(dropped)) {
      spdlog::warn("hil::transport: reader '{}': a writer lost liveliness ({} alive, {} not alive; {} more not logged)",
                   topic_, s.alive_count, s.not_alive_count, dropped);
    }
  }
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& s) override {
    store_max(rejected_, s.total_count);
    std::uint64_t dropped = 0;
    if (log_rejected_.allow(dropped)) {
      spdlog::warn("hil::transport: reader '{}': sample rejected (resource limits; total {}, {} more not logged)",
                   topic_, s.total_count, dropped);
    }
  }
  void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& s) override {
    store_max(incompatible_, s.total_count);
    last_policy_.store(static_cast<std::uint32_t>(s.last_policy_id), std::memory_order_relaxed);
    std::uint64_t dropped = 0;
    if (log_incompatible_.allow(dropped)) {
      spdlog::error("hil::transport: reader '{}': writer with incompatible QoS ({}; total {}, {} more not logged)",
                    topic_, policy_name(s.last_policy_id), s.total_count, dropped);
    }
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    if (s.total_count > 0) store_max(lost_, s.total_count);
    std::uint64_t dropped = 0;
    if (log_lost_.allow(dropped)) {
      spdlog::warn("hil::transport: reader '{}': sample lost (total {}, {} more not logged)", topic_, s.total_count,
                   dropped);
    }
  }

  const std::string topic_;
  dds::TypeSupport type_;
  DataCallback on_data_;
  void* buffer_ = nullptr;
  std::atomic<std::uint64_t>& taken_;
  std::atomic<std::uint64_t> matched_total_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_changed_{0};
  std::atomic<std::int32_t> alive_{0};
  std::atomic<std::int32_t> not_alive_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> incompatible_{0};
  std::atomic<std::uint32_t> last_policy_{0};
  std::atomic<std::uint64_t> lost_{0};
  MatchWaiter match_;
  LogLimiter log_deadline_, log_liveliness_, log_rejected_, log_incompatible_, log_lost_;
};

struct ReaderCore::Waiting {
  dds::WaitSet waitset;
  dds::GuardCondition guard;
  dds::ConditionSeq active;
};

ReaderCore::ReaderCore(const Participant& participant, const std::string& topic_name, const dds::TypeSupport& type,
                       const QosConfig& qos, DataCallback on_data)
    : participant_(participant.core()), topic_name_(topic_name), type_name_(type.get_type_name()), qos_(qos) {
  if (!participant_) throw std::invalid_argument("hil::transport: reader '" + topic_name + "': moved-from participant");
  throw_if_any(qos.validate(), "reader '" + topic_name + "' QoS");
  dds::Topic* topic = participant_->topic(topic_name, type);
  const bool callback_mode = static_cast<bool>(on_data);
  listener_ = std::make_unique<Listener>(topic_name, type, std::move(on_data), taken_);
  dds::DataReaderQos rqos = to_reader_qos(qos, participant_->subscriber()->get_default_datareader_qos());
  if (!participant_->data_sharing_allowed()) rqos.data_sharing().off();
  // Every status goes to this reader's listener; data-available only in
  // callback mode (otherwise the owner takes, woken by the ReadCondition).
  dds::StatusMask mask = dds::StatusMask::all();
  if (!callback_mode) mask >> dds::StatusMask::data_available() >> dds::StatusMask::data_on_readers();
  reader_ = participant_->subscriber()->create_datareader(topic, rqos, listener_.get(), mask);
  auto fail = [&](const std::string& what) {
    const std::string msg = "hil::transport: participant '" + participant_->name() + "': reader of '" + topic_name +
                            "' (type '" + type_name_ + "'): " + what;
    spdlog::error("{}", msg);
    throw std::runtime_error(msg);
  };
  if (reader_ == nullptr) fail("create_datareader failed (inconsistent QoS? Fast DDS logs the reason)");
  read_condition_ =
      reader_->create_readcondition(dds::NOT_READ_SAMPLE_STATE, dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
  if (read_condition_ == nullptr) {
    participant_->subscriber()->delete_datareader(reader_);
    reader_ = nullptr;
    fail("create_readcondition failed");
  }
  waiting_ = std::make_unique<Waiting>();
  waiting_->active.reserve(4);
  if (waiting_->waitset.attach_condition(*read_condition_) != ReturnCode_t::RETCODE_OK ||
      waiting_->waitset.attach_condition(waiting_->guard) != ReturnCode_t::RETCODE_OK) {
    reader_->delete_readcondition(read_condition_);
    participant_->subscriber()->delete_datareader(reader_);
    reader_ = nullptr;
    fail("WaitSet::attach_condition failed");
  }
}

ReaderCore::~ReaderCore() {
  if (reader_ == nullptr) return;
  waiting_->waitset.detach_condition(waiting_->guard);
  waiting_->waitset.detach_condition(*read_condition_);
  if (reader_->delete_readcondition(read_condition_) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("hil::transport: reader '{}': delete_readcondition failed", topic_name_);
  }
  if (participant_->subscriber()->delete_datareader(reader_) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("hil::transport: reader '{}': delete_datareader failed", topic_name_);
  }
  reader_ = nullptr;
}

bool ReaderCore::take(void* sample, SampleMeta* meta) noexcept {
  dds::SampleInfo info;
  while (reader_->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;  // instance state change without data (writer gone, ...)
    if (meta != nullptr) fill_meta(info, *meta);
    taken_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  return false;
}

bool ReaderCore::wait(std::chrono::nanoseconds timeout) noexcept {
  if (read_condition_->get_trigger_value()) return true;
  waiting_->active.clear();
  const ReturnCode_t rc = waiting_->waitset.wait(waiting_->active, to_dds(timeout));
  if (waiting_->guard.get_trigger_value()) {
    waiting_->guard.set_trigger_value(false);
    return false;
  }
  return rc == ReturnCode_t::RETCODE_OK && read_condition_->get_trigger_value();
}

bool ReaderCore::wait_take(void* sample, SampleMeta* meta, std::chrono::nanoseconds timeout) noexcept {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (take(sample, meta)) return true;
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    if (!wait(std::chrono::duration_cast<std::chrono::nanoseconds>(left)) && !read_condition_->get_trigger_value()) {
      // Timed out or interrupted: one last take for a sample that raced in.
      return take(sample, meta);
    }
  }
}

void ReaderCore::interrupt() noexcept { waiting_->guard.set_trigger_value(true); }

ReaderCounters ReaderCore::counters() const noexcept {
  ReaderCounters c;
  c.samples_taken = taken_.load(std::memory_order_relaxed);
  c.requested_deadline_missed = listener_->deadline_missed_.load(std::memory_order_relaxed);
  c.liveliness_changed = listener_->liveliness_changed_.load(std::memory_order_relaxed);
  c.alive_writers = listener_->alive_.load(std::memory_order_relaxed);
  c.not_alive_writers = listener_->not_alive_.load(std::memory_order_relaxed);
  c.samples_lost = listener_->lost_.load(std::memory_order_relaxed);
  c.samples_rejected = listener_->rejected_.load(std::memory_order_relaxed);
  c.requested_incompatible_qos = listener_->incompatible_.load(std::memory_order_relaxed);
  c.last_incompatible_policy = listener_->last_policy_.load(std::memory_order_relaxed);
  c.subscription_matched = listener_->matched_total_.load(std::memory_order_relaxed);
  c.matched_writers = listener_->match_.current();
  return c;
}

std::int32_t ReaderCore::matched_writers() const noexcept { return listener_->match_.current(); }

bool ReaderCore::wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
  return listener_->match_.wait_for(count, timeout);
}

std::optional<LivelinessStatus> ReaderCore::liveliness() const {
  eprosima::fastdds::dds::LivelinessChangedStatus st;
  if (reader_->get_liveliness_changed_status(st) != ReturnCode_t::RETCODE_OK) return std::nullopt;
  LivelinessStatus out;
  out.alive_count = st.alive_count;
  out.not_alive_count = st.not_alive_count;
  eprosima::fastrtps::rtps::GUID_t g;
  eprosima::fastrtps::rtps::iHandle2GUID(g, st.last_publication_handle);
  std::memcpy(out.last_writer.data(), g.guidPrefix.value, 12);
  std::memcpy(out.last_writer.data() + 12, g.entityId.value, 4);
  return out;
}

}  // namespace hil::transport::detail
