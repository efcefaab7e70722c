#pragma once
/// @file writer.h
/// Typed DataWriter of one topic.
///
///     hil::transport::Participant p(cfg);
///     hil::transport::Writer<hil_idl::PlantState> w(p, "hil/plant_state", qos);
///     w.write(sample);                         // source timestamp = now
///     w.write(sample, frame_stamp_ns);         // write_w_timestamp
///
/// write() is the real-time path: no allocation (bounded types), no lock the
/// caller can see, no logging, no throw. Construction is not real-time.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hil/transport/endpoint.h"
#include "hil/transport/participant.h"
#include "hil/transport/types.h"

namespace hil::transport {

/// @tparam T        fastddsgen type (e.g. hil_idl::PlantState)
/// @tparam PubSubT  its fastddsgen PubSubType (default TopicTraits<T>::PubSubType)
template <class T, class PubSubT = typename TopicTraits<T>::PubSubType>
class Writer {
  static_assert(std::is_base_of_v<eprosima::fastdds::dds::TopicDataType, PubSubT>,
                "PubSubT must be the fastddsgen PubSubType of T");

 public:
  using Sample = T;

  /// @throws hil::ConfigError if `qos` is invalid
  /// @throws std::runtime_error naming the topic if DDS refuses it
  Writer(const Participant& participant, const std::string& topic_name, const QosConfig& qos = {})
      : core_(std::make_unique<detail::WriterCore>(participant, topic_name,
                                                   eprosima::fastdds::dds::TypeSupport(new PubSubT()), qos)) {}

  /// Publishes `sample`; the source timestamp is the writer's clock now.
  bool write(const T& sample) noexcept { return noted(sample, core_->write(&sample)); }
  /// Publishes `sample` with source timestamp `source_timestamp_ns` (ns since
  /// the epoch of the rig's clock, >= 0), which readers get in SampleMeta.
  bool write(const T& sample, std::int64_t source_timestamp_ns) noexcept {
    return noted(sample, core_->write_w_timestamp(&sample, source_timestamp_ns));
  }
  /// For liveliness manual_by_topic (also manual_by_participant).
  bool assert_liveliness() noexcept { return core_->assert_liveliness(); }

  WriterCounters counters() const noexcept { return core_->counters(); }
  std::int32_t matched_readers() const noexcept { return core_->matched_readers(); }
  bool wait_for_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
    return core_->wait_for_matched(count, timeout);
  }
  const std::string& topic_name() const noexcept { return core_->topic_name(); }
  const QosConfig& qos() const noexcept { return core_->qos(); }
  eprosima::fastdds::dds::DataWriter* native() const noexcept { return core_->native(); }
  const detail::WriterCore& core() const noexcept { return *core_; }

 private:
  /// A written stamped sample's frame goes into the core's frames_sent().
  bool noted(const T& sample, bool ok) noexcept {
    if constexpr (requires { sample.stamp().frame_seq(); }) {
      if (ok) core_->note_frame(sample.stamp().frame_seq());
    }
    return ok;
  }

  std::unique_ptr<detail::WriterCore> core_;
};

}  // namespace hil::transport
