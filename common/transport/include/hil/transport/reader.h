#pragma once
/// @file reader.h
/// Typed DataReader of one topic, used in one of two ways:
///
/// polling / lockstep (the cyclic step of a service):
///
///     hil::transport::Reader<hil_idl::ValveCommand> r(p, "hil/valve_command", qos);
///     hil_idl::ValveCommand cmd;  hil::transport::SampleMeta meta;
///     if (r.wait(std::chrono::milliseconds(5)) && r.take(cmd, meta)) { ... }
///     // or r.take_latest(cmd, &meta): drain, keep the newest (zero-order hold)
///
/// callback (tools: recorder, monitor):
///
///     Reader<hil_idl::Health> r(p, "hil/health", qos,
///         [](const hil_idl::Health& h, const SampleMeta& m) { queue.push(h); });
///
/// The callback runs on a DDS thread; it must only hand the data over.
/// take/take_latest/wait are allocation-free for bounded types without
/// sequences, never log and never throw.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hil/transport/endpoint.h"
#include "hil/transport/participant.h"
#include "hil/transport/types.h"

namespace hil::transport {

/// @tparam T        fastddsgen type (e.g. hil_idl::PlantState)
/// @tparam PubSubT  its fastddsgen PubSubType (default TopicTraits<T>::PubSubType)
template <class T, class PubSubT = typename TopicTraits<T>::PubSubType>
class Reader {
  static_assert(std::is_base_of_v<eprosima::fastdds::dds::TopicDataType, PubSubT>,
                "PubSubT must be the fastddsgen PubSubType of T");

 public:
  using Sample = T;
  using Callback = std::function<void(const T& sample, const SampleMeta& meta)>;

  /// @param on_data  optional; when given, every sample is handed to it on
  ///                 the DDS listener thread (then do not take()/wait()).
  /// @throws hil::ConfigError if `qos` is invalid
  /// @throws std::runtime_error naming the topic if DDS refuses it
  Reader(const Participant& participant, const std::string& topic_name, const QosConfig& qos = {},
         Callback on_data = {})
      : scratch_(std::make_unique<T>()),
        core_(std::make_unique<detail::ReaderCore>(participant, topic_name,
                                                   eprosima::fastdds::dds::TypeSupport(new PubSubT()), qos,
                                                   wrap(std::move(on_data)))) {}

  /// Takes the oldest untaken sample. @return false if there is none
  bool take(T& sample, SampleMeta& meta) noexcept { return core_->take(&sample, &meta); }
  bool take(T& sample) noexcept { return core_->take(&sample, nullptr); }

  /// Takes every untaken sample and leaves the newest in `sample` (and its
  /// metadata in `*meta`). `sample` is untouched when there was none.
  /// @return how many samples were taken
  std::size_t take_latest(T& sample, SampleMeta* meta = nullptr) noexcept {
    std::size_t n = 0;
    SampleMeta m;
    while (core_->take(scratch_.get(), &m)) {
      ++n;
    }
    if (n > 0) {
      std::swap(sample, *scratch_);
      if (meta != nullptr) *meta = m;
    }
    return n;
  }

  /// Blocks until a sample is available (true), `timeout` passes or
  /// interrupt() is called (false). Does not take.
  bool wait(std::chrono::nanoseconds timeout) noexcept { return core_->wait(timeout); }
  /// wait() then take(): the lockstep primitive.
  bool wait_take(T& sample, SampleMeta& meta, std::chrono::nanoseconds timeout) noexcept {
    return core_->wait_take(&sample, &meta, timeout);
  }
  void interrupt() noexcept { core_->interrupt(); }

  ReaderCounters counters() const noexcept { return core_->counters(); }
  std::optional<LivelinessStatus> liveliness() const { return core_->liveliness(); }
  std::int32_t matched_writers() const noexcept { return core_->matched_writers(); }
  bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
    return core_->wait_for_matched(count, timeout);
  }
  const std::string& topic_name() const noexcept { return core_->topic_name(); }
  const QosConfig& qos() const noexcept { return core_->qos(); }
  eprosima::fastdds::dds::DataReader* native() const noexcept { return core_->native(); }
  const detail::ReaderCore& core() const noexcept { return *core_; }

 private:
  static detail::ReaderCore::DataCallback wrap(Callback cb) {
    if (!cb) return {};
    return [cb = std::move(cb)](const void* sample, const SampleMeta& meta) {
      cb(*static_cast<const T*>(sample), meta);
    };
  }

  std::unique_ptr<T> scratch_;
  std::unique_ptr<detail::ReaderCore> core_;
};

}  // namespace hil::transport
