// One end of an authenticated, sequenced, reliable link to one peer (docs/uplink.md, "Delivery").
//
// Exactly-once, in-order delivery of the reliable stream over a datagram transport that loses,
// duplicates, reorders and delays:
//  * the sender keeps every unacknowledged message in a static slot and retransmits it every
//    `rto` seconds with a fresh packet number until the peer acknowledges it (cumulative ack +
//    32-bit selective ack in every frame's header); at most kWindow messages are outstanding;
//  * the receiver buffers out-of-order messages (up to kWindow ahead), releases them strictly in
//    sequence (popDelivered) and drops anything already received (kDuplicate, re-acked);
//  * every accepted frame passed the MAC and the replay window first.
// Sessions (docs/uplink.md, "Sessions"): every frame carries the remote's epoch, bound into the
// MAC. The remote's links have its own epoch, fixed; a station frame of another epoch is
// rejected (kStaleEpoch) and answered, at the next sendChallenge(), by a kSession frame with
// the remote's epoch and the rejected frame's packet number. A station's link starts with epoch
// 0 and adopts the epoch of a kSession frame that answers one of its own packets sent since its
// last adoption (a replayed challenge answers an older one): on the first adoption what it sent
// goes out again under the adopted epoch (nobody accepted it), on a later one (the remote
// restarted) its streams start again empty: what was unacknowledged is dropped, and the
// caller (the station) decides what to send again (restarts()).
// A station restart (docs/uplink.md, "A station restarted"): the remote's link, in session
// with a station, gets an authentic frame of another epoch whose packet number is above every
// one it accepted from that station: only a later run of the station sends one (a station's
// packet numbers only grow; a replay carries an old one). The link ends the old station session
// at once: both streams start again empty, the replay window is sealed up to that packet, and
// the link counts as not heard (alive() false) until the next session's first frame, so the
// remote's link-loss rule stops what the old session supervised (peerRestarts()).
// Link loss: alive() is false when no authenticated frame arrived for `link_timeout` seconds.
// No heap, no clock: `now` [s] is a parameter of every call, from any monotonic time base.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/uplink/wire.hpp"

namespace gcmsc::uplink {

struct LinkConfig {
  /// Retransmission timeout before the first round-trip sample [s] (> the 8 s orbit round trip).
  /// Afterwards rto = clamp(1.25 srtt + 4 rttvar, min_rto, max_rto) from acks of messages sent
  /// once (Karn's rule; RFC 6298 smoothing).
  double rto = 10.0;
  double min_rto = 0.2;           ///< [s]
  double max_rto = 60.0;          ///< [s]
  double ack_delay = 0.0;         ///< a pure kAck waits this long for a frame to ride on [s]
  double heartbeat_period = 1.0;  ///< a kHeartbeat is sent after this long without any tx [s]
  double link_timeout = 20.0;     ///< no authenticated rx for this long = link lost [s]
};

#define GCMSC_SEND_STATUSES(X)                                                                  \
  X(kOk, "ok")                                                                                  \
  /* kWindow messages unacknowledged: send again later, nothing was sent */                     \
  X(kWindowFull, "window_full")                                                                 \
  X(kTooLarge, "too_large") /* payload longer than kMaxPayload (a programmer error upstream) */ \
  X(kNotReliable, "not_reliable") /* sendReliable with an unreliable type, or the reverse */

enum class SendStatus : std::uint8_t { GCMSC_SEND_STATUSES(GCMSC_ENUMERATOR) };
GCMSC_ENUM_NAMES(SendStatus, GCMSC_SEND_STATUSES)

struct LinkCounters {
  DecodeCounters rx;              ///< every received frame by outcome
  std::uint32_t tx_frames = 0;    ///< datagrams sent
  std::uint32_t tx_reliable = 0;  ///< reliable messages queued (first transmissions)
  std::uint32_t retransmissions = 0;
  std::uint32_t acks_sent = 0;  ///< pure kAck frames
  std::uint32_t heartbeats_sent = 0;
  std::uint32_t delivered = 0;  ///< reliable messages released in order
};

class Link {
 public:
  static constexpr std::uint32_t kWindow = 16;

  /// @param self this endpoint's node id; @param peer the other end's
  /// @param mac the key shared with peer (outlives the Link)
  /// @param first_packet first packet number to send (> 0); a restarted sender must continue
  ///   above everything it sent before, or the peer's replay window rejects it.
  /// @param epoch the remote's session epoch (self == kRemote: nonzero and fixed; a station: 0
  ///   until it learns one)
  Link(std::uint8_t self, std::uint8_t peer, const MacPort& mac, const LinkConfig& cfg,
       std::uint64_t first_packet = 1, std::uint64_t epoch = 0);

  /// Queues and sends a reliable message. kWindowFull: nothing happened.
  [[nodiscard]] SendStatus sendReliable(MsgType t, const std::uint8_t* payload, std::size_t len,
                                        double now, DatagramPort& port);
  /// Sends an unreliable message (kStatus, kHeartbeat, kAck) once.
  [[nodiscard]] SendStatus sendUnreliable(MsgType t, const std::uint8_t* payload, std::size_t len,
                                          double now, DatagramPort& port);

