// A test network of can::Bus ports: a frame one port sends reaches every other port at once,
// stamped with the network's time; a port can be put bus-off. Fixed rings, for unit tests.
#pragma once

#include <cstdint>

#include "drivers/can/can_bus.hpp"

namespace gcmsc::test {

class FakeCanNet;

class FakeCanPort final : public can::Bus {
 public:
  static constexpr int kRing = 64;
  [[nodiscard]] can::SendStatus send(const can::Frame& f) noexcept override;
  [[nodiscard]] can::RecvStatus receive(can::Frame& f) noexcept override {
    if (count_ == 0) return can::RecvStatus::kNoFrame;
    f = ring_[head_];
    head_ = (head_ + 1) % kRing;
    --count_;
    ++counters_.rx_frames;
    return can::RecvStatus::kFrame;
  }
  [[nodiscard]] can::BusState state() const noexcept override { return state_; }
  [[nodiscard]] const can::BusCounters& counters() const noexcept override { return counters_; }
  [[nodiscard]] can::RestartStatus restart() noexcept override {
    return can::RestartStatus::kNotBusOff;
  }
  [[nodiscard]] bool fdEnabled() const noexcept override { return true; }
  void deliver(const can::Frame& f) noexcept {
    if (count_ == kRing) {
      ++counters_.rx_overflow;
      return;
    }
    ring_[(head_ + count_) % kRing] = f;
    ++count_;
  }
  can::BusState state_ = can::BusState::kErrorActive;
  FakeCanNet* net_ = nullptr;

 private:
  can::Frame ring_[kRing];
  int head_ = 0;
  int count_ = 0;
  can::BusCounters counters_;
};

class FakeCanNet {
 public:
  static constexpr int kPorts = 4;
  FakeCanNet() noexcept {
    for (auto& p : ports_) p.net_ = this;
  }
  FakeCanPort& port(int i) noexcept { return ports_[i]; }
  void broadcast(const FakeCanPort* from, const can::Frame& f) noexcept {
    can::Frame g = f;
    g.timestamp_ns = now_ns;
    for (auto& p : ports_)
      if (&p != from) p.deliver(g);
  }
  std::int64_t now_ns = 0;

 private:
  FakeCanPort ports_[kPorts];
};

inline can::SendStatus FakeCanPort::send(const can::Frame& f) noexcept {
  if (state_ == can::BusState::kBusOff) return can::SendStatus::kBusOff;
  ++counters_.tx_frames;
  net_->broadcast(this, f);
  return can::SendStatus::kOk;
}

}  // namespace gcmsc::test
