// The uplink wire format (docs/uplink.md): one authenticated frame per UDP datagram.
//
//   offset size field
//        0    2 magic 'G' 'U'
//        2    1 version (kVersion)
//        3    1 type (MsgType)
//        4    1 src node (kRemote, kStation1, kStation2)
//        5    1 dst node
//        6    2 payload length n
//        8    8 packet number: fresh and strictly increasing per sender, for every datagram
//               including retransmissions (replay window)
//       16    4 stream seq: reliable messages 1, 2, 3 ... per direction; 0 for unreliable ones
//       20    4 ack: highest reliable seq of the reverse stream received in order
//       24    4 sack: bit i set = reverse-stream seq ack+2+i received (selective ack)
//       28    8 epoch: the remote's session epoch (random, fresh every start of the remote). A
//               remote -> station frame carries the remote's; a station -> remote frame the
//               one the station learned from the remote's kSession challenge (0 before that).
//               Bound into the MAC: a frame of an earlier epoch is rejected (kStaleEpoch).
//       36    n payload (layouts in messages.hpp)
//     36+n   32 MAC: HMAC-SHA512-256 (libsodium crypto_auth) over bytes [0, 36+n)
// Every integer and double is little-endian; doubles are IEEE 754 binary64 bit patterns.
//
// Core rules: no heap, no clock (time arrives as a parameter), the MAC through MacPort.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/enum_names.hpp"

