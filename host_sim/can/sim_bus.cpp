#include "host_sim/can/sim_bus.hpp"

#include <limits>

#include "core/assert.hpp"

namespace gcmsc::hostsim {

using can::Frame;

namespace {
constexpr int kTecBusOff = 256;
constexpr std::uint32_t kErrorTailBits = 6 + 8 + 3;  // error flag, delimiter, intermission
constexpr int kMaxEventsPerAdvance = 1000000;        // bounds advanceTo(); ~1 s of full bus
// The index of the lowest set bit of m (m != 0): ports in index order, as arbitration scans them.
int lowestPort(std::uint32_t m) {
  return __builtin_ctz(m);
}
}  // namespace

// ---------------------------------------------------------------- SimPort
can::SendStatus SimPort::send(const Frame& frame) noexcept {
  if (bus_off_) {
    ++counters_.tx_rejected;
    return can::SendStatus::kBusOff;
  }
  if (!can::isWellFormed(frame)) {
    ++counters_.tx_rejected;
    return can::SendStatus::kBadFrame;
  }
  if (frame.isFd() && !bus_->fd_) {
    ++counters_.tx_rejected;
    return can::SendStatus::kFdDisabled;
  }
  if (tx_count_ >= kSimTxDepth) {
    ++counters_.tx_queue_full;
    return can::SendStatus::kQueueFull;
  }
  std::int64_t ready = bus_->now_;
  if (FaultRule* r = bus_->matchRule(FaultKind::kDelay, frame, index_)) {
    ready += r->delay_ns;
    bus_->consume(*r);
  }
  tx_[tx_count_++] = TxEntry{frame, ready};
  bus_->tx_ports_ |= 1u << index_;
  return can::SendStatus::kOk;
}

can::RecvStatus SimPort::receive(Frame& frame) noexcept {
  if (rx_count_ == 0) return can::RecvStatus::kNoFrame;
  frame = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1) % kSimRxDepth;
  --rx_count_;
  ++counters_.rx_frames;
  return can::RecvStatus::kFrame;
}

can::BusState SimPort::state() const noexcept {
  if (bus_off_) return can::BusState::kBusOff;
  if (tec_ >= 128) return can::BusState::kErrorPassive;
  if (tec_ >= 96) return can::BusState::kErrorWarning;
  return can::BusState::kErrorActive;
}

can::RestartStatus SimPort::restart() noexcept {
  if (!bus_off_) return can::RestartStatus::kNotBusOff;
  // The 128 x 11 recessive-bit recovery time is not modelled (1.4 ms at 1 Mbit/s).
  bus_off_ = false;
  tec_ = 0;
  ++counters_.restarts;
  return can::RestartStatus::kOk;
}

bool SimPort::setAcceptance(const std::uint32_t* ids, int n) noexcept {
  if (n < 0 || n > kSimMaxFilterIds || (n > 0 && ids == nullptr)) return false;
  for (int i = 0; i < n; ++i) filter_[i] = ids[i];
  n_filter_ = n;
  if (bus_ != nullptr) bus_->updateAcceptance(index_);
  return true;
}

bool SimPort::accepts(std::uint32_t id) const noexcept {
  if (n_filter_ == 0) return true;
  for (int i = 0; i < n_filter_; ++i) {
    if (filter_[i] == id) return true;
  }
  return false;
}

bool SimPort::fdEnabled() const noexcept {
  return bus_->fd_;
}

// ---------------------------------------------------------------- SimBus
SimBus::SimBus(int bus_index, can::timing::Bitrates rates, bool fd) noexcept
    : index_(bus_index), rates_(rates), fd_(fd) {
  for (int i = 0; i < kSimMaxPorts; ++i) {
    ports_[i].bus_ = this;
    ports_[i].index_ = i;
  }
  for (int i = 0; i < kSimMaxPorts; ++i) updateAcceptance(i);
  for (std::uint32_t n = 0; n <= can::kMaxFdLen; ++n) {
    frame_ns_[0][n] = can::timing::frameNs(n, false, false, rates_);
    frame_ns_[1][n] = can::timing::frameNs(n, true, false, rates_);
    frame_ns_[2][n] = can::timing::frameNs(n, true, true, rates_);
  }
}

void SimBus::updateAcceptance(int port) noexcept {
  const auto bit = static_cast<std::uint8_t>(1u << port);
  for (std::uint32_t id = 0; id <= can::kMaxStdId; ++id) {
    accept_[id] = ports_[port].accepts(id) ? static_cast<std::uint8_t>(accept_[id] | bit)
                                           : static_cast<std::uint8_t>(accept_[id] & ~bit);
  }
}

