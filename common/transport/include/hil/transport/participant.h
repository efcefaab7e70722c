#pragma once
/// @file participant.h
/// One DDS DomainParticipant of a rig process, with one Publisher and one
/// Subscriber, configured from YAML or code.
///
/// Lifecycle: construct (creates and enables everything, throws on any
/// failure naming what failed) -> create Writer/Reader on it -> destroy. The
/// destructor deletes every contained entity and the participant, which also
/// removes this process's files in /dev/shm (shared-memory transport and
/// data-sharing segments). Writers and readers keep the participant's core
/// alive, so destruction order between them cannot dangle; the DDS
/// participant is deleted when the Participant and its last endpoint are gone.
///
/// Not real-time: construction and destruction allocate, block and log.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hil/core/problems.h"
#include "hil/transport/discovery.h"

namespace YAML {
class Node;
}
namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantFactory;
class Publisher;
class Subscriber;
class Topic;
class TypeSupport;
}  // namespace eprosima::fastdds::dds

namespace hil::transport {

/// Which transports the participant uses.
enum class TransportKind : std::uint8_t {
  builtin,  ///< YAML "default": Fast DDS built-ins, shared memory + UDPv4
  udp,      ///< YAML "udp": UDPv4 only (use_builtin_transports = false); works on loopback
  shm,      ///< YAML "shm": shared memory only (one host)
};
std::string_view to_string(TransportKind v) noexcept;

/// Everything needed to create a participant. YAML:
///
///     domain_id: 0                     # 0..232
///     name: plant                      # participant name (also the process name in RigStatus)
///     profiles_file: deploy/profiles/shm.xml   # optional Fast DDS XML profiles file
///     profile: hil_shm                 # optional participant profile name in that file
///     transport: default               # default | udp | shm; absent: the profile's, else default
///     interfaces: [127.0.0.1]          # optional UDPv4 interface whitelist (IPv4 addresses)
///     initial_peers: [127.0.0.1]       # optional unicast discovery peers, "ip" or "ip:port"
///     initial_peers_range: 32          # participants per host a bare-ip peer is probed for (1..100)
///     discovery_servers: [127.0.0.1:11811]  # optional: be a discovery-server client; entry i = server id i
///     properties:                      # optional participant properties (e.g. DDS Security)
///       dds.sec.auth.plugin: builtin.PKI-DH
///
/// Unknown keys are errors. Order of application: profile (if any), then
/// transport/interfaces/initial peers/discovery servers/properties (if
/// given) on top of it, then name. The domain id is always this one, never
/// the profile's.
struct ParticipantConfig {
  std::uint32_t domain_id = 0;
  std::string name = "hil";
  std::string profiles_file;                 ///< empty: no XML file loaded
  std::string profile;                       ///< empty: factory default QoS (the file's default profile, if any)
  std::optional<TransportKind> transport;    ///< nullopt: as in the profile, built-ins without one
  std::vector<std::string> interfaces;       ///< UDPv4 interface whitelist; empty: every interface
  std::vector<std::string> initial_peers;    ///< "ip" or "ip:port"
  /// A bare-ip initial peer is probed on the ports of participant ids
  /// 0..range-1 (Fast DDS's maxInitialPeersRange, default 4 there: too few
  /// for a rig of 8 processes on one host, whose ids count up).
  std::uint32_t initial_peers_range = 32;
  std::vector<std::string> discovery_servers;  ///< "ip:port"; index = server id (fast-discovery-server -i)
  std::vector<std::pair<std::string, std::string>> properties;

  /// Every problem of the values, keys relative to the participant node.
  [[nodiscard]] Problems validate() const;

  /// Reads a participant map; appends every problem to `problems`, keys
  /// prefixed by `key_prefix`.
  static ParticipantConfig parse(const YAML::Node& node, Problems& problems, const std::string& key_prefix = "");