namespace gcmsc::uplink {

inline constexpr std::uint8_t kMagic0 = 0x47;  // 'G'
inline constexpr std::uint8_t kMagic1 = 0x55;  // 'U'
inline constexpr std::uint8_t kVersion = 2;
inline constexpr std::size_t kHeaderSize = 36;
inline constexpr std::size_t kMacSize = 32;  ///< crypto_auth_BYTES
inline constexpr std::size_t kKeySize = 32;  ///< crypto_auth_KEYBYTES
/// Largest payload (a start command with a full parameter set is ~1.9 kB).
inline constexpr std::size_t kMaxPayload = 2048;
inline constexpr std::size_t kMaxFrame = kHeaderSize + kMaxPayload + kMacSize;
/// kSession's payload: u64, the packet number of the station frame it answers.
inline constexpr std::size_t kSessionPayloadSize = 8;
/// Packet numbers older than the highest seen by this many are rejected (kTooOld).
inline constexpr std::uint64_t kReplayWindow = 64;

/// Node ids. The remote site is 0; the two local sites (ground, space station) are 1 and 2.
inline constexpr std::uint8_t kRemote = 0;
inline constexpr std::uint8_t kStation1 = 1;
inline constexpr std::uint8_t kStation2 = 2;
inline constexpr int kMaxStations = 2;

/// Message types with their wire values and stable names.
#define GCMSC_MSG_TYPES(X)                                                                        \
  /* local site -> remote site, reliable */                                                       \
  X(kStart, 1, "start") /* start a primitive now (remote idle, queue empty); clears a hold */     \
  X(kQueue, 2, "queue") /* append a primitive to the queue */                                     \
  /* operator stop of the running primitive; flush the queue; hold */                             \
  X(kStop, 3, "stop")                                                                             \
  /* abort the running primitive (kAborted); flush the queue; hold */                             \
  X(kAbort, 4, "abort")                                                                           \
  X(kStatusRequest, 5, "status_request")       /* answer with one status report now */            \
  X(kAuthorityRequest, 6, "authority_request") /* ask for control authority */                    \
  /* give it up, optionally handing it over to the other station */                               \
  X(kAuthorityRelease, 7, "authority_release")                                                    \
  /* a gripper command: open, close to a force limit, move to a width (remote idle) */            \
  X(kGripper, 8, "gripper")                                                                       \
  /* remote site -> local site */                                                                 \
  /* reliable: accepted or refused (with its code) for every command */                           \
  X(kCommandReply, 16, "command_reply")                                                           \
  /* reliable: how a queued primitive ended (or that it was flushed) */                           \
  X(kResult, 17, "result")                                                                        \
  X(kStatus, 18, "status") /* unreliable, decimated status report */                              \
  /* reliable: who holds control authority now, and why it changed */                             \
  X(kAuthority, 19, "authority")                                                                  \
  /* reliable: how a gripper command ended */                                                     \
  X(kGripperResult, 20, "gripper_result")                                                         \
  /* both directions, unreliable */                                                               \
  X(kHeartbeat, 32, "heartbeat") /* keeps the link alive when there is nothing else to send */    \
  X(kAck, 33, "ack")             /* carries ack/sack only */                                      \
  /* remote -> local site, unreliable: the remote's epoch, answering a station frame of */        \
  /* another epoch; payload u64: that frame's packet number (the station's proof of freshness) */ \
  X(kSession, 34, "session")

enum class MsgType : std::uint8_t { GCMSC_MSG_TYPES(GCMSC_ENUMERATOR_AT) };
GCMSC_ENUM_NAMES_AT(MsgType, GCMSC_MSG_TYPES)

/// Is t a known type? Which direction may send it? Is it carried by the reliable stream?
[[nodiscard]] constexpr bool knownType(std::uint8_t t) {
  return enumDeclared<MsgType>(t);
}
[[nodiscard]] bool stationToRemote(MsgType t);
[[nodiscard]] bool remoteToStation(MsgType t);
[[nodiscard]] bool reliableType(MsgType t);

/// Why a datagram was rejected, one reason each; every one is counted (DecodeCounters).
/// Nothing rejected is ever executed.
#define GCMSC_DECODE_STATUSES(X)                                                                 \
  X(kOk, "ok")                                                                                   \
  X(kTooShort, "too_short") /* shorter than header + MAC */                                      \
  X(kTooLong, "too_long")   /* longer than kMaxFrame */                                          \
  X(kBadMagic, "bad_magic")                                                                      \
  X(kBadVersion, "bad_version")                                                                  \
  /* payload length field disagrees with the datagram size */                                    \
  X(kLengthMismatch, "length_mismatch")                                                          \
  /* src is not a node this endpoint talks to (no key for it) */                                 \
  X(kUnknownSource, "unknown_source")                                                            \
  X(kBadMac, "bad_mac")   /* forged or corrupted */                                              \
  X(kBadType, "bad_type") /* unknown message type */                                             \
  /* type not allowed from this src (e.g. a station sending kResult) */                          \
  X(kWrongDirection, "wrong_direction")                                                          \
  X(kWrongDestination, "wrong_destination") /* dst is not this endpoint */                       \
  X(kBadSeq, "bad_seq") /* reliable type with seq 0, or unreliable with seq != 0 */              \
  /* authentic, but of another session epoch (an earlier run of the remote, or a replay) */      \
  X(kStaleEpoch, "stale_epoch")                                                                  \
  X(kZeroPacket, "zero_packet") /* packet number 0 is reserved */                                \
  X(kReplayed, "replayed")      /* packet number already seen (replay or network duplicate) */   \
  X(kTooOld, "too_old")         /* packet number below the replay window */                      \
  X(kBadPayload, "bad_payload") /* payload length or content wrong for its type */               \
  X(kSeqOutOfWindow, "seq_out_of_window") /* reliable seq beyond what the receiver can buffer */ \
  /* reliable message already received (a retransmission): re-acked, not run */                  \
  X(kDuplicate, "duplicate")

/// kCount is the number of statuses (array sizes), not a status.
enum class DecodeStatus : std::uint8_t { GCMSC_DECODE_STATUSES(GCMSC_ENUMERATOR) kCount };
GCMSC_ENUM_NAMES(DecodeStatus, GCMSC_DECODE_STATUSES)

struct DecodeCounters {
  std::array<std::uint32_t, static_cast<std::size_t>(DecodeStatus::kCount)> by_status{};
  void count(DecodeStatus s) { ++by_status[static_cast<std::size_t>(s)]; }
  [[nodiscard]] std::uint32_t operator[](DecodeStatus s) const {
    return by_status[static_cast<std::size_t>(s)];
  }
  [[nodiscard]] std::uint32_t rejected() const;  ///< everything except kOk
};

struct Header {
  MsgType type = MsgType::kHeartbeat;
  std::uint8_t src = 0;
  std::uint8_t dst = 0;
  std::uint16_t payload_len = 0;
  std::uint64_t packet = 0;
  std::uint32_t seq = 0;
  std::uint32_t ack = 0;
  std::uint32_t sack = 0;
  std::uint64_t epoch = 0;
};

/// A received or queued message: header plus its payload bytes.
struct Message {
  Header header;
  std::array<std::uint8_t, kMaxPayload> payload{};
  [[nodiscard]] std::size_t size() const { return header.payload_len; }
};

/// The keyed MAC, implemented per target (Linux: libsodium crypto_auth, drivers/uplink).
/// One instance per peer key.
class MacPort {
 public:
  /// mac <- MAC_key(data[0, len))
  virtual void compute(const std::uint8_t* data, std::size_t len,
                       std::uint8_t mac[kMacSize]) const = 0;
  /// Constant-time comparison of mac with MAC_key(data[0, len)).
  [[nodiscard]] virtual bool verify(const std::uint8_t* data, std::size_t len,
                                    const std::uint8_t mac[kMacSize]) const = 0;

