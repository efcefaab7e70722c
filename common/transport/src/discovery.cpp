#include "hil/transport/discovery.h"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include "discovery_listener.h"
#include "hil/transport/participant.h"

namespace hil::transport {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

Guid to_guid(const rtps::GUID_t& g) {
  Guid out{};
  std::memcpy(out.data(), g.guidPrefix.value, 12);
  std::memcpy(out.data() + 12, g.entityId.value, 4);
  return out;
}

std::optional<double> seconds_of(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return static_cast<double>(d.seconds) + static_cast<double>(d.nanosec) * 1e-9;
}

template <class Info>
EndpointEvent endpoint_event(const Info& info, bool writer, bool removed) {
  EndpointEvent e;
  e.writer = writer;
  e.removed = removed;
  e.guid = to_guid(info.guid());
  if (removed) return e;
  e.topic = info.topicName().to_string();
  e.type = info.typeName().to_string();
  e.deadline_s = seconds_of(info.m_qos.m_deadline.period);
  e.lease_s = seconds_of(info.m_qos.m_liveliness.lease_duration);
  e.reliable = info.m_qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS;
  return e;
}

}  // namespace

GuidPrefix prefix_of(const Guid& guid) noexcept {
  GuidPrefix p{};
  std::memcpy(p.data(), guid.data(), p.size());
  return p;
}

namespace detail {

void DiscoveryListener::on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  if (!reporting()) return;
  ParticipantEvent e;
  std::memcpy(e.prefix.data(), info.info.m_guid.guidPrefix.value, e.prefix.size());
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: e.kind = ParticipantEvent::Kind::discovered; break;
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: e.kind = ParticipantEvent::Kind::changed; break;
    case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT: e.kind = ParticipantEvent::Kind::removed; break;
    case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT: e.kind = ParticipantEvent::Kind::dropped; break;
    default: return;  // IGNORED_PARTICIPANT: not ours to report
  }
  if (e.kind == ParticipantEvent::Kind::discovered || e.kind == ParticipantEvent::Kind::changed) {
    e.name = info.info.m_participantName.to_string();
    for (const auto& prop : info.info.m_properties) {
      if (prop.first() == "fastdds.physical_data.host") e.host = prop.second();
      if (prop.first() == "fastdds.physical_data.process") {
        try {
          e.pid = std::stoll(prop.second());
        } catch (const std::exception&) {
          // announced, but not a number: no pid
        }
      }
    }
    if (e.host.empty()) {
      for (const auto& loc : info.info.default_locators.unicast) {
        if (loc.kind == LOCATOR_KIND_UDPv4) {
          e.host = rtps::IPLocator::toIPv4string(loc);
          break;
        }
      }
    }
    if (e.host.empty()) e.host = "(shm)";
  }
  observer_->on_participant(e);
}

void DiscoveryListener::on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  if (!reporting()) return;
  observer_->on_endpoint(endpoint_event(info.info, true, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER));
}

void DiscoveryListener::on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  if (!reporting()) return;
  observer_->on_endpoint(endpoint_event(info.info, false, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER));
}

void ParticipantCore::enable(DiscoveryObserver* observer) {
  if (observer != nullptr) {
    discovery_ = std::make_unique<DiscoveryListener>(observer);
    participant_->set_listener(discovery_.get(), dds::StatusMask::none());
  }
  if (participant_->enable() != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("hil::transport: participant '" + name_ + "': enable() failed");
  }
}

// Fast DDS 2.9.1's set_listener waits (up to its timeout) for callbacks
// that are running; past it, the flag keeps a late callback from reaching
// the observer, and the listener object stays until the participant goes.
void ParticipantCore::stop_discovery_reports() noexcept {
  if (!discovery_) return;
  discovery_->stop();
  if (participant_ != nullptr &&
      participant_->set_listener(nullptr, std::chrono::seconds(2)) != ReturnCode_t::RETCODE_OK) {
    spdlog::warn("hil::transport: participant '{}': a discovery callback still ran 2 s after the reports stopped",
                 name_);
  }
}

}  // namespace detail

}  // namespace hil::transport