SimPort& SimBus::port(int i) noexcept {
  GCMSC_ASSERT(i >= 0 && i < kSimMaxPorts);
  return ports_[i];
}

std::int64_t SimBus::durationNs(const Frame& f) const noexcept {
  const bool brs = (f.flags & can::kFlagBrs) != 0;
  const std::uint32_t n = f.isFd() ? can::dlcToLen(can::lenToDlc(f.len)) : f.len;
  if (n > can::kMaxFdLen) {
    return can::timing::frameNs(n, f.isFd(), brs, rates_);  // not a well-formed frame
  }
  return frame_ns_[f.isFd() ? (brs ? 2 : 1) : 0][n];
}

bool SimBus::addFault(const FaultRule& r) noexcept {
  if (r.kind == FaultKind::kBusOff) {
    if (r.port < 0 || r.port >= kSimMaxPorts) return false;
    SimPort& p = ports_[r.port];
    if (!p.bus_off_) {
      p.bus_off_ = true;
      p.tec_ = kTecBusOff;
      p.tx_count_ = 0;
      tx_ports_ &= ~(1u << r.port);
      ++p.counters_.bus_off_events;
    }
    return true;
  }
  if (r.kind == FaultKind::kBabble && (r.port < 0 || r.port >= kSimMaxPorts)) return false;
  for (auto& slot : rules_) {
    if (slot.kind == FaultKind::kNone) {
      slot = r;
      if (r.kind != FaultKind::kNone) ++n_rules_;
      return true;
    }
  }
  return false;
}

std::int64_t SimBus::nextEventNs() const noexcept {
  if (busy_) return current_end_;
  std::int64_t t = std::numeric_limits<std::int64_t>::max();
  for (int i = 0; n_rules_ > 0 && i < kSimMaxFaultRules; ++i) {
    const FaultRule& r = rules_[i];
    if (r.kind == FaultKind::kBabble && !ports_[r.port].bus_off_) return idle_since_;
  }
  for (std::uint32_t m = tx_ports_; m != 0; m &= m - 1) {
    const SimPort& p = ports_[lowestPort(m)];
    for (int i = 0; i < p.tx_count_; ++i) {
      const std::int64_t r = p.tx_[i].ready_ns < idle_since_ ? idle_since_ : p.tx_[i].ready_ns;
      if (r < t) t = r;
    }
  }
  return t;
}

void SimBus::clearFaults() noexcept {
  for (auto& slot : rules_) slot = FaultRule{};
  n_rules_ = 0;
}

FaultRule* SimBus::matchRule(FaultKind k, const Frame& f, int port) noexcept {
  if (n_rules_ == 0) return nullptr;
  for (auto& r : rules_) {
    if (r.kind != k) continue;
    if (r.id != kAnyId && r.id != f.id) continue;
    if (r.port >= 0 && r.port != port) continue;
    return &r;
  }
  return nullptr;
}

void SimBus::consume(FaultRule& r) noexcept {
  if (r.count == 0) return;  // forever
  if (--r.count == 0) {
    r = FaultRule{};
    --n_rules_;
  }
}

void SimBus::resetStats() noexcept {
  stats_ = SimBusStats{};
  stats_start_ = now_;
}

