#include "board/firmware/loopback_can.hpp"

#include "core/assert.hpp"

namespace gcmsc::board {

can::SendStatus LoopbackCanPort::send(const can::Frame& frame) noexcept {
  if (frame.id > 0x7FFu || frame.len > 64 || (!frame.isFd() && frame.len > 8)) {
    ++counters_.tx_rejected;
    return can::SendStatus::kBadFrame;
  }
  ++counters_.tx_frames;
  if (net_ != nullptr) net_->broadcast(this, frame);
  return can::SendStatus::kOk;
}

can::RecvStatus LoopbackCanPort::receive(can::Frame& frame) noexcept {
  if (count_ == 0) return can::RecvStatus::kNoFrame;
  frame = ring_[head_];
  head_ = (head_ + 1) % kLoopbackRxFrames;
  --count_;
  ++counters_.rx_frames;
  return can::RecvStatus::kFrame;
}

void LoopbackCanPort::deliver(const can::Frame& f) noexcept {
  if (count_ == kLoopbackRxFrames) {
    ++counters_.rx_overflow;
    return;
  }
  ring_[(head_ + count_) % kLoopbackRxFrames] = f;
  ++count_;
}

LoopbackCanPort& LoopbackCanNet::port(int i) noexcept {
  GCMSC_ASSERT(i >= 0 && i < kLoopbackMaxPorts);
  ports_[i].net_ = this;
  return ports_[i];
}

void LoopbackCanNet::broadcast(const LoopbackCanPort* from, const can::Frame& f) noexcept {
  can::Frame g = f;
  g.timestamp_ns = now_ns_;
  for (LoopbackCanPort& p : ports_) {
    if (&p != from && p.net_ == this) p.deliver(g);
  }
}

}  // namespace gcmsc::board
