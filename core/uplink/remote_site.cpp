// Remote-site endpoint (see remote_site.hpp).
#include "core/uplink/remote_site.hpp"

#include <cstring>

#include "core/assert.hpp"

namespace gcmsc::uplink {

static_assert(kCommandReplySize <= RemoteSite::kMaxOutPayload, "outbox too small");
static_assert(kStatusReportSize <= RemoteSite::kMaxOutPayload, "status too large");
static_assert(kAuthorityNoticeSize <= RemoteSite::kMaxOutPayload, "outbox too small");
static_assert(kGripperReportSize <= RemoteSite::kMaxOutPayload, "outbox too small");
static_assert(kPrimitiveCommandSize <= kMaxPayload, "parameter set does not fit a frame");

RemoteSite::RemoteSite(const MacPort& key1, const MacPort& key2, const RemoteConfig& cfg,
                       std::uint64_t epoch, std::uint64_t first_packet)
    : cfg_(cfg),
      links_{Link(kRemote, kStation1, key1, cfg.link, first_packet, epoch),
             Link(kRemote, kStation2, key2, cfg.link, first_packet, epoch)} {}

const Link& RemoteSite::link(std::uint8_t station) const {
  GCMSC_ASSERT(station >= 1 && station <= kMaxStations);
  return links_[station - 1];
}

RemoteState RemoteSite::state() const {
  if (active_ || grip_active_) return RemoteState::kRunning;
  return holding_ ? RemoteState::kHolding : RemoteState::kIdle;
}

DecodeStatus RemoteSite::onDatagram(const std::uint8_t* data, std::size_t len, double now,
                                    std::uint8_t& src) {
  src = 0;
  std::uint8_t s = 0;
  if (!peekSource(data, len, s) || len < kHeaderSize + kMacSize) {
    counters_.unrouted.count(DecodeStatus::kTooShort);
    return DecodeStatus::kTooShort;
  }
  if (s < 1 || s > kMaxStations) {
    counters_.unrouted.count(DecodeStatus::kUnknownSource);
    return DecodeStatus::kUnknownSource;
  }
  bool unreliable = false;
  const std::uint32_t restarts = linkOf(s).peerRestarts();
  const DecodeStatus st = linkOf(s).onDatagram(data, len, now, scratch_, unreliable);
  if (linkOf(s).peerRestarts() != restarts) endStationSession(s);
  // Only an authenticated, fresh datagram changes what the next tick does: a long one makes it
  // skip its parameter-set job. A forged, replayed or stale one costs its verify in this call
  // and nothing more (its verify plus the worst tick stays within the card's budget).
  if (st == DecodeStatus::kOk || st == DecodeStatus::kDuplicate) {
    src = s;
    if (len > kHeavyFrame) heavy_rx_ = true;
  }
  // The commands wait in the link's receive window; tick() handles them in stream order.
  return st;
}

// The station restarted (Link::peerRestarts): what waited for its old session is dropped (the
// next run's command ids may repeat the old ones, so none of it may reach it). Its link is not
// alive, so the next tick's link-loss rule stops what the old session supervised.
void RemoteSite::endStationSession(std::uint8_t s) {
  ++counters_.station_restarts;
  Outbox& ob = outbox_[s - 1];
  ob.head = 0;
  ob.count = 0;
  status_due_[s - 1] = false;
}

std::size_t RemoteSite::pendingCommands() const {
  std::size_t n = 0;
  for (const Link& l : links_) n += l.deliverable();
  return n;
}

std::size_t RemoteSite::outboxDepth(std::uint8_t station) const {
  GCMSC_ASSERT(station >= 1 && station <= kMaxStations);
  return outbox_[station - 1].count;
}

bool RemoteSite::handle(std::uint8_t src, const Message& m, double now, PrimitiveHost& host) {
  const MsgType t = m.header.type;
  // The command id is the payload's first field in every command layout.
  std::uint32_t id = 0;
  if (m.size() >= 4) {
    ByteReader r(m.payload.data(), 4);
    id = r.u32();
  }
  if (t == MsgType::kStart || t == MsgType::kQueue) {
    handlePrimitive(src, id, m);
    return true;
  }
  if (t == MsgType::kGripper) {
    handleGripper(src, id, m);
    return false;
  }
  SimpleCommand c;
  if (!decode(m, c)) {
    linkOf(src).countBadPayload();
    reply(src, id, t, ReplyCode::kBadPayload);
    return false;
  }
  switch (t) {
    case MsgType::kStop:
    case MsgType::kAbort:
      if (authority_ != src) {
        reply(src, id, t, ReplyCode::kNoAuthority);
        return false;
      }
      if (active_) {
        host.abort(t == MsgType::kStop ? GcmscResult::kOperatorStop : GcmscResult::kAborted);
        if (host.status().result != GcmscResult::kRunning) finishCurrent(host);
      }
      abortGripper();
      reply(src, id, t, ReplyCode::kAccepted);
      flushAndHold();
      return false;
    case MsgType::kStatusRequest:
      // Monitoring is open to both stations.
      reply(src, id, t, ReplyCode::kAccepted);
      status_due_[src - 1] = true;
      return false;
    case MsgType::kAuthorityRequest:
    case MsgType::kAuthorityRelease:
      handleAuthority(src, id, t, c.handover_to, now);
      return false;
    default:
      // Link only delivers reliable station->remote types; the primitive ones are above.
      GCMSC_ASSERT(false);
  }
  return false;
}

// kStart / kQueue: decoded, authorised, validated, then queued (or refused with its code).
void RemoteSite::handlePrimitive(std::uint8_t src, std::uint32_t id, const Message& m) {
  const MsgType t = m.header.type;
  if (!decode(m, cmd_)) {
    linkOf(src).countBadPayload();
    reply(src, id, t, ReplyCode::kBadPayload);
    return;
  }
  if (authority_ != src) {
    reply(src, id, t, ReplyCode::kNoAuthority);
    return;
  }
  const ValidationError e = validate(cmd_.params);
  if (!e.ok()) {
    reply(src, id, t, ReplyCode::kInvalidParameters, e);
    return;
  }
  if (t == MsgType::kStart && (active_ || grip_active_ || q_count_ > 0)) {
    reply(src, id, t, ReplyCode::kBusy);
    return;
  }
  if (t == MsgType::kQueue && holding_) {
    reply(src, id, t, ReplyCode::kHolding);
    return;
  }
  if (q_count_ >= kQueueDepth) {
    reply(src, id, t, ReplyCode::kQueueFull);
    return;
  }
  if (t == MsgType::kStart) holding_ = false;
  Queued& q = queue_[(q_head_ + q_count_) % kQueueDepth];
  q.command_id = cmd_.command_id;
  q.accept_mask = cmd_.accept_mask;
  q.station = src;
  q.params = cmd_.params;
  ++q_count_;
  reply(src, id, t, ReplyCode::kAccepted);
}

// kGripper: decoded, authorised, then checked whole and started by the gripper (like a start:
// the remote idle with an empty queue; clears a hold). Primitives queued while it runs start
// after it ends with an accepted result.
void RemoteSite::handleGripper(std::uint8_t src, std::uint32_t id, const Message& m) {
  const MsgType t = m.header.type;
  GripperOrder o;
  if (!decode(m, o)) {
    linkOf(src).countBadPayload();
    reply(src, id, t, ReplyCode::kBadPayload);
    return;
  }
  if (authority_ != src) {
    reply(src, id, t, ReplyCode::kNoAuthority);
    return;
  }
  if (gripper_ == nullptr) {
    reply(src, id, t, ReplyCode::kNoGripper);
    return;
  }
  if (active_ || grip_active_ || q_count_ > 0) {
    reply(src, id, t, ReplyCode::kBusy);
    return;
  }
  const ReplyCode c = gripper_->start(o);
  if (c != ReplyCode::kAccepted) {
    reply(src, id, t, c);
    return;
  }
  holding_ = false;
  grip_active_ = true;
  grip_.command_id = o.command_id;
  grip_.accept_mask = o.accept_mask;
  grip_.station = src;
  ++counters_.gripper_started;
  last_status_ = -1e300;
  reply(src, id, t, ReplyCode::kAccepted);
}

void RemoteSite::finishGripper() {
  if (!grip_active_ || gripper_ == nullptr) return;
  GripperReport g = gripper_->report();
  if (g.result == GripperResultCode::kRunning || g.result == GripperResultCode::kNone) return;
  g.command_id = grip_.command_id;
  grip_active_ = false;
  ++counters_.gripper_results;
  const std::size_t n = encode(g, enc_.data(), enc_.size());
  postAll(MsgType::kGripperResult, enc_.data(), n);
  if ((grip_.accept_mask & gripperResultBit(g.result)) == 0) flushAndHold();
  last_status_ = -1e300;
}

void RemoteSite::abortGripper() {
  if (!grip_active_ || gripper_ == nullptr) return;
  gripper_->abort();
  finishGripper();
}

// kAuthorityRequest / kAuthorityRelease (release to nobody, or hand over to handover_to).
void RemoteSite::handleAuthority(std::uint8_t src, std::uint32_t id, MsgType t,
                                 std::uint8_t handover_to, double now) {
  if (t == MsgType::kAuthorityRequest) {
    if (authority_ == 0 || authority_ == src) {
      authority_ = src;
      reply(src, id, t, ReplyCode::kAuthorityGranted);
      notifyAuthority(AuthorityEvent::kGranted, src);
    } else {
      reply(src, id, t, ReplyCode::kAuthorityHeld);
      notifyAuthority(AuthorityEvent::kRequested, src);
    }
    return;
  }
  if (authority_ != src) {
    reply(src, id, t, ReplyCode::kNotHolder);
    return;
  }
  const std::uint8_t to = handover_to;
  if (to == 0) {
    authority_ = 0;
    reply(src, id, t, ReplyCode::kAuthorityReleased);
    notifyAuthority(AuthorityEvent::kReleased, src);
    return;
  }
  if (to == src || !linkOf(to).alive(now)) {
    reply(src, id, t, ReplyCode::kBadHandoverTarget);
    return;
  }
  authority_ = to;
  reply(src, id, t, ReplyCode::kAuthorityReleased);
  notifyAuthority(AuthorityEvent::kHandedOver, src);
}

void RemoteSite::reply(std::uint8_t station, std::uint32_t id, MsgType cmd, ReplyCode code,
                       const ValidationError& e) {
  ++counters_.replies[static_cast<std::size_t>(code)];
  if (station >= 1 && station <= kMaxStations)
    ++counters_.station_replies[station - 1u][static_cast<std::size_t>(code)];
  CommandReply r;
  r.command_id = id;
  r.command = cmd;
  r.code = code;
  r.error = e;
  r.queue_depth = static_cast<std::uint8_t>(q_count_);
  const std::size_t n = encode(r, enc_.data(), enc_.size());
  post(station, MsgType::kCommandReply, enc_.data(), n);
}

// Queues a reliable message; it is framed, MAC'd and sent by sendFrames() within the budget.
void RemoteSite::post(std::uint8_t station, MsgType t, const std::uint8_t* p, std::size_t n) {
  GCMSC_ASSERT(n > 0 && n <= kMaxOutPayload);
  Outbox& ob = outbox_[station - 1];
  if (ob.count >= kOutboxDepth) {
    ++counters_.outbox_overflow;
    ++counters_.station_outbox_overflow[station - 1u];
    return;
  }
  OutMsg& o = ob.items[(ob.head + ob.count) % kOutboxDepth];
  o.type = t;
  o.len = static_cast<std::uint16_t>(n);
  std::memcpy(o.payload.data(), p, n);
  ++ob.count;
}

void RemoteSite::postAll(MsgType t, const std::uint8_t* p, std::size_t n) {
  for (std::uint8_t s = 1; s <= kMaxStations; ++s) {
    if (linkOf(s).everHeard()) post(s, t, p, n);
  }
}

// The frames of one station for this tick: outbox (in order, while the link window has room),
// a due status report, then retransmissions, a pending ack or a heartbeat; at most
// kFramesPerStationPerTick datagrams (each one MAC).
void RemoteSite::sendFrames(std::uint8_t station, double now, const PrimitiveHost& host,
                            DatagramPort& port) {
  std::size_t budget = kFramesPerStationPerTick;
  Outbox& ob = outbox_[station - 1];
  Link& l = linkOf(station);
  while (budget > 0 && ob.count > 0) {
    const OutMsg& o = ob.items[ob.head];
    if (l.sendReliable(o.type, o.payload.data(), o.len, now, port) != SendStatus::kOk) break;
    ob.head = (ob.head + 1) % kOutboxDepth;
    --ob.count;
    --budget;
  }
  if (budget > 0 && status_due_[station - 1]) {
    status_due_[station - 1] = false;
    sendStatus(station, host, now, port);
    --budget;
  }
  if (budget > 0 && l.everHeard()) (void)l.poll(now, port, budget);
  // A station frame of another epoch is answered with this epoch (one short frame, beside the
  // budget: a flood of stale frames cannot hold up replies and results).
  (void)l.sendChallenge(now, port);
}

// An authority notice goes to every station heard from. One caused by the other station
// replaces that station's notice still waiting in the outbox (the newest state wins), so the
// other station's requests and releases take at most one slot of a station's outbox and never
// push out its replies and results.
void RemoteSite::notifyAuthority(AuthorityEvent ev, std::uint8_t by) {
  AuthorityNotice a;
  a.holder = authority_;
  a.event = ev;
  a.by = by;
  const std::size_t n = encode(a, enc_.data(), enc_.size());
  for (std::uint8_t s = 1; s <= kMaxStations; ++s) {
    if (!linkOf(s).everHeard()) continue;
    if (by != s && coalesceNotice(s, by, enc_.data(), n)) {
      ++counters_.notices_coalesced;
      continue;
    }
    post(s, MsgType::kAuthority, enc_.data(), n);
  }
}

bool RemoteSite::coalesceNotice(std::uint8_t station, std::uint8_t by, const std::uint8_t* p,
                                std::size_t n) {
  Outbox& ob = outbox_[station - 1];
  for (std::size_t i = 0; i < ob.count; ++i) {
    OutMsg& o = ob.items[(ob.head + i) % kOutboxDepth];
    // AuthorityNotice: holder, event, by (messages.hpp).
    if (o.type != MsgType::kAuthority || o.len != kAuthorityNoticeSize || o.payload[2] != by)
      continue;
    std::memcpy(o.payload.data(), p, n);
    o.len = static_cast<std::uint16_t>(n);
    return true;
  }
  return false;
}

void RemoteSite::sendStatus(std::uint8_t station, const PrimitiveHost& host, double now,
                            DatagramPort& port) {
  StatusReport s;
  s.command_id = currentCommand();
  s.state = state();
  s.authority = authority_;
  s.queue_depth = static_cast<std::uint8_t>(q_count_);
  for (std::uint8_t i = 1; i <= kMaxStations; ++i) {
    if (linkOf(i).alive(now))
      s.links_alive = static_cast<std::uint8_t>(s.links_alive | (1u << (i - 1)));
  }
  s.status = toBlock(host.status());
  const std::size_t n = encode(s, enc_.data(), enc_.size());
  ++counters_.status_reports;
  (void)linkOf(station).sendUnreliable(MsgType::kStatus, enc_.data(), n, now, port);
}

void RemoteSite::finishCurrent(const PrimitiveHost& host) {
  const GcmscStatus& st = host.status();
  ResultReport r;
  r.command_id = current_.command_id;
  r.kind = ResultKind::kExecuted;
  r.result = st.result;
  r.status = toBlock(st);
  active_ = false;
  ++counters_.results;
  const std::size_t n = encode(r, enc_.data(), enc_.size());
  postAll(MsgType::kResult, enc_.data(), n);
  if ((current_.accept_mask & resultBit(st.result)) == 0) flushAndHold();
  // The next status report goes out now, so the stations see the stop without delay.
  last_status_ = -1e300;
}

void RemoteSite::flushAndHold() {
  // Every flushed result is the same report but for its command id (the payload's first
  // field): encoded once, the id patched per command (bounded work: no encode per command).
  std::size_t n = 0;
  for (std::size_t i = 0; i < kQueueDepth && q_count_ > 0; ++i) {
    const Queued& q = queue_[q_head_];
    if (n == 0) {
      ResultReport r;
      r.kind = ResultKind::kFlushed;
      r.result = GcmscResult::kIdle;
      n = encode(r, enc_.data(), enc_.size());
    }
    ByteWriter w(enc_.data(), 4);
    w.u32(q.command_id);
    q_head_ = (q_head_ + 1) % kQueueDepth;
    --q_count_;
    ++counters_.flushed;
    postAll(MsgType::kResult, enc_.data(), n);
  }
  holding_ = true;
}

void RemoteSite::tick(double now, PrimitiveHost& host, DatagramPort& port) {
  const bool heavy = takeCommand(now, host);
  checkLinkLoss(now, host);
  // The running primitive stopped by itself (or through stop/abort).
  if (active_ && host.status().result != GcmscResult::kRunning) finishCurrent(host);
  finishGripper();
  // The next queued primitive (after a gripper command), unless this tick had its heavy job.
  if (!heavy && !active_ && !grip_active_ && !holding_ && q_count_ > 0) startNext(host);
  // Decimated status to every station that is listening.
  const double period = active_ ? cfg_.status_period : cfg_.idle_status_period;
  if (now - last_status_ >= period) {
    last_status_ = now;
    for (std::uint8_t s = 1; s <= kMaxStations; ++s) {
      if (linkOf(s).alive(now)) status_due_[s - 1] = true;
    }
  }
  // The frames: replies and results, status, retransmissions, acks, heartbeats (bounded).
  for (std::uint8_t s = 1; s <= kMaxStations; ++s) sendFrames(s, now, host, port);
}

// The next delivered command, in stream order per station; the stations take turns. After a
// heavy datagram a start/queue waits for the next tick (and blocks its station's stream:
// commands run in order). Commands go before starts: what arrived together is queued before
// the next primitive starts, as when every command was handled on arrival. Returns whether this
// tick had its heavy job (a heavy datagram verified, or a parameter set decoded).
bool RemoteSite::takeCommand(double now, PrimitiveHost& host) {
  bool heavy = heavy_rx_;
  heavy_rx_ = false;
  std::size_t handled = 0;
  for (int k = 0; k < kMaxStations && handled < kCommandsPerTick; ++k) {
    const auto s = static_cast<std::uint8_t>((next_station_ - 1 + k) % kMaxStations + 1);
    MsgType next = MsgType::kHeartbeat;
    if (!linkOf(s).peekDelivered(next)) continue;
    if (heavy && (next == MsgType::kStart || next == MsgType::kQueue)) continue;
    if (!linkOf(s).popDelivered(scratch_)) continue;
    ++counters_.commands;
    ++counters_.station_commands[s - 1u];
    ++handled;
    if (handle(s, scratch_, now, host)) heavy = true;
    next_station_ = static_cast<std::uint8_t>(s % kMaxStations + 1);
  }
  return heavy;
}

// Link loss of the supervising station: the primitive stops, the queue is flushed, the remote
// holds and authority is withdrawn.
void RemoteSite::checkLinkLoss(double now, PrimitiveHost& host) {
  const std::uint8_t runner =
      active_ ? current_.station : (grip_active_ ? grip_.station : std::uint8_t{0});
  const std::uint8_t supervisor = authority_ != 0 ? authority_ : runner;
  if (supervisor == 0 || linkOf(supervisor).alive(now)) return;
  if (active_ && host.status().result == GcmscResult::kRunning) {
    host.abort(GcmscResult::kLinkLoss);
    ++counters_.link_loss_stops;
  }
  if (grip_active_) {
    abortGripper();
    ++counters_.link_loss_stops;
  }
  if (active_ && host.status().result != GcmscResult::kRunning) finishCurrent(host);
  flushAndHold();
  if (authority_ != 0) {
    authority_ = 0;
    notifyAuthority(AuthorityEvent::kLinkLost, supervisor);
  }
}

// Starts the queue's head; a refused start is reported and flushes the queue.
void RemoteSite::startNext(PrimitiveHost& host) {
  const Queued& q = queue_[q_head_];
  current_.command_id = q.command_id;
  current_.accept_mask = q.accept_mask;
  current_.station = q.station;
  const ValidationError e = host.start(q.params);
  q_head_ = (q_head_ + 1) % kQueueDepth;
  --q_count_;
  if (e.ok()) {
    active_ = true;
    ++counters_.started;
    last_status_ = -1e300;
    return;
  }
  ResultReport r;
  r.command_id = current_.command_id;
  r.kind = ResultKind::kStartRefused;
  r.result = GcmscResult::kInvalidParameters;
  r.error = e;
  r.status = toBlock(host.status());
  ++counters_.start_refused;
  const std::size_t n = encode(r, enc_.data(), enc_.size());
  postAll(MsgType::kResult, enc_.data(), n);
  flushAndHold();
}

}  // namespace gcmsc::uplink