  /// @throws hil::ConfigError naming `where` and every problem.
  static ParticipantConfig from_yaml(const YAML::Node& node, const std::string& where,
                                     const std::string& key_prefix = "");
  /// @throws hil::ConfigError (also on a YAML syntax error)
  static ParticipantConfig from_yaml_string(const std::string& yaml, const std::string& where);
};

/// How a participant starts.
enum class StartMode : std::uint8_t {
  enabled,   ///< at once (the default)
  /// Not yet: create its readers and writers, then Participant::enable().
  /// No remote participant is discovered before, so a DiscoveryObserver
  /// given to enable() sees every one. (In either mode every rig type is
  /// registered before the participant exists: types.h.)
  disabled,
};

namespace detail {
class DiscoveryListener;  // src/discovery_listener.h

/// What a Participant and its endpoints share; deletes the DDS entities when
/// the last owner goes.
class ParticipantCore {
 public:
  ParticipantCore(const ParticipantConfig& config, StartMode start);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  eprosima::fastdds::dds::DomainParticipant* participant() const noexcept { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const noexcept { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const noexcept { return subscriber_; }
  const std::string& name() const noexcept { return name_; }
  std::uint32_t domain_id() const noexcept { return domain_id_; }
  /// False for transport `udp`: its endpoints must not use data sharing
  /// (a same-host shared-memory path independent of the transports).
  bool data_sharing_allowed() const noexcept { return data_sharing_allowed_; }

  /// Registers `type` (once per type name) and returns the topic `topic_name`
  /// (created once, shared by this participant's writers and readers).
  /// @throws std::runtime_error naming the topic and type
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name, const eprosima::fastdds::dds::TypeSupport& type);

  void enable(DiscoveryObserver* observer);
  void stop_discovery_reports() noexcept;

 private:
  void destroy() noexcept;

  std::unique_ptr<DiscoveryListener> discovery_;
  std::shared_ptr<eprosima::fastdds::dds::DomainParticipantFactory> factory_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::string name_;
  std::uint32_t domain_id_ = 0;
  bool data_sharing_allowed_ = true;
  std::mutex mutex_;
  std::unordered_map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};
}  // namespace detail

/// Process-wide, before any participant is created: whether Fast DDS
/// delivers between participants of this process directly (default: yes),
/// bypassing transports and data sharing. Tests and benchmarks that must
/// exercise the transport turn it off.
void set_intraprocess_delivery(bool enabled);

/// Owns one DomainParticipant (+ Publisher + Subscriber). Non-copyable,
/// movable.
class Participant {
 public:
  /// Creates the participant, enabled unless `start` is StartMode::disabled.
  /// @throws hil::ConfigError if `config.validate()` finds problems
  /// @throws std::runtime_error naming what failed (XML file, profile, participant, publisher, subscriber)
  explicit Participant(const ParticipantConfig& config, StartMode start = StartMode::enabled);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  const std::string& name() const noexcept { return core_->name(); }
  std::uint32_t domain_id() const noexcept { return core_->domain_id(); }

  /// Enables a participant started disabled (and the readers and writers
  /// created since); from then on `observer` (may be null) gets every
  /// discovery event on Fast DDS's threads, until stop_discovery_reports()
  /// or the participant's end. @throws std::runtime_error if DDS refuses
  void enable(DiscoveryObserver* observer) { core_->enable(observer); }
  /// No more discovery events (call before the observer goes).
  void stop_discovery_reports() noexcept { core_->stop_discovery_reports(); }
  /// This participant's GUID prefix (its own endpoints' GUIDs start with it).
  GuidPrefix prefix() const noexcept;

  /// Asserts liveliness of every writer with liveliness manual_by_participant.
  /// Real-time safe (no allocation). @return false if DDS refused
  bool assert_liveliness() noexcept;

  /// The underlying entities, for what this wrapper does not cover.
  eprosima::fastdds::dds::DomainParticipant* native() const noexcept { return core_->participant(); }

  const std::shared_ptr<detail::ParticipantCore>& core() const noexcept { return core_; }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace hil::transport
