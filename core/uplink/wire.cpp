// Frame codec, replay window and little-endian byte access of the uplink (see wire.hpp).
#include "core/uplink/wire.hpp"

#include <cstring>

namespace gcmsc::uplink {

bool stationToRemote(MsgType t) {
  const auto v = static_cast<std::uint8_t>(t);
  return (v >= 1 && v <= 8) || t == MsgType::kHeartbeat || t == MsgType::kAck;
}

bool remoteToStation(MsgType t) {
  const auto v = static_cast<std::uint8_t>(t);
  return (v >= 16 && v <= 20) || t == MsgType::kHeartbeat || t == MsgType::kAck ||
         t == MsgType::kSession;
}

bool reliableType(MsgType t) {
  return t != MsgType::kStatus && t != MsgType::kHeartbeat && t != MsgType::kAck &&
         t != MsgType::kSession;
}

std::uint32_t DecodeCounters::rejected() const {
  std::uint32_t n = 0;
  for (std::size_t i = 1; i < by_status.size(); ++i) n += by_status[i];
  return n;
}

// ---- replay window ----
DecodeStatus ReplayWindow::check(std::uint64_t packet) const {
  if (packet == 0) return DecodeStatus::kZeroPacket;
  if (packet > highest_) return DecodeStatus::kOk;
  const std::uint64_t back = highest_ - packet;
  if (back >= kReplayWindow) return DecodeStatus::kTooOld;
  if ((bits_ >> back) & 1u) return DecodeStatus::kReplayed;
  return DecodeStatus::kOk;
}

void ReplayWindow::mark(std::uint64_t packet) {
  if (packet > highest_) {
    const std::uint64_t shift = packet - highest_;
    bits_ = shift >= kReplayWindow ? 0 : (bits_ << shift);
    bits_ |= 1u;
    highest_ = packet;
  } else {
    const std::uint64_t back = highest_ - packet;
    if (back < kReplayWindow) bits_ |= (std::uint64_t{1} << back);
  }
}

// ---- bytes ----
void ByteWriter::u8(std::uint8_t v) {
  if (!ok_ || pos_ >= cap_) {
    ok_ = false;
    return;
  }
  buf_[pos_++] = v;
}
void ByteWriter::u16(std::uint16_t v) {
  for (int i = 0; i < 2; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}
void ByteWriter::u32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}
void ByteWriter::u64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}
void ByteWriter::f64(double v) {
  std::uint64_t bits = 0;
  static_assert(sizeof bits == sizeof v, "binary64");
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

std::uint8_t ByteReader::u8() {
  if (!ok_ || pos_ >= len_) {
    ok_ = false;
    return 0;
  }
  return buf_[pos_++];
}
std::uint16_t ByteReader::u16() {
  std::uint16_t v = 0;
  for (int i = 0; i < 2; ++i) v = static_cast<std::uint16_t>(v | (std::uint16_t{u8()} << (8 * i)));
  return v;
}
std::uint32_t ByteReader::u32() {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{u8()} << (8 * i);
  return v;
}
std::uint64_t ByteReader::u64() {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{u8()} << (8 * i);
  return v;
}
double ByteReader::f64() {
  const std::uint64_t bits = u64();
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
bool ByteReader::boolean() {
  const std::uint8_t v = u8();
  if (v > 1) ok_ = false;
  return v == 1;
}

// ---- frames ----
std::size_t encodeFrame(const Header& h, const std::uint8_t* payload, const MacPort& mac,
                        std::uint8_t* out, std::size_t cap) {
  const std::size_t n = h.payload_len;
  if (n > kMaxPayload || cap < kHeaderSize + n + kMacSize) return 0;
  ByteWriter w(out, cap);
  w.u8(kMagic0);
  w.u8(kMagic1);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(h.type));
  w.u8(h.src);
  w.u8(h.dst);
  w.u16(h.payload_len);
  w.u64(h.packet);
  w.u32(h.seq);
  w.u32(h.ack);
  w.u32(h.sack);
  w.u64(h.epoch);
  if (!w.ok() || w.size() != kHeaderSize) return 0;
  if (n > 0) std::memcpy(out + kHeaderSize, payload, n);
  mac.compute(out, kHeaderSize + n, out + kHeaderSize + n);
  return kHeaderSize + n + kMacSize;
}

bool peekSource(const std::uint8_t* data, std::size_t len, std::uint8_t& src) {
  if (len < kHeaderSize) return false;
  src = data[4];
  return true;
}

DecodeStatus decodeFrame(const std::uint8_t* data, std::size_t len, std::uint8_t self,
                         std::uint8_t peer, const MacPort& mac, std::uint64_t epoch,
                         ReplayWindow& replay, Message& out) {
  if (len < kHeaderSize + kMacSize) return DecodeStatus::kTooShort;
  if (len > kMaxFrame) return DecodeStatus::kTooLong;
  ByteReader r(data, kHeaderSize);
  const std::uint8_t m0 = r.u8();
  const std::uint8_t m1 = r.u8();
  if (m0 != kMagic0 || m1 != kMagic1) return DecodeStatus::kBadMagic;
  if (r.u8() != kVersion) return DecodeStatus::kBadVersion;
  const std::uint8_t type = r.u8();
  const std::uint8_t src = r.u8();
  const std::uint8_t dst = r.u8();
  const std::uint16_t n = r.u16();
  if (std::size_t{n} + kHeaderSize + kMacSize != len) return DecodeStatus::kLengthMismatch;
  if (src != peer) return DecodeStatus::kUnknownSource;
  // Authenticate before interpreting anything else: a forged frame changes no state.
  if (!mac.verify(data, kHeaderSize + n, data + kHeaderSize + n)) return DecodeStatus::kBadMac;
  if (!knownType(type)) return DecodeStatus::kBadType;
  const auto t = static_cast<MsgType>(type);
  const bool from_remote = src == kRemote;
  if (from_remote ? !remoteToStation(t) : !stationToRemote(t)) {
    return DecodeStatus::kWrongDirection;
  }
  if (dst != self) return DecodeStatus::kWrongDestination;
  Header h;
  h.type = t;
  h.src = src;
  h.dst = dst;
  h.payload_len = n;
  h.packet = r.u64();
  h.seq = r.u32();
  h.ack = r.u32();
  h.sack = r.u32();
  h.epoch = r.u64();
  if (!r.ok()) return DecodeStatus::kTooShort;  // cannot happen: length checked above
  if (reliableType(t) ? h.seq == 0 : h.seq != 0) return DecodeStatus::kBadSeq;
  if ((t == MsgType::kHeartbeat || t == MsgType::kAck) && n != 0) return DecodeStatus::kBadPayload;
  if (t == MsgType::kSession && n != kSessionPayloadSize) return DecodeStatus::kBadPayload;
  if (n > kMaxPayload) return DecodeStatus::kTooLong;  // cannot happen: len <= kMaxFrame
  if (h.epoch != epoch) {
    out.header = h;
    if (n > 0) std::memcpy(out.payload.data(), data + kHeaderSize, n);
    return DecodeStatus::kStaleEpoch;
  }
  const DecodeStatus rs = replay.check(h.packet);
  if (rs != DecodeStatus::kOk) return rs;
  replay.mark(h.packet);
  out.header = h;
  if (n > 0) std::memcpy(out.payload.data(), data + kHeaderSize, n);
  return DecodeStatus::kOk;
}

}  // namespace gcmsc::uplink
