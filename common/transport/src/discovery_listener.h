#pragma once
// The participant listener behind Participant::enable(): Fast DDS's
// discovery callbacks turned into hil::transport's plain events
// (discovery.h). Private to the transport.

#include <atomic>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "hil/transport/discovery.h"

namespace hil::transport::detail {

class DiscoveryListener final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(DiscoveryObserver* observer) : observer_(observer) {}

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

  /// No more events (ParticipantCore::stop_discovery_reports() also waits for a running one).
  void stop() noexcept { stopped_.store(true); }

 private:
  bool reporting() const noexcept { return !stopped_.load(); }

  DiscoveryObserver* observer_;
  std::atomic<bool> stopped_{false};
};

}  // namespace hil::transport::detail
