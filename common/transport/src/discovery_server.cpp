#include "hil/transport/discovery_server.h"

#include <memory>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "hil/transport/types.h"

namespace hil::transport {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

DiscoveryServer::DiscoveryServer(std::uint32_t domain_id, int server_id, const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument("server address " + listen + ": expected IPv4:port");
  const std::string ip = listen.substr(0, colon);
  int port = 0;
  try {
    port = std::stoi(listen.substr(colon + 1));
  } catch (const std::exception&) {
    port = 0;
  }
  if (!rtps::IPLocator::isIPv4(ip) || port <= 0 || port > 65535) {
    throw std::invalid_argument("server address " + listen + ": expected IPv4:port");
  }
  register_rig_type_objects();
  dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
  pq.name("hil_discovery_server_" + std::to_string(server_id));
  auto& disc = pq.wire_protocol().builtin.discovery_config;
  disc.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
  if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(server_id, pq.wire_protocol().prefix)) {
    throw std::invalid_argument("no default GUID prefix for discovery server id " + std::to_string(server_id));
  }
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(loc, ip);
  loc.port = static_cast<std::uint32_t>(port);
  pq.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loc);
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(domain_id), pq);
  if (participant_ == nullptr) throw std::runtime_error("cannot create the discovery server participant on " + listen);
}

DiscoveryServer::~DiscoveryServer() {
  if (participant_ != nullptr) dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace hil::transport