bool SimBus::startNext(std::int64_t limit_ns) noexcept {
  // Earliest instant at or after idle_since_ when any frame is ready.
  bool any = false;
  std::int64_t t_arb = 0;
  const FaultRule* babble = nullptr;
  for (int i = 0; n_rules_ > 0 && i < kSimMaxFaultRules; ++i) {
    const FaultRule& r = rules_[i];
    if (r.kind == FaultKind::kBabble && !ports_[r.port].bus_off_) babble = &r;
  }
  for (std::uint32_t m = tx_ports_; m != 0; m &= m - 1) {
    const SimPort& p = ports_[lowestPort(m)];
    for (int i = 0; i < p.tx_count_; ++i) {
      const std::int64_t t = p.tx_[i].ready_ns < idle_since_ ? idle_since_ : p.tx_[i].ready_ns;
      if (!any || t < t_arb) t_arb = t;
      any = true;
    }
  }
  if (babble != nullptr) {
    t_arb = idle_since_;  // a babbling node always has a frame ready
    any = true;
  }
  if (!any || t_arb > limit_ns) return false;
  // Arbitration among the frames ready at t_arb: lowest identifier wins.
  int best_port = -1, best_slot = -1;
  std::uint32_t best_id = 0xFFFFFFFFu;
  for (std::uint32_t m = tx_ports_; m != 0; m &= m - 1) {
    const SimPort& p = ports_[lowestPort(m)];
    for (int i = 0; i < p.tx_count_; ++i) {
      if (p.tx_[i].ready_ns <= t_arb && p.tx_[i].frame.id < best_id) {
        best_id = p.tx_[i].frame.id;
        best_port = p.index_;
        best_slot = i;
      }
    }
  }
  current_babble_ = false;
  if (babble != nullptr && babble->id < best_id) {
    current_ = Frame{};
    current_.id = babble->id;
    current_.len = babble->babble_len;
    current_.flags = (fd_ && babble->babble_len > 8)
                         ? static_cast<std::uint8_t>(can::kFlagFd | can::kFlagBrs)
                         : std::uint8_t{0};
    current_port_ = babble->port;
    current_slot_ = -1;
    current_ready_ = t_arb;
    current_babble_ = true;
  } else {
    GCMSC_ASSERT(best_port >= 0);
    current_ = ports_[best_port].tx_[best_slot].frame;
    current_port_ = best_port;
    current_slot_ = best_slot;
    current_ready_ = ports_[best_port].tx_[best_slot].ready_ns;
  }
  current_error_ = false;
  current_drop_ = false;
  std::int64_t d = durationNs(current_);
  if (!current_babble_) {
    if (FaultRule* r = matchRule(FaultKind::kCorrupt, current_, current_port_)) {
      current_error_ = true;
      d += can::timing::bitsToNs(kErrorTailBits, rates_.nominal_bps);
      consume(*r);
    } else if (FaultRule* q = matchRule(FaultKind::kDrop, current_, current_port_)) {
      current_drop_ = true;
      consume(*q);
    }
  }
  busy_ = true;
  current_end_ = t_arb + d;
  stats_.busy_ns += d;
  return true;
}

void SimBus::finish() noexcept {
  busy_ = false;
  idle_since_ = current_end_;
  SimPort& sender = ports_[current_port_];
  if (current_error_) {
    ++stats_.error_frames;
    for (auto& p : ports_) ++p.counters_.error_frames;
    sender.tec_ += 8;
    if (sender.tec_ >= kTecBusOff) {
      sender.bus_off_ = true;
      sender.tx_count_ = 0;
      tx_ports_ &= ~(1u << current_port_);
      ++sender.counters_.bus_off_events;
    }
    return;  // the frame stays queued: automatic retransmission
  }
  if (current_babble_) {
    for (auto& r : rules_) {
      if (r.kind == FaultKind::kBabble && r.port == current_port_) {
        consume(r);
        break;
      }
    }
  } else {
    // Remove the frame from the sender's queue, keeping the others in order.
    for (int i = current_slot_; i + 1 < sender.tx_count_; ++i) sender.tx_[i] = sender.tx_[i + 1];
    if (--sender.tx_count_ == 0) tx_ports_ &= ~(1u << current_port_);
    if (sender.tec_ > 0) --sender.tec_;
  }
  ++sender.counters_.tx_frames;
  ++stats_.frames;
  Frame& f = current_;  // delivered as it is: the next frame on the wire replaces it
  f.timestamp_ns = current_end_;
  const std::int64_t lat = current_end_ - current_ready_;
  if (lat > stats_.worst_latency_ns[f.id]) stats_.worst_latency_ns[f.id] = lat;
  ++stats_.count[f.id];
  if (current_drop_) {
    ++stats_.dropped;
    return;
  }
  if (sink_ != nullptr) sink_->onFrame(index_, f);
  const std::uint32_t takers = accept_[f.id] & ~(1u << current_port_);
  for (std::uint32_t m = takers; m != 0; m &= m - 1) {
    SimPort& p = ports_[lowestPort(m)];
    if (p.bus_off_) continue;
    if (p.rx_count_ >= kSimRxDepth) {
      ++p.counters_.rx_overflow;
      continue;
    }
    p.rx_[(p.rx_head_ + p.rx_count_) % kSimRxDepth] = f;
    ++p.rx_count_;
  }
}

void SimBus::advanceTo(std::int64_t t_ns) noexcept {
  GCMSC_ASSERT(t_ns >= now_);
  for (int n = 0; n < kMaxEventsPerAdvance; ++n) {
    if (busy_) {
      if (current_end_ > t_ns) break;
      now_ = current_end_;
      finish();
    } else if (!startNext(t_ns)) {
      break;
    }
  }
  now_ = t_ns;
  if (!busy_ && idle_since_ < now_) idle_since_ = now_;
  stats_.window_ns = now_ - stats_start_;
}

}  // namespace gcmsc::hostsim
