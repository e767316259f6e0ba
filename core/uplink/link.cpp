// Reliable, authenticated link endpoint (see link.hpp).
#include "core/uplink/link.hpp"

#include <cmath>
#include <cstring>

#include "core/assert.hpp"

namespace gcmsc::uplink {

Link::Link(std::uint8_t self, std::uint8_t peer, const MacPort& mac, const LinkConfig& cfg,
           std::uint64_t first_packet, std::uint64_t epoch)
    : self_(self),
      peer_(peer),
      mac_(mac),
      cfg_(cfg),
      next_packet_(first_packet),
      epoch_(epoch),
      session_first_packet_(first_packet) {
  GCMSC_ASSERT(first_packet > 0);
  GCMSC_ASSERT(self != peer);
  GCMSC_ASSERT(self != kRemote || epoch != 0);
}

void Link::transmit(MsgType t, std::uint32_t seq, const std::uint8_t* payload, std::size_t len,
                    double now, DatagramPort& port) {
  Header h;
  h.type = t;
  h.src = self_;
  h.dst = peer_;
  h.payload_len = static_cast<std::uint16_t>(len);
  h.packet = next_packet_++;
  h.seq = seq;
  h.ack = contiguous_;
  h.sack = sackBits();
  h.epoch = epoch_;
  const std::size_t n = encodeFrame(h, payload, mac_, frame_.data(), frame_.size());
  GCMSC_ASSERT(n > 0);  // lengths were checked by the callers
  port.send(peer_, frame_.data(), n);
  ++counters_.tx_frames;
  last_tx_any_ = now;
  ack_pending_ = false;  // every frame carries the ack
}

SendStatus Link::sendReliable(MsgType t, const std::uint8_t* payload, std::size_t len, double now,
                              DatagramPort& port) {
  if (!reliableType(t)) return SendStatus::kNotReliable;
  if (len > kMaxPayload) return SendStatus::kTooLarge;
  if (windowFull()) return SendStatus::kWindowFull;
  const std::uint32_t seq = next_seq_++;
  TxSlot& s = tx_[seq % kWindow];
  GCMSC_ASSERT(!s.used);
  s.used = true;
  s.type = t;
  s.seq = seq;
  s.len = static_cast<std::uint16_t>(len);
  if (len > 0) std::memcpy(s.payload.data(), payload, len);
  s.tx_count = 1;
  s.first_tx = now;
  s.last_tx = now;
  ++counters_.tx_reliable;
  transmit(t, seq, s.payload.data(), len, now, port);
  return SendStatus::kOk;
}

SendStatus Link::sendUnreliable(MsgType t, const std::uint8_t* payload, std::size_t len, double now,
                                DatagramPort& port) {
  if (reliableType(t)) return SendStatus::kNotReliable;
  if (len > kMaxPayload) return SendStatus::kTooLarge;
  transmit(t, 0, payload, len, now, port);
  return SendStatus::kOk;
}

std::uint32_t Link::unacked() const {
  std::uint32_t n = 0;
  for (const TxSlot& s : tx_) n += s.used ? 1u : 0u;
  return n;
}

bool Link::windowFull() const {
  if (next_seq_ > peer_acked_ + kWindow) return true;
  return tx_[next_seq_ % kWindow].used;
}

void Link::release(TxSlot& s, double now) {
  s.used = false;
  if (s.tx_count != 1) return;  // Karn: an ack of a retransmitted message is ambiguous
  const double r = now - s.first_tx;
  if (!have_rtt_) {
    srtt_ = r;
    rttvar_ = r / 2;
    have_rtt_ = true;
  } else {
    rttvar_ = 0.75 * rttvar_ + 0.25 * std::fabs(srtt_ - r);
    srtt_ = 0.875 * srtt_ + 0.125 * r;
  }
}

double Link::rto() const {
  if (!have_rtt_) return cfg_.rto;
  const double v = 1.25 * srtt_ + 4.0 * rttvar_;
  return v < cfg_.min_rto ? cfg_.min_rto : (v > cfg_.max_rto ? cfg_.max_rto : v);
}

void Link::onAck(std::uint32_t ack, std::uint32_t sack, double now) {
  // A correct peer never acknowledges what was not sent yet; such an ack is ignored.
  if (ack >= next_seq_) return;
  if (ack > peer_acked_) peer_acked_ = ack;
  for (TxSlot& s : tx_) {
    if (!s.used) continue;
    if (s.seq <= peer_acked_) {
      release(s, now);
      continue;
    }
    const std::uint32_t off = s.seq - ack;  // >= 1
    if (off >= 2 && off - 2 < 32 && ((sack >> (off - 2)) & 1u)) release(s, now);
  }
}

std::uint32_t Link::sackBits() const {
  std::uint32_t bits = 0;
  for (std::uint32_t i = 0; i < 32; ++i) {
    const std::uint32_t seq = contiguous_ + 2 + i;
    if (seq > released_ + kWindow) break;
    const RxSlot& s = rx_[seq % kWindow];
    if (s.used && s.msg.header.seq == seq) bits |= 1u << i;
  }
  return bits;
}

DecodeStatus Link::onDatagram(const std::uint8_t* data, std::size_t len, double now, Message& out,
                              bool& got_unreliable) {
  got_unreliable = false;
  DecodeStatus st = decodeFrame(data, len, self_, peer_, mac_, epoch_, replay_, out);
  if (st == DecodeStatus::kStaleEpoch) st = onStale(out, now);
  if (st == DecodeStatus::kOk && out.header.type == MsgType::kSession) {
    // The current epoch's challenge (a copy, or one answering an earlier frame): heard, no more.
    heard_ = true;
    last_rx_ = now;
  } else if (st == DecodeStatus::kOk) {
    heard_ = true;
    last_rx_ = now;
    onAck(out.header.ack, out.header.sack, now);
    if (!reliableType(out.header.type)) {
      got_unreliable = out.header.type == MsgType::kStatus;
    } else {
      const std::uint32_t seq = out.header.seq;
      ack_pending_ = true;
      ack_due_ = now + cfg_.ack_delay;
      RxSlot& s = rx_[seq % kWindow];
      if (seq <= contiguous_ || (s.used && s.msg.header.seq == seq)) {
        st = DecodeStatus::kDuplicate;
      } else if (seq > released_ + kWindow) {
        st = DecodeStatus::kSeqOutOfWindow;
      } else {
        s.used = true;
        s.msg.header = out.header;
        std::memcpy(s.msg.payload.data(), out.payload.data(), out.header.payload_len);
        for (std::uint32_t i = 0; i < kWindow; ++i) {
          const std::uint32_t next = contiguous_ + 1;
          const RxSlot& n = rx_[next % kWindow];
          if (!(n.used && n.msg.header.seq == next)) break;
          contiguous_ = next;
        }
      }
    }
  }
  counters_.rx.count(st);
  return st;
}

// An authentic frame of another epoch. The remote: owe the station a challenge. A station: a
// kSession frame answering one of its own current packets gives the remote's current epoch.
DecodeStatus Link::onStale(const Message& m, double now) {
  if (self_ == kRemote) {
    if (heard_ && m.header.packet > replay_.highest()) endPeerSession(m.header.packet);
    challenge_due_ = true;
    challenge_packet_ = m.header.packet;
    return DecodeStatus::kStaleEpoch;
  }
  if (m.header.type != MsgType::kSession) return DecodeStatus::kStaleEpoch;
  ByteReader r(m.payload.data(), kSessionPayloadSize);
  const std::uint64_t answered = r.u64();
  if (answered < session_first_packet_ || answered >= next_packet_)
    return DecodeStatus::kStaleEpoch;  // an old challenge replayed
  adopt(m.header.epoch, now);
  replay_.mark(m.header.packet);
  return DecodeStatus::kOk;
}

void Link::adopt(std::uint64_t epoch, double now) {
  const bool restart = epoch_ != 0;
  epoch_ = epoch;
  session_first_packet_ = next_packet_;
  replay_ = ReplayWindow{};
  heard_ = true;
  last_rx_ = now;
  if (!restart) {
    // Nothing was accepted under epoch 0: the remote's stream starts at 1, and everything
    // outstanding goes again at once.
    contiguous_ = 0;
    released_ = 0;
    for (RxSlot& r : rx_) r.used = false;
    ack_pending_ = false;
    for (TxSlot& t : tx_) t.last_tx = -1e300;
    return;
  }
  ++restarts_;
  clearStreams();
}

// Both streams start again empty (seq 1 each way); what was unacknowledged is dropped.
void Link::clearStreams() {
  contiguous_ = 0;
  released_ = 0;
  for (RxSlot& r : rx_) r.used = false;
  ack_pending_ = false;
  for (TxSlot& t : tx_) {
    if (t.used) ++dropped_at_restart_;
    t.used = false;
  }
  next_seq_ = 1;
  peer_acked_ = 0;
}

// The remote's side: the station runs again (packet: the next run's first frame). Its old session
// ends here: nothing of it is delivered, acknowledged or accepted any more.
void Link::endPeerSession(std::uint64_t packet) {
  ++peer_restarts_;
  clearStreams();
  replay_.sealUpTo(packet);
  heard_ = false;
}

bool Link::sendChallenge(double now, DatagramPort& port) {
  if (!challenge_due_) return false;
  challenge_due_ = false;
  std::uint8_t p[kSessionPayloadSize];
  ByteWriter w(p, sizeof p);
  w.u64(challenge_packet_);
  transmit(MsgType::kSession, 0, p, sizeof p, now, port);
  return true;
}

bool Link::peekDelivered(MsgType& type) const {
  if (released_ >= contiguous_) return false;
  const std::uint32_t seq = released_ + 1;
  const RxSlot& s = rx_[seq % kWindow];
  GCMSC_ASSERT(s.used && s.msg.header.seq == seq);
  type = s.msg.header.type;
  return true;
}

bool Link::popDelivered(Message& out) {
  if (released_ >= contiguous_) return false;
  const std::uint32_t seq = released_ + 1;
  RxSlot& s = rx_[seq % kWindow];
  GCMSC_ASSERT(s.used && s.msg.header.seq == seq);
  out.header = s.msg.header;
  std::memcpy(out.payload.data(), s.msg.payload.data(), s.msg.header.payload_len);
  s.used = false;
  released_ = seq;
  ++counters_.delivered;
  return true;
}

std::size_t Link::poll(double now, DatagramPort& port, std::size_t max_frames) {
  std::size_t sent = 0;
  const double timeout = rto();
  for (std::uint32_t i = 0; i < kWindow && sent < max_frames; ++i) {
    const std::uint32_t seq = peer_acked_ + 1 + i;
    if (seq >= next_seq_) break;
    TxSlot& s = tx_[seq % kWindow];
    if (!s.used || s.seq != seq || now - s.last_tx < timeout) continue;
    s.last_tx = now;
    if (s.tx_count < 0xFFFF) ++s.tx_count;
    ++counters_.retransmissions;
    transmit(s.type, s.seq, s.payload.data(), s.len, now, port);
    ++sent;
  }
  if (sent < max_frames && ack_pending_ && now >= ack_due_) {
    ++counters_.acks_sent;
    transmit(MsgType::kAck, 0, nullptr, 0, now, port);
    ++sent;
  }
  if (sent < max_frames && now - last_tx_any_ >= cfg_.heartbeat_period) {
    ++counters_.heartbeats_sent;
    transmit(MsgType::kHeartbeat, 0, nullptr, 0, now, port);
    ++sent;
  }
  return sent;
}

bool Link::alive(double now) const {
  return heard_ && now - last_rx_ <= cfg_.link_timeout;
}

}  // namespace gcmsc::uplink
