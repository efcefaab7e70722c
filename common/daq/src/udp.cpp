#include "hil/daq/udp.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hil::daq {

UdpAddress UdpAddress::parse(const std::string& text, const std::string& what) {
  const auto colon = text.rfind(':');
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(what + " " + text + ": " + why + " (expected IPv4:port, e.g. 127.0.0.1:7600)");
  };
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) throw bad("no port");
  UdpAddress a;
  a.text = text;
  a.addr.sin_family = AF_INET;
  const std::string host = text.substr(0, colon);
  if (::inet_pton(AF_INET, host.c_str(), &a.addr.sin_addr) != 1) throw bad("not an IPv4 address");
  std::size_t used = 0;
  unsigned long port = 0;
  try {
    port = std::stoul(text.substr(colon + 1), &used);
  } catch (const std::exception&) {
    throw bad("port is not a number");
  }
  if (used != text.size() - colon - 1 || port == 0 || port > 65535) throw bad("port must be in 1..65535");
  a.addr.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

UdpSocket::UdpSocket(const UdpAddress& local, const UdpAddress& peer) : local_(local), peer_(peer) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  // Room for a burst (real-time mode: frames + truth at 1 kHz while the other side is busy).
  const int buf = 1 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local_.addr), sizeof local_.addr) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("UDP bind " + local_.text + ": " + std::strerror(err));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::send(std::span<const std::uint8_t> bytes) noexcept {
  const auto n = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer_.addr),
                          sizeof peer_.addr);
  if (n != static_cast<ssize_t>(bytes.size())) {
    ++send_failures_;
    return false;
  }
  return true;
}

std::ptrdiff_t UdpSocket::try_receive(std::span<std::uint8_t> buffer) noexcept {
  sockaddr_in from{};
  socklen_t from_len = sizeof from;
  const auto n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                            reinterpret_cast<sockaddr*>(&from), &from_len);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
  // Only the peer speaks on the link: anything else (another process on the
  // host, a forged datagram) is dropped before it is decoded.
  if (from_len != sizeof from || from.sin_family != AF_INET || from.sin_port != peer_.addr.sin_port ||
      from.sin_addr.s_addr != peer_.addr.sin_addr.s_addr) {
    ++foreign_datagrams_;
    return -3;
  }
  // MSG_TRUNC: n is the datagram's real size; one longer than the buffer
  // (no message of the protocol is) is discarded.
  if (static_cast<std::size_t>(n) > buffer.size()) return -2;
  return n;
}

std::ptrdiff_t UdpSocket::receive(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  // ppoll: sub-millisecond timeouts.
  timespec ts{static_cast<time_t>(timeout.count() / 1000000000), static_cast<long>(timeout.count() % 1000000000)};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r <= 0) return r == 0 || errno == EINTR ? 0 : -1;
  return try_receive(buffer);
}

}  // namespace hil::daq
