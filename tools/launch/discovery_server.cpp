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
// struct (hil_idl::Health). This one is hil::transport::DiscoveryServer
// (every rig type registered first), until SIGINT/SIGTERM.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "hil/app/app.h"
#include "hil/rig/rig_config.h"
#include "hil/transport/discovery_server.h"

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

  std::unique_ptr<hil::transport::DiscoveryServer> server;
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
    server = std::make_unique<hil::transport::DiscoveryServer>(rig.domain_id, id, listen);
    spdlog::info("discovery server {} listening on {} (UDPv4), rig '{}', domain {}", id, listen, rig.name,
                 rig.domain_id);
  } catch (const std::exception& e) {
    std::cerr << "hil-discovery-server: error:\n" << e.what() << "\n";
    return 2;
  }
  while (!hil::app::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.reset();
  spdlog::info("stopped");
  return 0;
}
