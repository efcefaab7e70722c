// hil-discovery-server: the Fast DDS discovery server of a rig whose
// participants are its clients (transport.discovery_servers in the rig
// file, e.g. deploy/rigs/multi_host_udp.yaml), at the address the rig file
// gives them, so the address is written once.
//
//   hil-discovery-server --rig deploy/rigs/multi_host_udp.yaml            # server 0 at discovery_servers[0]
//   hil-discovery-server --rig R --set transport.discovery_servers=[10.0.0.5:11811]
//
// Why not Debian's fast-discovery-server: it knows none of the rig's types,
// and Fast DDS 2.9.1 crashes (SIGSEGV in TypeObjectFactory) building the
// DynamicType of a discovered type whose TypeObject holds a sequence of a
// struct (hil_idl::Health). This server registers every rig type first
// (types.h), then runs a plain SERVER participant (UDPv4 only, the GUID
// prefix clients expect for its id) until SIGINT/SIGTERM. Raw Fast DDS:
// hil::transport has no server role.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "hil/app/app.h"
#include "hil/rig/rig_config.h"
#include "types.h"

int main(int argc, char** argv) {
  CLI::App cli{
      "hil-discovery-server: the Fast DDS discovery server of a rig, at the address its rig file gives the clients "
      "(transport.discovery_servers[id])"};
  std::string rig_path;
  std::vector<std::string> sets;
  std::string name = "discovery_server";
  std::string log_level = "info";
  std::string listen;
  int id = 0;
  cli.add_option("--rig", rig_path, "rig file (YAML): transport.discovery_servers and domain_id")->required();
  cli.add_option("--set", sets, "override a rig key (repeatable)");
  cli.add_option("--name", name, "process name (log prefix)")->capture_default_str();
  cli.add_option("--log-level", log_level, hil::app::kLogLevels)->capture_default_str();
  cli.add_option("--id", id, "server id (its entry in transport.discovery_servers)")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  cli.add_option("--listen", listen, "ip:port to listen on (default: transport.discovery_servers[id])");
  CLI11_PARSE(cli, argc, argv);

  namespace dds = eprosima::fastdds::dds;
  namespace rtps = eprosima::fastrtps::rtps;
  dds::DomainParticipant* participant = nullptr;
  try {
    hil::app::setup_logging(name, log_level);
    hil::app::install_stop_handlers();
    const hil::rig::RigConfig rig = hil::rig::load_rig(rig_path, sets);
    if (listen.empty()) {
      const auto& servers = rig.transport.discovery_servers;
      if (static_cast<std::size_t>(id) >= servers.size()) {
        throw std::invalid_argument(rig.source + ": transport.discovery_servers has no entry " + std::to_string(id) +
                                    " (the rig's participants are no clients of server " + std::to_string(id) +
                                    "); give --listen ip:port");
      }
      listen = servers[static_cast<std::size_t>(id)];
    }
    const auto colon = listen.rfind(':');
    if (colon == std::string::npos) throw std::invalid_argument("--listen " + listen + ": expected ip:port");
    const std::string ip = listen.substr(0, colon);
    const int port = std::stoi(listen.substr(colon + 1));
    if (!rtps::IPLocator::isIPv4(ip) || port <= 0 || port > 65535) {
      throw std::invalid_argument("server address " + listen + ": expected IPv4:port");
    }

    hil::launch::register_types_now();
    dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
    pq.name("hil_discovery_server_" + std::to_string(id));
    auto& disc = pq.wire_protocol().builtin.discovery_config;
    disc.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
    if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(id, pq.wire_protocol().prefix)) {
      throw std::runtime_error("no default GUID prefix for server id " + std::to_string(id));
    }
    rtps::Locator_t loc;
    loc.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(loc, ip);
    loc.port = static_cast<std::uint32_t>(port);
    pq.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loc);
    pq.transport().use_builtin_transports = false;
    pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    participant = dds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<dds::DomainId_t>(rig.domain_id), pq);
    if (participant == nullptr) throw std::runtime_error("cannot create the server participant on " + listen);
    spdlog::info("discovery server {} listening on {} (UDPv4), rig '{}', domain {}", id, listen, rig.name,
                 rig.domain_id);
  } catch (const std::exception& e) {
    std::cerr << "hil-discovery-server: error:\n" << e.what() << "\n";
    return 2;
  }
  while (!hil::app::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  spdlog::info("stopped");
  return 0;
}
