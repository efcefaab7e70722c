#include "hil/transport/participant.h"
#include "hil/transport/types.h"

#include <arpa/inet.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantFactoryQos.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>

#include "discovery_listener.h"
#include "yaml_util.h"

namespace hil::transport {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr std::array<std::pair<std::string_view, TransportKind>, 3> kTransport{{
    {"default", TransportKind::builtin},
    {"udp", TransportKind::udp},
    {"shm", TransportKind::shm},
}};

// Fast DDS derives its UDP ports from the domain id (7400 + 250 * id + ...);
// above 232 they leave the 16-bit range.
constexpr std::uint32_t kMaxDomainId = 232;

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

struct HostPort {
  std::string ip;
  std::uint32_t port = 0;  // 0: not given
};

/// "ip" (allow_bare) or "ip:port" -> HostPort; nullopt when malformed.
std::optional<HostPort> parse_host_port(const std::string& s, bool allow_bare) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos) {
    if (allow_bare && is_ipv4(s)) return HostPort{s, 0};
    return std::nullopt;
  }
  HostPort hp{s.substr(0, colon), 0};
  const std::string port = s.substr(colon + 1);
  unsigned long v = 0;
  const auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), v);
  if (ec != std::errc() || ptr != port.data() + port.size() || v == 0 || v > 65535 || !is_ipv4(hp.ip)) {
    return std::nullopt;
  }
  hp.port = static_cast<std::uint32_t>(v);
  return hp;
}

rtps::Locator_t udp_locator(const HostPort& hp) {
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(loc, hp.ip);
  loc.port = hp.port;
  return loc;
}

[[noreturn]] void fail(const ParticipantConfig& c, const std::string& what) {
  std::string msg = "hil::transport: participant '" + c.name + "' (domain " + std::to_string(c.domain_id);
  if (!c.profile.empty()) msg += ", profile '" + c.profile + "'";
  if (!c.profiles_file.empty()) msg += ", XML '" + c.profiles_file + "'";
  msg += "): " + what;
  spdlog::error("{}", msg);
  throw std::runtime_error(msg);
}

void apply_transports(const ParticipantConfig& c, dds::DomainParticipantQos& qos) {
  auto& t = qos.transport();
  const TransportKind kind = c.transport.value_or(TransportKind::builtin);
  if (!c.transport && !c.profiles_file.empty()) return;  // the XML file's own choice
  auto udp = [&] {
    auto d = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    d->interfaceWhiteList = c.interfaces;
    d->maxInitialPeersRange = c.initial_peers_range;
    return d;
  };
  switch (kind) {
    case TransportKind::builtin:
      if (c.interfaces.empty() && c.initial_peers.empty()) {
        t.user_transports.clear();
        t.use_builtin_transports = true;
      } else {
        // The built-ins take no whitelist or peers range: the same pair, spelled out.
        t.user_transports.clear();
        t.user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
        t.user_transports.push_back(udp());
        t.use_builtin_transports = false;
      }
      break;
    case TransportKind::udp:
      t.user_transports.clear();
      t.user_transports.push_back(udp());
      t.use_builtin_transports = false;
      break;
    case TransportKind::shm:
      t.user_transports.clear();
      t.user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
      t.use_builtin_transports = false;
      break;
  }
}

void apply_discovery(const ParticipantConfig& c, dds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  for (const auto& peer : c.initial_peers) {
    builtin.initialPeersList.push_back(udp_locator(*parse_host_port(peer, true)));
  }
  if (c.discovery_servers.empty()) return;
  auto& dc = builtin.discovery_config;
  dc.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  dc.m_DiscoveryServers.clear();
  for (std::size_t id = 0; id < c.discovery_servers.size(); ++id) {
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(static_cast<int>(id), server.guidPrefix)) {
      fail(c, "no default GUID prefix for discovery server id " + std::to_string(id));
    }
    server.metatrafficUnicastLocatorList.push_back(udp_locator(*parse_host_port(c.discovery_servers[id], false)));
    dc.m_DiscoveryServers.push_back(server);
  }
}

}  // namespace

std::string_view to_string(TransportKind v) noexcept {
  for (const auto& [name, value] : kTransport) {
    if (value == v) return name;
  }
  return "?";
}

// ---------------------------------------------------------------- config --

