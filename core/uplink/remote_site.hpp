// The remote-site endpoint (paper Sec. I, V, VI): receives the local sites'
// commands over two authenticated links, validates every parameter set again, keeps a bounded
// static queue, executes it in order by driving a primitive through PrimitiveHost, and sends
// command replies, results and decimated status reports.
//
// Rules (docs/uplink.md, "Remote site"):
//  * Control authority: at most one station holds it. start/queue/stop/abort from a station
//    without it are refused (ReplyCode::kNoAuthority) and change nothing. Request is granted when
//    nobody holds it; otherwise refused (kAuthorityHeld) and the holder is told (kRequested).
//    The holder releases it, or hands it over to the other station (if that link is alive).
//  * start runs a primitive when the remote is idle with an empty queue (and clears a hold);
//    queue appends. A primitive whose result is not in its command's accept_mask, a start()
//    refusal, stop, abort or link loss flushes the queue (each flushed command gets a kFlushed
//    result) and the remote holds: later queue commands are refused (kHolding) until a start.
//  * Link loss: no authenticated frame from the supervising station (the holder, else the
//    station that commanded the running primitive) for LinkConfig::link_timeout ends the
//    running primitive with kLinkLoss, flushes, holds, and frees the authority. A station
//    that restarts (its next run's first frame: Link::peerRestarts) ends its old session at
//    once, the same way; the next run then takes the session back (authority, commands).
// The same object runs in the board executive and in host_sim's remote mode; the caller steps
// the primitive and calls tick() once per Cartesian cycle after it.
//
// Bounded work per call (docs/uplink.md, "Remote site timing"), so that the card can serve it
// inside a cyclic executive's command slot of a 1 ms frame: the work of one command is spread
// over calls instead of being done at once.
//  * onDatagram(): the link layer only: wire checks, one MAC verify, the replay window, the
//    acks, and the message buffered in the link's receive window. No command is handled and
//    nothing is sent here.
//  * tick(): at most kCommandsPerTick command handled (in stream order; a start/queue is decoded
//    and validated), at most one heavy job, and at most kFramesPerStationPerTick datagrams built
//    and MAC'd per station (command replies, results, authority notices, status,
//    retransmissions, acks, heartbeats in that order); the rest waits in the outbox / link for
//    the next tick. The heavy jobs are: the MAC verify of a datagram longer than kHeavyFrame
//    bytes (a start/queue, done by onDatagram since the last tick), a parameter-set decode +
//    validate, and one PrimitiveHost::start; a tick after a heavy datagram decodes no parameter
//    set and starts nothing, a tick that decoded one starts nothing. So a start command costs
//    three ticks (verify, decode + validate, start); commands delivered together are all
//    decoded, one a tick, before the next primitive starts (at most 16 ticks: the link window). A
//    flush (stop, abort, link loss, unaccepted result) still encodes its <= kQueueDepth results in
//    one tick (no MAC).
// Only a datagram that authenticated and is fresh (kOk, kDuplicate) counts as the heavy verify:
// a forged or replayed one changes nothing the remote does, so a frame's work is at most one
// verify (whatever its outcome) plus a tick with one heavy job.
// With one datagram per tick (the card), a tick's work is at most one heavy job plus light work.
// Backlogs are bounded (link windows, kOutboxDepth), so everything goes out a few ticks later.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/link.hpp"
#include "core/uplink/messages.hpp"
#include "core/uplink/wire.hpp"

namespace gcmsc::uplink {

/// What the remote site needs from the primitive's owner (the executive, host_sim, a test).
class PrimitiveHost {
 public:
  /// Starts p from the current measured joints (Gcmsc::start). Error: nothing moved.
  [[nodiscard]] virtual ValidationError start(const GcmscParams& p) = 0;
  /// Ends the running primitive with cause (Gcmsc::abort; kOperatorStop for stop).
  virtual void abort(GcmscResult cause) = 0;
  [[nodiscard]] virtual const GcmscStatus& status() const = 0;

 protected:
  ~PrimitiveHost() = default;
};

/// PrimitiveHost over a Gcmsc instance; the owner keeps the measured joints current.
class GcmscHost final : public PrimitiveHost {
 public:
  explicit GcmscHost(Gcmsc& prim) : prim_(prim) {}
  void setMeasuredJoints(const JointVec<6>& q) { q_ = q; }
  [[nodiscard]] ValidationError start(const GcmscParams& p) override { return prim_.start(p, q_); }
  void abort(GcmscResult cause) override { prim_.abort(cause); }
  [[nodiscard]] const GcmscStatus& status() const override { return prim_.status(); }

 private:
  Gcmsc& prim_;
  JointVec<6> q_ = JointVec<6>::Zero();
};

/// The remote's gripper (the executive's gripper command, a test double). Optional: a remote
/// without one refuses kGripper with kNoGripper.
class GripperHost {
 public:
  /// Checks the whole order and starts it: kAccepted, or the refusal that names the field
  /// (kBadGripperWidth ...; kBusy if its gripper command runs); a refusal moves nothing.
  [[nodiscard]] virtual ReplyCode start(const GripperOrder& o) = 0;
  /// Ends a running gripper command with kAborted (a controlled stop: the gripper holds).
  virtual void abort() = 0;
  /// kRunning while it runs, then how it ended (command_id is not used).
  [[nodiscard]] virtual GripperReport report() const = 0;

