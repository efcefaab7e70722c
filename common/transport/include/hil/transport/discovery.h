#pragma once
/// @file discovery.h
/// What DDS discovery tells a participant about the others, as plain
/// values (no Fast DDS type): each remote participant (its name, host and
/// process id from the properties Fast DDS announces) and each remote
/// writer and reader (topic, type, the QoS a monitor shows). A
/// DiscoveryObserver given to Participant::enable() receives them on Fast
/// DDS's discovery threads: it must be quick and do its own locking.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace hil::transport {

/// RTPS GUID: 12-byte participant prefix + 4-byte entity id.
using Guid = std::array<std::uint8_t, 16>;
using GuidPrefix = std::array<std::uint8_t, 12>;
GuidPrefix prefix_of(const Guid& guid) noexcept;

struct ParticipantEvent {
  enum class Kind : std::uint8_t { discovered, changed, removed, dropped };
  Kind kind = Kind::discovered;
  GuidPrefix prefix{};
  std::string name;       ///< the participant's name
  /// Its host: the announced physical_data.host, else the first UDPv4
  /// unicast locator, else "(shm)" (a shared-memory-only participant).
  std::string host;
  std::optional<std::int64_t> pid;  ///< the announced physical_data.process
};

struct EndpointEvent {
  bool writer = true;     ///< a DataWriter (else a DataReader)
  bool removed = false;   ///< it went away (the rest is then empty)
  Guid guid{};
  std::string topic;
  std::string type;
  std::optional<double> deadline_s;  ///< nullopt: none (infinite)
  std::optional<double> lease_s;     ///< liveliness lease; nullopt: infinite
  bool reliable = false;
};

class DiscoveryObserver {
 public:
  virtual ~DiscoveryObserver() = default;
  virtual void on_participant(const ParticipantEvent& event) = 0;
  virtual void on_endpoint(const EndpointEvent& event) = 0;
};

/// A reader's view of its writers' liveliness (DDS LivelinessChangedStatus).
struct LivelinessStatus {
  std::int32_t alive_count = 0;      ///< writers alive now
  std::int32_t not_alive_count = 0;  ///< writers matched but not alive now
  Guid last_writer{};                ///< the writer whose change came last
};

}  // namespace hil::transport
