#pragma once
/// @file discovery_server.h
/// A Fast DDS discovery server: a SERVER participant, UDPv4 only, with the
/// GUID prefix Fast DDS's clients expect for its id, listening at one
/// address. What `hil-discovery-server` runs for a rig whose participants are
/// its clients (ParticipantConfig::discovery_servers). Every rig type is
/// registered first (types.h), which Debian's fast-discovery-server cannot do.

#include <cstdint>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace hil::transport {

class DiscoveryServer {
 public:
  /// @param listen  "IPv4:port"
  /// @throws std::invalid_argument naming a bad address or server id
  /// @throws std::runtime_error if DDS refuses the participant
  DiscoveryServer(std::uint32_t domain_id, int server_id, const std::string& listen);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace hil::transport