 protected:
  ~GripperHost() = default;
};

struct RemoteConfig {
  LinkConfig link;
  double status_period = 0.2;       ///< status report decimation while running [s]
  double idle_status_period = 1.0;  ///< ... while idle or holding [s]
};

struct RemoteCounters {
  std::uint32_t commands = 0;  ///< reliable commands delivered in order, both stations together
  /// ... per station: [s - 1] counts station s's (commands == the sum)
  std::array<std::uint32_t, kMaxStations> station_commands{};
  /// Command replies sent, per reply code, both stations together ...
  std::array<std::uint32_t, static_cast<std::size_t>(ReplyCode::kCount)> replies{};
  /// ... per station: [s - 1][code] counts the replies sent to station s (replies == the sum)
  std::array<std::array<std::uint32_t, static_cast<std::size_t>(ReplyCode::kCount)>, kMaxStations>
      station_replies{};
  std::uint32_t started = 0;  ///< primitives started
  std::uint32_t results = 0;  ///< kExecuted results
  std::uint32_t flushed = 0;
  std::uint32_t start_refused = 0;
  std::uint32_t link_loss_stops = 0;
  /// New sessions of a station that was in session (it restarted: Link::peerRestarts); each
  /// ended the old one as a link loss would.
  std::uint32_t station_restarts = 0;
  std::uint32_t status_reports = 0;
  std::uint32_t gripper_started = 0;  ///< gripper commands started
  std::uint32_t gripper_results = 0;  ///< kGripperResult reports
  std::uint32_t outbox_overflow = 0;  ///< reliable messages dropped: outbox full (never expected)
  /// ... per station: [s - 1] counts those meant for station s (outbox_overflow == the sum)
  std::array<std::uint32_t, kMaxStations> station_outbox_overflow{};
  /// Authority notices caused by the other station merged into one still waiting in a
  /// station's outbox (the newest state replaces it): each station's share of the other's
  /// outbox is one notice.
  std::uint32_t notices_coalesced = 0;
  DecodeCounters unrouted;  ///< datagrams with no usable src (too short, unknown src)
  [[nodiscard]] std::uint32_t reply(ReplyCode c) const {
    return replies[static_cast<std::size_t>(c)];
  }
  /// Replies with code c sent to station s (kStation1/kStation2; 0 for any other s).
  [[nodiscard]] std::uint32_t replyTo(std::uint8_t s, ReplyCode c) const {
    return s >= 1 && s <= kMaxStations ? station_replies[s - 1u][static_cast<std::size_t>(c)] : 0u;
  }
  /// Reliable messages for station s dropped because its outbox was full (0 for any other s).
  [[nodiscard]] std::uint32_t outboxOverflow(std::uint8_t s) const {
    return s >= 1 && s <= kMaxStations ? station_outbox_overflow[s - 1u] : 0u;
  }
  /// Commands delivered from station s (kStation1/kStation2; 0 for any other s).
  [[nodiscard]] std::uint32_t commandsFrom(std::uint8_t s) const {
    return s >= 1 && s <= kMaxStations ? station_commands[s - 1u] : 0u;
  }
};

class RemoteSite {
 public:
  static constexpr std::size_t kQueueDepth = 16;
  /// Reliable messages waiting for a station's link window or for the next tick's frame
  /// budget: 32 (a full link window's worth of replies and results) plus the worst one tick can
  /// add (a flush: kQueueDepth results, the running one's, a reply and an authority notice).
  static constexpr std::size_t kOutboxDepth = 32 + kQueueDepth + 3;
  static constexpr std::size_t kCommandsPerTick = 1;
  static constexpr std::size_t kFramesPerStationPerTick = 1;
  /// A datagram longer than this [bytes] is a heavy job to verify (start/queue: 1969 bytes;
  /// every other station->remote frame is at most 65).
  static constexpr std::size_t kHeavyFrame = 512;
  static constexpr std::size_t kMaxOutPayload = kResultReportSize;

  /// @param key1 key shared with station 1, @param key2 with station 2 (both outlive this)
  /// @param epoch this run's session epoch: nonzero, never used before under these keys (a
  ///   random 64-bit value at every start: docs/uplink.md, "Sessions")
  RemoteSite(const MacPort& key1, const MacPort& key2, const RemoteConfig& cfg, std::uint64_t epoch,
             std::uint64_t first_packet = 1);
  [[nodiscard]] std::uint64_t epoch() const { return links_[0].epoch(); }