Problems ParticipantConfig::validate() const {
  Problems p;
  if (domain_id > kMaxDomainId) {
    p.push_back({"domain_id", std::to_string(domain_id), "must be in [0, " + std::to_string(kMaxDomainId) + "]"});
  }
  if (name.empty()) p.push_back({"name", "", "must not be empty"});
  if (name.size() > 64) p.push_back({"name", name, "must be at most 64 characters (ProcessName)"});
  if (!profile.empty() && profiles_file.empty()) {
    p.push_back({"profile", profile, "needs profiles_file (the XML file that defines it)"});
  }
  if (!profiles_file.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(profiles_file, ec)) {
      p.push_back({"profiles_file", profiles_file, "is not a readable file"});
    }
  }
  for (std::size_t i = 0; i < interfaces.size(); ++i) {
    if (!is_ipv4(interfaces[i])) {
      p.push_back({"interfaces[" + std::to_string(i) + "]", interfaces[i], "must be an IPv4 address"});
    }
  }
  if (!interfaces.empty() && !transport && !profiles_file.empty()) {
    p.push_back({"interfaces", interfaces.front(),
                 "need an explicit transport (default or udp) when an XML profile chooses the transports"});
  }
  if (!interfaces.empty() && transport == TransportKind::shm) {
    p.push_back({"interfaces", std::to_string(interfaces.size()) + " entries", "apply to UDP; transport is shm"});
  }
  if (initial_peers_range < 1 || initial_peers_range > 100) {
    p.push_back({"initial_peers_range", std::to_string(initial_peers_range), "must be in [1, 100]"});
  }
  for (std::size_t i = 0; i < initial_peers.size(); ++i) {
    if (!parse_host_port(initial_peers[i], true)) {
      p.push_back({"initial_peers[" + std::to_string(i) + "]", initial_peers[i],
                   "must be an IPv4 address or ip:port"});
    }
  }
  for (std::size_t i = 0; i < discovery_servers.size(); ++i) {
    if (!parse_host_port(discovery_servers[i], false)) {
      p.push_back({"discovery_servers[" + std::to_string(i) + "]", discovery_servers[i],
                   "must be ip:port of a fast-discovery-server"});
    }
  }
  if (!discovery_servers.empty() && transport == TransportKind::shm) {
    p.push_back({"discovery_servers", discovery_servers.front(), "need UDP; transport is shm"});
  }
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].first.empty()) {
      p.push_back({"properties[" + std::to_string(i) + "]", properties[i].second, "property name must not be empty"});
    }
  }
  return p;
}

ParticipantConfig ParticipantConfig::parse(const YAML::Node& node, Problems& problems, const std::string& k) {
  ParticipantConfig c;
  if (!node.IsDefined() || node.IsNull()) return c;
  if (!node.IsMap()) {
    problems.push_back({detail::node_key(k, "participant"), detail::node_text(node), "must be a map"});
    return c;
  }
  detail::check_unknown_keys(node,
                             {"domain_id", "name", "profiles_file", "profile", "transport", "interfaces",
                              "initial_peers", "initial_peers_range", "discovery_servers", "properties"},
                             k, problems);
  if (const auto n = node["domain_id"]) {
    detail::read_int<std::uint32_t>(n, k + "domain_id", 0, kMaxDomainId, c.domain_id, problems);
  }
  if (const auto n = node["name"]) detail::read_string(n, k + "name", c.name, problems);
  if (const auto n = node["profiles_file"]) detail::read_string(n, k + "profiles_file", c.profiles_file, problems);
  if (const auto n = node["profile"]) detail::read_string(n, k + "profile", c.profile, problems);
  if (const auto n = node["transport"]) {
    TransportKind t = TransportKind::builtin;
    if (detail::read_enum(n, k + "transport", kTransport, t, problems)) c.transport = t;
  }
  if (const auto n = node["interfaces"]) detail::read_string_list(n, k + "interfaces", c.interfaces, problems);
  if (const auto n = node["initial_peers"]) detail::read_string_list(n, k + "initial_peers", c.initial_peers, problems);
  if (const auto n = node["initial_peers_range"]) {
    detail::read_int<std::uint32_t>(n, k + "initial_peers_range", 1, 100, c.initial_peers_range, problems);
  }
  if (const auto n = node["discovery_servers"]) {
    detail::read_string_list(n, k + "discovery_servers", c.discovery_servers, problems);
  }
  if (const auto n = node["properties"]) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string name = kv.first.Scalar();
        if (kv.second.IsScalar()) {
          c.properties.emplace_back(name, kv.second.Scalar());
        } else {
          problems.push_back({k + "properties." + name, detail::node_text(kv.second), "must be a string"});
        }
      }
    } else {
      problems.push_back({k + "properties", detail::node_text(n), "must be a map of name: value"});
    }
  }
  for (auto& p : c.validate()) {
    const std::string key = k + p.key;
    bool already = false;
    for (const auto& e : problems) already = already || e.key == key;
    if (!already) problems.push_back({key, std::move(p.value), std::move(p.why)});
  }
  return c;
}

ParticipantConfig ParticipantConfig::from_yaml(const YAML::Node& node, const std::string& where,
                                               const std::string& key_prefix) {
  Problems problems;
  ParticipantConfig c = parse(node, problems, key_prefix);
  throw_if_any(problems, where);
  return c;
}

ParticipantConfig ParticipantConfig::from_yaml_string(const std::string& yaml, const std::string& where) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(Problems{{"<yaml>", "", e.what()}}, where);
  }
  return from_yaml(node, where);
}

// ------------------------------------------------------------------ core --

