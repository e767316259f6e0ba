// The uplink's datagram port on Linux: a non-blocking IPv4 UDP socket and the DatagramPort of
// each end, used by the card (gcmsc-board --uplink), the host's remote sites (gcmsc-sim --remote,
// gcmsc-uplink-remote) and the stations (gcmsc-umi, the card's test station). udp_port.cpp is the
// only file of the uplink with socket calls. No heap: fixed buffers, the caller owns every
// instance.
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>

#include "core/uplink/wire.hpp"

namespace gcmsc::uplink {

enum class AddressStatus : std::uint8_t {
  kOk,
  kBadPort,  ///< not a number in 0..65535
  kBadHost,  ///< not a dotted-quad IPv4 address
};

/// "host:port" or "port" (host 127.0.0.1) -> out. The port is checked before the host.
[[nodiscard]] AddressStatus parseAddress(const char* text, sockaddr_in& out) noexcept;
/// 127.0.0.1:port.
[[nodiscard]] sockaddr_in loopbackAddress(std::uint16_t port) noexcept;
/// "a.b.c.d:port" into buf (always terminated); kAddressTextSize holds any address.
inline constexpr std::size_t kAddressTextSize = 24;
void formatAddress(const sockaddr_in& a, char* buf, std::size_t n) noexcept;

enum class UdpStatus : std::uint8_t {
  kOk,
  kSocketFailed,  ///< socket(2) failed; error() holds its errno
  kBindFailed,    ///< bind(2) failed; error() holds its errno
  kAlreadyOpen,
};

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Binds a non-blocking socket (port 0: any free port). On failure errno and error() hold
  /// the failed call's error.
  [[nodiscard]] UdpStatus open(const sockaddr_in& bind_addr) noexcept;
  [[nodiscard]] int error() const noexcept { return error_; }
  /// The bound port (0 if not open).
  [[nodiscard]] std::uint16_t localPort() const noexcept;
  /// One datagram; false (counted in sendErrors()) if it did not go out whole: a full send
  /// buffer or an ICMP refusal loses a datagram like the link does.
  bool sendTo(const sockaddr_in& to, const std::uint8_t* data, std::size_t len) noexcept;
  /// One datagram into buf: its length, or -1 if none arrived. Waits up to timeout_s [s] for
  /// it (poll(2), rounded up to whole milliseconds); timeout_s <= 0 does not wait.
  long receive(std::uint8_t* buf, std::size_t cap, sockaddr_in& from, double timeout_s) noexcept;
  [[nodiscard]] std::uint32_t sendErrors() const noexcept { return send_errors_; }

 private:
  int fd_ = -1;
  int error_ = 0;
  std::uint32_t send_errors_ = 0;
};

/// A station's transport: everything goes to the remote's address.
class UdpStationPort final : public DatagramPort {
 public:
  UdpStationPort(UdpSocket& s, const sockaddr_in& remote) : s_(s), remote_(remote) {}
  void send(std::uint8_t, const std::uint8_t* data, std::size_t len) override {
    (void)s_.sendTo(remote_, data, len);
  }

 private:
  UdpSocket& s_;
  sockaddr_in remote_;
};

/// The remote's transport: a station's address is known once one of its frames authenticated
/// (learn()). Datagrams for a station whose address is not known yet are held (kHeld a station)
/// and sent when it is learned; beyond that, and for an unknown node, they are counted in
/// unroutable().
class UdpRemotePort final : public DatagramPort {
 public:
  static constexpr std::size_t kHeld = 4;
  explicit UdpRemotePort(UdpSocket& s) : s_(s) {}
  void learn(std::uint8_t station, const sockaddr_in& from) noexcept;
  /// After RemoteSite::onDatagram(data, len, ..., src) returned st for a datagram from `from`:
  /// learns the station's address (src != 0: it authenticated) or, for kStaleEpoch, where the
  /// station's kSession challenge goes (challengeTo).
  void received(DecodeStatus st, std::uint8_t src, const std::uint8_t* data, std::size_t len,
                const sockaddr_in& from) noexcept;
  /// The address an authentic frame of another epoch came from: the station's kSession
  /// challenge goes there (and only it: the learned address is not changed).
  void challengeTo(std::uint8_t station, const sockaddr_in& from) noexcept;
  void send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) override;
  [[nodiscard]] std::uint32_t unroutable() const noexcept { return unroutable_; }

 private:
  struct Held {
    std::uint16_t len = 0;
    std::uint8_t bytes[kMaxFrame];
  };
  UdpSocket& s_;
  sockaddr_in addr_[kMaxStations] = {};
  bool known_[kMaxStations] = {};
  sockaddr_in challenge_[kMaxStations] = {};
  bool challenge_known_[kMaxStations] = {};
  Held held_[kMaxStations][kHeld];
  std::size_t n_held_[kMaxStations] = {};
  std::uint32_t unroutable_ = 0;
};

}  // namespace gcmsc::uplink
