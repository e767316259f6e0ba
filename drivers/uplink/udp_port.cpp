// The uplink's datagram port on Linux (udp_port.hpp).
#include "drivers/uplink/udp_port.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gcmsc::uplink {

AddressStatus parseAddress(const char* text, sockaddr_in& out) noexcept {
  if (text == nullptr) return AddressStatus::kBadPort;
  const char* colon = std::strrchr(text, ':');
  const char* port = colon != nullptr ? colon + 1 : text;
  char* end = nullptr;
  const long p = std::strtol(port, &end, 10);
  if (*port == '\0' || *end != '\0' || p < 0 || p > 65535) return AddressStatus::kBadPort;
  char host[64] = "127.0.0.1";
  if (colon != nullptr) {
    const auto n = static_cast<std::size_t>(colon - text);
    if (n >= sizeof host) return AddressStatus::kBadHost;
    std::memcpy(host, text, n);
    host[n] = '\0';
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(p));
  if (inet_pton(AF_INET, host, &a.sin_addr) != 1) return AddressStatus::kBadHost;
  out = a;
  return AddressStatus::kOk;
}

sockaddr_in loopbackAddress(std::uint16_t port) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

void formatAddress(const sockaddr_in& a, char* buf, std::size_t n) noexcept {
  if (n == 0) return;
  char ip[INET_ADDRSTRLEN] = {0};
  (void)inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  (void)std::snprintf(buf, n, "%s:%u", ip, static_cast<unsigned>(ntohs(a.sin_port)));
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) (void)::close(fd_);
}

UdpStatus UdpSocket::open(const sockaddr_in& bind_addr) noexcept {
  if (fd_ >= 0) return UdpStatus::kAlreadyOpen;
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (s < 0) {
    error_ = errno;
    return UdpStatus::kSocketFailed;
  }
  if (::bind(s, reinterpret_cast<const sockaddr*>(&bind_addr), sizeof bind_addr) != 0) {
    error_ = errno;
    (void)::close(s);
    errno = error_;
    return UdpStatus::kBindFailed;
  }
  fd_ = s;
  error_ = 0;
  return UdpStatus::kOk;
}

std::uint16_t UdpSocket::localPort() const noexcept {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return 0;
  return ntohs(a.sin_port);
}

bool UdpSocket::sendTo(const sockaddr_in& to, const std::uint8_t* data, std::size_t len) noexcept {
  const ssize_t n = ::sendto(fd_, data, len, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n != static_cast<ssize_t>(len)) {
    ++send_errors_;
    return false;
  }
  return true;
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t cap, sockaddr_in& from,
                        double timeout_s) noexcept {
  if (timeout_s > 0) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::ceil(timeout_s * 1000.0))) <= 0) return -1;
  }
  socklen_t n = sizeof from;
  const ssize_t r = ::recvfrom(fd_, buf, cap, 0, reinterpret_cast<sockaddr*>(&from), &n);
  return r < 0 ? -1 : static_cast<long>(r);
}

void UdpRemotePort::learn(std::uint8_t station, const sockaddr_in& from) noexcept {
  if (station < 1 || station > kMaxStations) return;
  const std::size_t s = station - 1u;
  addr_[s] = from;
  known_[s] = true;
  for (std::size_t i = 0; i < n_held_[s]; ++i)
    (void)s_.sendTo(from, held_[s][i].bytes, held_[s][i].len);
  n_held_[s] = 0;
}

void UdpRemotePort::received(DecodeStatus st, std::uint8_t src, const std::uint8_t* data,
                             std::size_t len, const sockaddr_in& from) noexcept {
  if (src != 0) learn(src, from);
  std::uint8_t claimed = 0;
  if (st == DecodeStatus::kStaleEpoch && peekSource(data, len, claimed)) challengeTo(claimed, from);
}

void UdpRemotePort::challengeTo(std::uint8_t station, const sockaddr_in& from) noexcept {
  if (station < 1 || station > kMaxStations) return;
  challenge_[station - 1u] = from;
  challenge_known_[station - 1u] = true;
}

void UdpRemotePort::send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) {
  if (dst < 1 || dst > kMaxStations) {
    ++unroutable_;
    return;
  }
  const std::size_t s = dst - 1u;
  // A kSession challenge (the header's type byte) answers the frame it was made for.
  if (len > 3 && data[3] == static_cast<std::uint8_t>(MsgType::kSession)) {
    if (challenge_known_[s])
      (void)s_.sendTo(challenge_[s], data, len);
    else
      ++unroutable_;
    return;
  }
  if (known_[s]) {
    (void)s_.sendTo(addr_[s], data, len);
    return;
  }
  if (n_held_[s] >= kHeld || len > kMaxFrame) {
    ++unroutable_;
    return;
  }
  Held& h = held_[s][n_held_[s]++];
  h.len = static_cast<std::uint16_t>(len);
  std::memcpy(h.bytes, data, len);
}

}  // namespace gcmsc::uplink