 protected:
  ~MacPort() = default;
};

/// Sends one datagram to node dst (the transport knows the address).
class DatagramPort {
 public:
  virtual void send(std::uint8_t dst, const std::uint8_t* data, std::size_t len) = 0;

 protected:
  ~DatagramPort() = default;
};

/// Sliding-bitmap replay window over packet numbers (RFC 4303 style, 64 wide).
class ReplayWindow {
 public:
  [[nodiscard]] DecodeStatus check(std::uint64_t packet) const;
  /// Records packet as seen; call only after check() returned kOk and the MAC verified.
  void mark(std::uint64_t packet);
  /// Rejects every packet number up to and including packet from now on (a peer restarted:
  /// nothing sent before packet may be accepted any more).
  void sealUpTo(std::uint64_t packet) {
    highest_ = packet;
    bits_ = ~std::uint64_t{0};
  }
  [[nodiscard]] std::uint64_t highest() const { return highest_; }

 private:
  std::uint64_t highest_ = 0;
  std::uint64_t bits_ = 0;  ///< bit i: packet highest_ - i seen
};

// ---- little-endian byte access (bounds checked by the callers' lengths) ----
class ByteWriter {
 public:
  ByteWriter(std::uint8_t* buf, std::size_t cap) : buf_(buf), cap_(cap) {}
  void u8(std::uint8_t v);
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void f64(double v);
  void i8(std::int8_t v) { u8(static_cast<std::uint8_t>(v)); }
  /// False once anything did not fit (the writes after that are dropped).
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t size() const { return pos_; }

 private:
  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

class ByteReader {
 public:
  ByteReader(const std::uint8_t* buf, std::size_t len) : buf_(buf), len_(len) {}
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::uint64_t u64();
  double f64();
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  /// 0 or 1, anything else marks the reader bad.
  bool boolean();
  /// False once a read ran past the end or a value was out of its domain.
  [[nodiscard]] bool ok() const { return ok_; }
  void fail() { ok_ = false; }
  [[nodiscard]] bool atEnd() const { return pos_ == len_; }
  [[nodiscard]] std::size_t remaining() const { return len_ - pos_; }

 private:
  const std::uint8_t* buf_;
  std::size_t len_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// Writes header + payload + MAC into out (capacity cap). Returns the frame size, 0 if the
/// payload is too large or out too small (a programmer error upstream; nothing is sent).
[[nodiscard]] std::size_t encodeFrame(const Header& h, const std::uint8_t* payload,
                                      const MacPort& mac, std::uint8_t* out, std::size_t cap);

/// Reads the unauthenticated src byte, to pick the peer's key; false if too short.
[[nodiscard]] bool peekSource(const std::uint8_t* data, std::size_t len, std::uint8_t& src);

/// Structural and cryptographic checks of one datagram addressed to `self` from the peer whose
/// key is `mac` and id `peer`, the session epoch (`epoch`), then the replay window (checked,
/// and marked on success). On kOk, out holds header and payload; on kStaleEpoch (authentic, of
/// another epoch, the replay window untouched) out holds the header. Stream-level checks
/// (kDuplicate, kSeqOutOfWindow) and payload contents are the caller's (Link, messages.hpp).
[[nodiscard]] DecodeStatus decodeFrame(const std::uint8_t* data, std::size_t len, std::uint8_t self,
                                       std::uint8_t peer, const MacPort& mac, std::uint64_t epoch,
                                       ReplayWindow& replay, Message& out);

}  // namespace gcmsc::uplink
