// The SocketCAN implementation of the bus port (Linux; the board build). The only file that
// includes Linux CAN headers is socketcan_bus.cpp (STYLE.md rules 2 and 11; Zephyr keeps its
// Linux CAN code in one adapter the same way).
//
// As can-utils does it: a non-blocking CAN_RAW socket, one CAN_RAW_FILTER entry per identifier
// the node consumes, CAN_RAW_ERR_FILTER for error frames (they update state() and the counters
// and are never returned by receive()), SO_RXQ_OVFL for the kernel's drop count, SO_TIMESTAMP
// for receive times, the interface MTU checked before CAN FD is switched on. EAGAIN means
// "no frame" / "queue full", not an error.
#pragma once

#include <cstdint>

#include "drivers/can/can_bus.hpp"

namespace gcmsc::can {

enum class OpenStatus : std::uint8_t {
  kOk,
  kBadName,  ///< empty or longer than IFNAMSIZ - 1
  kNoSuchInterface,
  kSocketFailed,    ///< no PF_CAN (kernel without CAN, e.g. the build host)
  kFdNotSupported,  ///< FD requested but the interface MTU is not CANFD_MTU
  kFilterFailed,
  kBindFailed,
  kAlreadyOpen,
};

struct SocketCanConfig {
  const char* ifname = "can0";
  bool fd = true;                             ///< enable CAN_RAW_FD_FRAMES (MTU must be 72)
  const std::uint32_t* filter_ids = nullptr;  ///< identifiers to receive; nullptr = all
  int n_filters = 0;
  bool recv_own_msgs = false;  ///< CAN_RAW_RECV_OWN_MSGS (tests)
  int rcvbuf_bytes = 0;        ///< SO_RCVBUF if > 0 (tests provoke overflow with it)
};

inline constexpr int kSocketCanMaxFilters = 64;
inline constexpr int kSocketCanMaxWait = 16;  ///< buses one waitReadable() call watches

class SocketCanBus final : public Bus {
 public:
  SocketCanBus() = default;
  ~SocketCanBus();
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  [[nodiscard]] OpenStatus open(const SocketCanConfig& cfg) noexcept;
  void close() noexcept;
  [[nodiscard]] bool isOpen() const noexcept { return fd_ >= 0; }

  [[nodiscard]] SendStatus send(const Frame& frame) noexcept override;
  [[nodiscard]] RecvStatus receive(Frame& frame) noexcept override;
  [[nodiscard]] BusState state() const noexcept override { return state_; }
  [[nodiscard]] const BusCounters& counters() const noexcept override { return counters_; }
  /// Asks the kernel to restart the controller (netlink IFLA_CAN_RESTART, as
  /// `ip link set canX type can restart`). vcan has no controller: kFailed there.
  [[nodiscard]] RestartStatus restart() noexcept override;
  [[nodiscard]] bool fdEnabled() const noexcept override { return fd_enabled_; }
  /// Blocks up to timeout_ms [ms] until one of buses[0, n) has a frame (or an error frame) to
  /// receive: poll(2) on their sockets, for a program that sleeps between bus events (a device
  /// emulator) instead of a fixed cycle. True if one has; false on timeout, on a signal, or for
  /// n outside 1..kSocketCanMaxWait. Closed buses are ignored.
  [[nodiscard]] static bool waitReadable(const SocketCanBus* const* buses, int n,
                                         int timeout_ms) noexcept;
  /// Last error-frame class bits (CAN_ERR_* of linux/can/error.h) for diagnostics.
  [[nodiscard]] std::uint32_t lastErrorClass() const noexcept { return last_err_class_; }

 private:
  void onErrorFrame(std::uint32_t can_id, const std::uint8_t* data) noexcept;
  int fd_ = -1;
  int ifindex_ = 0;
  bool fd_enabled_ = false;
  BusState state_ = BusState::kErrorActive;
  BusCounters counters_;
  std::uint32_t kernel_drops_ = 0;  ///< last SO_RXQ_OVFL value (cumulative in the kernel)
  std::uint32_t last_err_class_ = 0;
};

}  // namespace gcmsc::can
