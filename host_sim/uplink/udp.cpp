// UDP transport of the uplink (see udp.hpp).
#include "host_sim/uplink/udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace gcmsc::uplink::host {

std::optional<sockaddr_in> parseAddress(const std::string& text, std::string& err) {
  std::string host = "127.0.0.1";
  std::string port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535) {
    err = "bad port in address '" + text + "' (want host:port, port 0..65535)";
    return std::nullopt;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(p));
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    err = "bad IPv4 address '" + host + "' (a dotted quad, e.g. 127.0.0.1)";
    return std::nullopt;
  }
  return a;
}

std::string toString(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(ntohs(a.sin_port));
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::open(const sockaddr_in& bind_addr, std::string& err) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    err = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&bind_addr), sizeof bind_addr) != 0) {
    err = "bind " + toString(bind_addr) + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  return true;
}

std::uint16_t UdpSocket::localPort() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return 0;
  return ntohs(a.sin_port);
}

bool UdpSocket::sendTo(const sockaddr_in& to, const std::uint8_t* data, std::size_t len) {
  const ssize_t n = ::sendto(fd_, data, len, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n != static_cast<ssize_t>(len)) {
    ++send_errors_;  // EAGAIN, ECONNREFUSED: a datagram lost like any other
    return false;
  }
  return true;
}

long UdpSocket::recvFrom(std::uint8_t* buf, std::size_t cap, sockaddr_in& from, double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  if (::poll(&p, 1, ms) <= 0) return -1;
  socklen_t n = sizeof from;
  const ssize_t r = ::recvfrom(fd_, buf, cap, 0, reinterpret_cast<sockaddr*>(&from), &n);
  return r < 0 ? -1 : static_cast<long>(r);
}

void UdpRemotePort::learn(std::uint8_t station, const sockaddr_in& from) {
  if (station < 1 || station > kMaxStations) return;
  addr_[station - 1] = from;
  // What the remote sent while this station's address was unknown: the replies to the very
  // frame that just authenticated (RemoteSite answers inside onDatagram, before the caller
  // can learn the address).
  auto& held = held_[station - 1];
  for (const auto& d : held) s_.sendTo(from, d.data(), d.size());
  held.clear();
}

void UdpRemotePort::send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) {
  if (dst < 1 || dst > kMaxStations) {
    ++unroutable_;
    return;
  }
  if (!addr_[dst - 1]) {
    auto& held = held_[dst - 1];
    if (held.size() >= kMaxHeld) {
      ++unroutable_;
      return;
    }
    held.emplace_back(data, data + len);
    return;
  }
  s_.sendTo(*addr_[dst - 1], data, len);
}

}  // namespace gcmsc::uplink::host
