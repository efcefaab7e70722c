#pragma once
/// @file udp.h
/// The one UDP socket each side of the DAQ link owns: bound to its own
/// address, sending to one peer. Set-up throws with the address in the
/// message; send / receive are real-time safe (no allocation, no throw).

#include <netinet/in.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace hil::daq {

/// An IPv4 "address:port" (e.g. "127.0.0.1:6600").
struct UdpAddress {
  std::string text;
  sockaddr_in addr{};

  /// @throws std::invalid_argument naming `what` (the option) and the text
  static UdpAddress parse(const std::string& text, const std::string& what);
};

class UdpSocket {
 public:
  /// Binds to `local` and sends to `peer`.
  /// @throws std::runtime_error naming the address on a socket / bind failure
  UdpSocket(const UdpAddress& local, const UdpAddress& peer);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Sends one datagram to the peer. @return false if the kernel refused it
  bool send(std::span<const std::uint8_t> bytes) noexcept;
  /// Waits up to `timeout` (0: poll) for one datagram.
  /// @return its size, 0 on timeout or interruption (EINTR), -1 on a socket
  ///         error, -2 for a datagram longer than `buffer` (discarded), -3
  ///         for a datagram from an address other than the peer's (dropped)
  std::ptrdiff_t receive(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout) noexcept;
  /// Receives one datagram if one is queued. @return as receive()
  std::ptrdiff_t try_receive(std::span<std::uint8_t> buffer) noexcept;

  int fd() const noexcept { return fd_; }
  const UdpAddress& local() const noexcept { return local_; }
  const UdpAddress& peer() const noexcept { return peer_; }
  std::uint64_t send_failures() const noexcept { return send_failures_; }
  /// Datagrams dropped because they came from another address than the peer's.
  std::uint64_t foreign_datagrams() const noexcept { return foreign_datagrams_; }

 private:
  int fd_ = -1;
  UdpAddress local_;
  UdpAddress peer_;
  std::uint64_t send_failures_ = 0;
  std::uint64_t foreign_datagrams_ = 0;
};

}  // namespace hil::daq