  /// Handles one datagram from the peer. kOk with an unreliable message: it is in `out` and
  /// got_unreliable is set. kOk with a reliable one: it waits in order for popDelivered().
  /// Every outcome is counted in counters().rx.
  [[nodiscard]] DecodeStatus onDatagram(const std::uint8_t* data, std::size_t len, double now,
                                        Message& out, bool& got_unreliable);
  /// Next reliable message in stream order, if it has arrived.
  [[nodiscard]] bool popDelivered(Message& out);
  /// The type of the message popDelivered() would return next; false if none has arrived.
  [[nodiscard]] bool peekDelivered(MsgType& type) const;
  /// Reliable messages that have arrived in order and wait for popDelivered().
  [[nodiscard]] std::uint32_t deliverable() const { return contiguous_ - released_; }

  /// Retransmits what is due, sends a pending ack, or a heartbeat when the link is quiet; at
  /// most max_frames datagrams (each one MAC), oldest retransmission first; what does not fit
  /// waits for the next poll. Returns the datagrams sent.
  std::size_t poll(double now, DatagramPort& port, std::size_t max_frames = kWindow + 2);

  /// The remote's side: a kSession frame answering the last frame rejected as kStaleEpoch, if
  /// one is due (one datagram, one MAC); returns whether one was sent.
  bool sendChallenge(double now, DatagramPort& port);
  /// The session epoch (a station: 0 before its first kSession).
  [[nodiscard]] std::uint64_t epoch() const { return epoch_; }
  /// A station's side: how often it adopted a different epoch after having one (the remote
  /// restarted), and the reliable messages unacknowledged at those times (dropped, not sent again).
  [[nodiscard]] std::uint32_t restarts() const { return restarts_; }
  [[nodiscard]] std::uint32_t droppedAtRestart() const { return dropped_at_restart_; }
  /// The remote's side: how often the station restarted (a fresh station session began).
  [[nodiscard]] std::uint32_t peerRestarts() const { return peer_restarts_; }

  [[nodiscard]] bool alive(double now) const;
  [[nodiscard]] bool everHeard() const { return heard_; }
  [[nodiscard]] double lastHeard() const { return last_rx_; }
  [[nodiscard]] std::uint32_t unacked() const;
  [[nodiscard]] bool windowFull() const;
  [[nodiscard]] const LinkCounters& counters() const { return counters_; }
  [[nodiscard]] std::uint8_t self() const { return self_; }
  [[nodiscard]] std::uint8_t peer() const { return peer_; }
  [[nodiscard]] std::uint64_t nextPacket() const { return next_packet_; }
  /// Current retransmission timeout [s] and smoothed round trip (0 before the first sample).
  [[nodiscard]] double rto() const;
  [[nodiscard]] double srtt() const { return have_rtt_ ? srtt_ : 0.0; }
  /// Counts a payload the caller found malformed after a kOk (kBadPayload).
  void countBadPayload() { counters_.rx.count(DecodeStatus::kBadPayload); }

 private:
  struct TxSlot {
    bool used = false;
    MsgType type = MsgType::kHeartbeat;
    std::uint32_t seq = 0;
    std::uint16_t len = 0;
    std::uint16_t tx_count = 0;
    double first_tx = 0.0;
    double last_tx = 0.0;
    std::array<std::uint8_t, kMaxPayload> payload{};
  };
  struct RxSlot {
    bool used = false;
    Message msg;
  };

  void transmit(MsgType t, std::uint32_t seq, const std::uint8_t* payload, std::size_t len,
                double now, DatagramPort& port);
  void onAck(std::uint32_t ack, std::uint32_t sack, double now);
  void release(TxSlot& s, double now);
  [[nodiscard]] std::uint32_t sackBits() const;
  DecodeStatus onStale(const Message& m, double now);
  void adopt(std::uint64_t epoch, double now);
  void clearStreams();
  void endPeerSession(std::uint64_t packet);

  std::uint8_t self_;
  std::uint8_t peer_;
  const MacPort& mac_;
  LinkConfig cfg_;
  std::uint64_t next_packet_;
  std::uint64_t epoch_;
  std::uint64_t session_first_packet_;  ///< first packet sent under the current epoch
  bool challenge_due_ = false;          ///< the remote's side: a kSession frame to send
  std::uint64_t challenge_packet_ = 0;  ///< ... answering this station packet
  std::uint32_t restarts_ = 0;
  std::uint32_t dropped_at_restart_ = 0;
  std::uint32_t peer_restarts_ = 0;
  ReplayWindow replay_;
  // sender
  std::uint32_t next_seq_ = 1;
  std::uint32_t peer_acked_ = 0;  ///< highest cumulative ack from the peer
  TxSlot tx_[kWindow];
  double last_tx_any_ = -1e300;
  bool have_rtt_ = false;
  double srtt_ = 0.0;
  double rttvar_ = 0.0;
  // receiver
  std::uint32_t contiguous_ = 0;  ///< every seq <= this has been received
  std::uint32_t released_ = 0;    ///< every seq <= this has been popped
  RxSlot rx_[kWindow];
  bool ack_pending_ = false;
  double ack_due_ = 0.0;
  bool heard_ = false;
  double last_rx_ = 0.0;
  LinkCounters counters_;
  std::array<std::uint8_t, kMaxFrame> frame_{};
};

}  // namespace gcmsc::uplink
