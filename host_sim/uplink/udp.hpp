// UDP transport of the uplink on the host: non-blocking IPv4 datagram sockets and the
// DatagramPort implementations for a station (one remote address) and for the remote site
// (one address per station, learned only from frames that authenticated).
#pragma once

#include <netinet/in.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/uplink/wire.hpp"

namespace gcmsc::uplink::host {

/// "host:port" or "port" (host 127.0.0.1) -> address; nullopt and err on failure.
std::optional<sockaddr_in> parseAddress(const std::string& text, std::string& err);
std::string toString(const sockaddr_in& a);

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Binds a non-blocking socket (port 0: any free port). False and err on failure.
  bool open(const sockaddr_in& bind_addr, std::string& err);
  [[nodiscard]] std::uint16_t localPort() const;
  bool sendTo(const sockaddr_in& to, const std::uint8_t* data, std::size_t len);
  /// Waits up to timeout_s for one datagram; its length, or -1 if none arrived.
  long recvFrom(std::uint8_t* buf, std::size_t cap, sockaddr_in& from, double timeout_s);
  std::uint32_t sendErrors() const { return send_errors_; }

 private:
  int fd_ = -1;
  std::uint32_t send_errors_ = 0;
};

/// A station's transport: everything goes to the remote's address.
class UdpStationPort final : public DatagramPort {
 public:
  UdpStationPort(UdpSocket& s, const sockaddr_in& remote) : s_(s), remote_(remote) {}
  void send(std::uint8_t, const std::uint8_t* data, std::size_t len) override {
    s_.sendTo(remote_, data, len);
  }

 private:
  UdpSocket& s_;
  sockaddr_in remote_;
};

/// The remote's transport: a station's address is known once one of its frames authenticated.
/// Datagrams for a station whose address is not known yet are held (up to kMaxHeld) and sent
/// when it is learned, so the replies to a station's first frame are not lost.
class UdpRemotePort final : public DatagramPort {
 public:
  static constexpr std::size_t kMaxHeld = 16;
  explicit UdpRemotePort(UdpSocket& s) : s_(s) {}
  void learn(std::uint8_t station, const sockaddr_in& from);
  void send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) override;
  std::uint32_t unroutable() const { return unroutable_; }

 private:
  UdpSocket& s_;
  std::array<std::optional<sockaddr_in>, kMaxStations> addr_{};
  std::array<std::vector<std::vector<std::uint8_t>>, kMaxStations> held_{};
  std::uint32_t unroutable_ = 0;
};

}  // namespace gcmsc::uplink::host