namespace detail {

ParticipantCore::ParticipantCore(const ParticipantConfig& c, StartMode start)
    : name_(c.name), domain_id_(c.domain_id), data_sharing_allowed_(c.transport != TransportKind::udp) {
  throw_if_any(c.validate(), "participant '" + c.name + "'");
  register_rig_type_objects();  // before discovery can start (types.h)
  factory_ = dds::DomainParticipantFactory::get_shared_instance();
  if (!factory_) fail(c, "no DomainParticipantFactory");

  if (!c.profiles_file.empty() && factory_->load_XML_profiles_file(c.profiles_file) != ReturnCode_t::RETCODE_OK) {
    fail(c, "cannot load XML profiles file '" + c.profiles_file + "' (malformed? Fast DDS logs the parse error)");
  }
  dds::DomainParticipantQos qos = factory_->get_default_participant_qos();
  if (!c.profile.empty() && factory_->get_participant_qos_from_profile(c.profile, qos) != ReturnCode_t::RETCODE_OK) {
    fail(c, "no participant profile '" + c.profile + "' in '" + c.profiles_file + "'");
  }
  qos.name(eprosima::fastrtps::string_255(c.name));
  apply_transports(c, qos);
  apply_discovery(c, qos);
  for (const auto& [key, value] : c.properties) {
    qos.properties().properties().emplace_back(key, value);
  }

  // The factory's autoenable flag is process-wide: turned off for one
  // participant only, under a lock every participant's creation takes, so
  // one created at the same moment on another thread is not disabled too.
  static std::mutex factory_qos_mutex;
  std::lock_guard<std::mutex> factory_lock(factory_qos_mutex);
  if (start == StartMode::disabled) {
    // Its publisher, subscriber and endpoints follow it.
    dds::DomainParticipantFactoryQos saved;
    factory_->get_qos(saved);
    dds::DomainParticipantFactoryQos off = saved;
    off.entity_factory().autoenable_created_entities = false;
    factory_->set_qos(off);
    participant_ = factory_->create_participant(c.domain_id, qos, nullptr, dds::StatusMask::none());
    factory_->set_qos(saved);
  } else {
    participant_ = factory_->create_participant(c.domain_id, qos, nullptr, dds::StatusMask::none());
  }
  if (participant_ == nullptr) {
    fail(c, "DomainParticipantFactory::create_participant failed (transport '" +
                std::string(to_string(c.transport.value_or(TransportKind::builtin))) +
                "'; Fast DDS logs the reason)");
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT, nullptr, dds::StatusMask::none());
  if (publisher_ == nullptr) {
    destroy();
    fail(c, "create_publisher failed");
  }
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT, nullptr, dds::StatusMask::none());
  if (subscriber_ == nullptr) {
    destroy();
    fail(c, "create_subscriber failed");
  }
  spdlog::debug("hil::transport: participant '{}' created on domain {} (transport {})", name_, domain_id_,
                c.transport ? to_string(*c.transport) : std::string_view(c.profile.empty() ? "default" : "profile"));
}

ParticipantCore::~ParticipantCore() { destroy(); }

void ParticipantCore::destroy() noexcept {
  if (participant_ == nullptr) return;
  stop_discovery_reports();
  // Endpoints are gone (they own a reference to this core); what remains is
  // the publisher, the subscriber and the topics.
  if (participant_->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    spdlog::error("hil::transport: participant '{}': delete_contained_entities failed", name_);
  }
  if (factory_->delete_participant(participant_) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("hil::transport: participant '{}': delete_participant failed", name_);
  }
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

dds::Topic* ParticipantCore::topic(const std::string& topic_name, const dds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    dds::TypeSupport copy(type);
    if (copy.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("hil::transport: participant '" + name_ + "': cannot register type '" + type_name + "'");
    }
  }
  if (const auto it = topics_.find(topic_name); it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw std::runtime_error("hil::transport: participant '" + name_ + "': topic '" + topic_name +
                               "' already exists with type '" + it->second->get_type_name() + "', not '" +
                               type_name + "'");
    }
    return it->second;
  }
  dds::Topic* t = participant_->create_topic(topic_name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) {
    throw std::runtime_error("hil::transport: participant '" + name_ + "': cannot create topic '" + topic_name +
                             "' of type '" + type_name + "'");
  }
  topics_.emplace(topic_name, t);
  return t;
}

}  // namespace detail

// ----------------------------------------------------------- participant --

void set_intraprocess_delivery(bool enabled) {
  eprosima::fastrtps::LibrarySettingsAttributes att =
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
  att.intraprocess_delivery = enabled ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
}

Participant::Participant(const ParticipantConfig& config, StartMode start)
    : core_(std::make_shared<detail::ParticipantCore>(config, start)) {}

GuidPrefix Participant::prefix() const noexcept {
  GuidPrefix p{};
  const rtps::GuidPrefix_t& g = core_->participant()->guid().guidPrefix;
  std::memcpy(p.data(), g.value, p.size());
  return p;
}

Participant::~Participant() = default;

bool Participant::assert_liveliness() noexcept {
  return core_ && core_->participant()->assert_liveliness() == ReturnCode_t::RETCODE_OK;
}

}  // namespace hil::transport