  /// One datagram from the network (link layer only: one MAC verify, nothing sent, no command
  /// handled; see the top of this file); src is reported (0 if unusable) for the transport to
  /// learn the station's address only from frames that authenticated (kOk/kDuplicate).
  [[nodiscard]] DecodeStatus onDatagram(const std::uint8_t* data, std::size_t len, double now,
                                        std::uint8_t& src);
  /// Once per Cartesian cycle, after the primitive's step(): the next delivered command, link
  /// loss, results, the next queued primitive, status reports, then the frames to send
  /// (replies, results, status, retransmissions, acks, heartbeats), each bounded per tick.
  void tick(double now, PrimitiveHost& host, DatagramPort& port);
  /// Commands delivered by the links and not handled yet (they wait for the next ticks).
  [[nodiscard]] std::size_t pendingCommands() const;
  /// Reliable messages waiting in the outbox for station (1 or 2).
  [[nodiscard]] std::size_t outboxDepth(std::uint8_t station) const;

  /// The gripper kGripper commands drive (nullptr: none; it outlives this).
  void setGripper(GripperHost* g) { gripper_ = g; }

  [[nodiscard]] RemoteState state() const;
  [[nodiscard]] std::uint8_t authority() const { return authority_; }
  [[nodiscard]] std::size_t queueDepth() const { return q_count_; }
  /// The running primitive's or gripper command's id; 0 if none.
  [[nodiscard]] std::uint32_t currentCommand() const {
    return active_ ? current_.command_id : (grip_active_ ? grip_.command_id : 0);
  }
  [[nodiscard]] const RemoteCounters& counters() const { return counters_; }
  [[nodiscard]] const Link& link(std::uint8_t station) const;

 private:
  struct Queued {
    std::uint32_t command_id = 0;
    std::uint32_t accept_mask = 0;
    std::uint8_t station = 0;
    GcmscParams params;
  };
  struct OutMsg {
    MsgType type = MsgType::kResult;
    std::uint16_t len = 0;
    std::array<std::uint8_t, kMaxOutPayload> payload{};
  };
  struct Outbox {
    std::array<OutMsg, kOutboxDepth> items;
    std::size_t head = 0;
    std::size_t count = 0;
  };

  /// Handles one command; true if it was a start/queue (its parameter set decoded).
  bool handle(std::uint8_t src, const Message& m, double now, PrimitiveHost& host);
  void handlePrimitive(std::uint8_t src, std::uint32_t id, const Message& m);
  void handleGripper(std::uint8_t src, std::uint32_t id, const Message& m);
  void handleAuthority(std::uint8_t src, std::uint32_t id, MsgType t, std::uint8_t handover_to,
                       double now);
  // The steps of tick(), in order.
  bool takeCommand(double now, PrimitiveHost& host);
  void checkLinkLoss(double now, PrimitiveHost& host);
  void startNext(PrimitiveHost& host);
  void sendFrames(std::uint8_t station, double now, const PrimitiveHost& host, DatagramPort& port);
  void reply(std::uint8_t station, std::uint32_t id, MsgType cmd, ReplyCode code,
             const ValidationError& e = ValidationError{});
  void post(std::uint8_t station, MsgType t, const std::uint8_t* p, std::size_t n);
  void postAll(MsgType t, const std::uint8_t* p, std::size_t n);
  /// Replaces an unsent authority notice in station's outbox caused by `by` (not station);
  /// false if there is none.
  bool coalesceNotice(std::uint8_t station, std::uint8_t by, const std::uint8_t* p, std::size_t n);
  void notifyAuthority(AuthorityEvent ev, std::uint8_t by);
  void sendStatus(std::uint8_t station, const PrimitiveHost& host, double now, DatagramPort& port);
  void finishCurrent(const PrimitiveHost& host);
  /// Reports the gripper command if it ended (a result not accepted holds).
  void finishGripper();
  /// Stop, abort, link loss: a running gripper command ends with kAborted now.
  void abortGripper();
  void flushAndHold();
  void endStationSession(std::uint8_t s);
  [[nodiscard]] Link& linkOf(std::uint8_t station) { return links_[station - 1]; }

  RemoteConfig cfg_;
  Link links_[kMaxStations];
  Outbox outbox_[kMaxStations];
  std::array<Queued, kQueueDepth> queue_;
  std::size_t q_head_ = 0;
  std::size_t q_count_ = 0;
  bool active_ = false;
  Queued current_;  ///< params unused once started; id, mask, station matter
  bool holding_ = false;
  GripperHost* gripper_ = nullptr;
  bool grip_active_ = false;
  Queued grip_;  ///< the running gripper command: id, mask, station (params unused)
  std::uint8_t authority_ = 0;
  double last_status_ = -1e300;
  bool status_due_[kMaxStations] = {false, false};  ///< a status report waits for the budget
  std::uint8_t next_station_ = 1;  ///< the station whose command is looked at first (fairness)
  bool heavy_rx_ = false;          ///< a heavy datagram authenticated since the last tick
  RemoteCounters counters_;
  Message scratch_;
  PrimitiveCommand cmd_;
  std::array<std::uint8_t, kMaxOutPayload> enc_{};
};

}  // namespace gcmsc::uplink
