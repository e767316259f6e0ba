// The firmware's CAN port on the MPS2 AN500: that board (and qemu's mps2-an500) has no CAN
// controller, so the port the executive's tasks talk through (drivers/can/can_bus.hpp, the same
// can::Bus the card's SocketCanBus implements) is implemented here by an in-memory loopback
// network: every frame a port sends is delivered to every other port on the same network, each
// port with a fixed receive ring (a full ring drops and counts rx_overflow, as a controller's
// FIFO would). This is the seam where a controller driver goes on a card MCU that has one (an
// M_CAN/FDCAN: send -> TX buffer, receive <- RX FIFO, bus state <- PSR/ECR); none is written.
// No heap, no OS, bounded loops.
#pragma once

#include <cstdint>

#include "drivers/can/can_bus.hpp"

namespace gcmsc::board {

inline constexpr int kLoopbackMaxPorts = 8;   ///< ports per loopback network
inline constexpr int kLoopbackRxFrames = 32;  ///< receive ring per port

class LoopbackCanNet;

class LoopbackCanPort final : public can::Bus {
 public:
  [[nodiscard]] can::SendStatus send(const can::Frame& frame) noexcept override;
  [[nodiscard]] can::RecvStatus receive(can::Frame& frame) noexcept override;
  [[nodiscard]] can::BusState state() const noexcept override {
    return can::BusState::kErrorActive;
  }
  [[nodiscard]] const can::BusCounters& counters() const noexcept override { return counters_; }
  [[nodiscard]] can::RestartStatus restart() noexcept override {
    return can::RestartStatus::kNotBusOff;
  }
  [[nodiscard]] bool fdEnabled() const noexcept override { return true; }

 private:
  friend class LoopbackCanNet;
  void deliver(const can::Frame& f) noexcept;
  LoopbackCanNet* net_ = nullptr;
  can::Frame ring_[kLoopbackRxFrames];
  int head_ = 0;
  int count_ = 0;
  can::BusCounters counters_;
};

class LoopbackCanNet {
 public:
  /// Port i of this network (0 <= i < kLoopbackMaxPorts).
  LoopbackCanPort& port(int i) noexcept;
  /// Timestamp written into delivered frames [ns] (the network has no clock of its own).
  void setTime(std::int64_t t_ns) noexcept { now_ns_ = t_ns; }

 private:
  friend class LoopbackCanPort;
  void broadcast(const LoopbackCanPort* from, const can::Frame& f) noexcept;
  LoopbackCanPort ports_[kLoopbackMaxPorts];
  std::int64_t now_ns_ = 0;
};

}  // namespace gcmsc::board
