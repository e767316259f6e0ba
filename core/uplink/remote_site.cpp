// Remote-site endpoint (see remote_site.hpp).
#include "core/uplink/remote_site.hpp"

#include <cstring>

#include "core/assert.hpp"

namespace gcmsc::uplink {

static_assert(kCommandReplySize <= RemoteSite::kMaxOutPayload, "outbox too small");
static_assert(kStatusReportSize <= RemoteSite::kMaxOutPayload, "status too large");
static_assert(kAuthorityNoticeSize <= RemoteSite::kMaxOutPayload, "outbox too small");
static_assert(kPrimitiveCommandSize <= kMaxPayload, "parameter set does not fit a frame");

RemoteSite::RemoteSite(const MacPort& key1, const MacPort& key2, const RemoteConfig& cfg,
                       std::uint64_t first_packet)
    : cfg_(cfg),
      links_{Link(kRemote, kStation1, key1, cfg.link, first_packet),
             Link(kRemote, kStation2, key2, cfg.link, first_packet)} {}

const Link& RemoteSite::link(std::uint8_t station) const {
  GCMSC_ASSERT(station >= 1 && station <= kMaxStations);
  return links_[station - 1];
}

RemoteState RemoteSite::state() const {
  if (active_) return RemoteState::kRunning;
  return holding_ ? RemoteState::kHolding : RemoteState::kIdle;
}

DecodeStatus RemoteSite::onDatagram(const std::uint8_t* data, std::size_t len, double now,
                                    PrimitiveHost& host, DatagramPort& port, std::uint8_t& src) {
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
  Link& l = linkOf(s);
  bool unreliable = false;
  const DecodeStatus st = l.onDatagram(data, len, now, scratch_, unreliable);
  if (st == DecodeStatus::kOk || st == DecodeStatus::kDuplicate) src = s;
  // Commands are handled strictly in stream order, each exactly once.
  for (std::size_t i = 0; i < Link::kWindow; ++i) {
    if (!l.popDelivered(scratch_)) break;
    ++counters_.commands;
    ++counters_.station_commands[s - 1u];
    handle(s, scratch_, now, host, port);
  }
  drain(s, now, port);
  return st;
}

void RemoteSite::handle(std::uint8_t src, const Message& m, double now, PrimitiveHost& host,
                        DatagramPort& port) {
  const MsgType t = m.header.type;
  // The command id is the payload's first field in every command layout.
  std::uint32_t id = 0;
  if (m.size() >= 4) {
    ByteReader r(m.payload.data(), 4);
    id = r.u32();
  }
  if (t == MsgType::kStart || t == MsgType::kQueue) {
    if (!decode(m, cmd_)) {
      linkOf(src).countBadPayload();
      reply(src, id, t, ReplyCode::kBadPayload, now, port);
      return;
    }
    if (authority_ != src) {
      reply(src, id, t, ReplyCode::kNoAuthority, now, port);
      return;
    }
    const ValidationError e = validate(cmd_.params);
    if (!e.ok()) {
      reply(src, id, t, ReplyCode::kInvalidParameters, now, port, e);
      return;
    }
    if (t == MsgType::kStart && (active_ || q_count_ > 0)) {
      reply(src, id, t, ReplyCode::kBusy, now, port);
      return;
    }
    if (t == MsgType::kQueue && holding_) {
      reply(src, id, t, ReplyCode::kHolding, now, port);
      return;
    }
    if (q_count_ >= kQueueDepth) {
      reply(src, id, t, ReplyCode::kQueueFull, now, port);
      return;
    }
    if (t == MsgType::kStart) holding_ = false;
    Queued& q = queue_[(q_head_ + q_count_) % kQueueDepth];
    q.command_id = cmd_.command_id;
    q.accept_mask = cmd_.accept_mask;
    q.station = src;
    q.params = cmd_.params;
    ++q_count_;
    reply(src, id, t, ReplyCode::kAccepted, now, port);
    return;
  }
  SimpleCommand c;
  if (!decode(m, c)) {
    linkOf(src).countBadPayload();
    reply(src, id, t, ReplyCode::kBadPayload, now, port);
    return;
  }
  switch (t) {
    case MsgType::kStop:
    case MsgType::kAbort:
      if (authority_ != src) {
        reply(src, id, t, ReplyCode::kNoAuthority, now, port);
        return;
      }
      if (active_) {
        host.abort(t == MsgType::kStop ? GcmscResult::kOperatorStop : GcmscResult::kAborted);
        if (host.status().result != GcmscResult::kRunning) finishCurrent(host, now, port);
      }
      reply(src, id, t, ReplyCode::kAccepted, now, port);
      flushAndHold(now, port);
      return;
    case MsgType::kStatusRequest:
      // Monitoring is open to both stations.
      reply(src, id, t, ReplyCode::kAccepted, now, port);
      sendStatus(src, host, now, port);
      return;
    case MsgType::kAuthorityRequest:
      if (authority_ == 0 || authority_ == src) {
        authority_ = src;
        reply(src, id, t, ReplyCode::kAuthorityGranted, now, port);
        notifyAuthority(AuthorityEvent::kGranted, src, now, port);
      } else {
        reply(src, id, t, ReplyCode::kAuthorityHeld, now, port);
        notifyAuthority(AuthorityEvent::kRequested, src, now, port);
      }
      return;
    case MsgType::kAuthorityRelease: {
      if (authority_ != src) {
        reply(src, id, t, ReplyCode::kNotHolder, now, port);
        return;
      }
      const std::uint8_t to = c.handover_to;
      if (to == 0) {
        authority_ = 0;
        reply(src, id, t, ReplyCode::kAuthorityReleased, now, port);
        notifyAuthority(AuthorityEvent::kReleased, src, now, port);
        return;
      }
      if (to == src || !linkOf(to).alive(now)) {
        reply(src, id, t, ReplyCode::kBadHandoverTarget, now, port);
        return;
      }
      authority_ = to;
      reply(src, id, t, ReplyCode::kAuthorityReleased, now, port);
      notifyAuthority(AuthorityEvent::kHandedOver, src, now, port);
      return;
    }
    default:
      // Link only delivers reliable station->remote types; the primitive ones are above.
      GCMSC_ASSERT(false);
  }
}

void RemoteSite::reply(std::uint8_t station, std::uint32_t id, MsgType cmd, ReplyCode code,
                       double now, DatagramPort& port, const ValidationError& e) {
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
  post(station, MsgType::kCommandReply, enc_.data(), n, now, port);
}

void RemoteSite::post(std::uint8_t station, MsgType t, const std::uint8_t* p, std::size_t n,
                      double now, DatagramPort& port) {
  GCMSC_ASSERT(n > 0 && n <= kMaxOutPayload);
  Outbox& ob = outbox_[station - 1];
  if (ob.count >= kOutboxDepth) {
    ++counters_.outbox_overflow;
    return;
  }
  OutMsg& o = ob.items[(ob.head + ob.count) % kOutboxDepth];
  o.type = t;
  o.len = static_cast<std::uint16_t>(n);
  std::memcpy(o.payload.data(), p, n);
  ++ob.count;
  drain(station, now, port);
}

void RemoteSite::postAll(MsgType t, const std::uint8_t* p, std::size_t n, double now,
                         DatagramPort& port) {
  for (std::uint8_t s = 1; s <= kMaxStations; ++s) {
    if (linkOf(s).everHeard()) post(s, t, p, n, now, port);
  }
}

void RemoteSite::drain(std::uint8_t station, double now, DatagramPort& port) {
  Outbox& ob = outbox_[station - 1];
  Link& l = linkOf(station);
  for (std::size_t i = 0; i < kOutboxDepth && ob.count > 0; ++i) {
    const OutMsg& o = ob.items[ob.head];
    if (l.sendReliable(o.type, o.payload.data(), o.len, now, port) != SendStatus::kOk) break;
    ob.head = (ob.head + 1) % kOutboxDepth;
    --ob.count;
  }
}

void RemoteSite::notifyAuthority(AuthorityEvent ev, std::uint8_t by, double now,
                                 DatagramPort& port) {
  AuthorityNotice a;
  a.holder = authority_;
  a.event = ev;
  a.by = by;
  const std::size_t n = encode(a, enc_.data(), enc_.size());
  postAll(MsgType::kAuthority, enc_.data(), n, now, port);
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

void RemoteSite::finishCurrent(const PrimitiveHost& host, double now, DatagramPort& port) {
  const GcmscStatus& st = host.status();
  ResultReport r;
  r.command_id = current_.command_id;
  r.kind = ResultKind::kExecuted;
  r.result = st.result;
  r.status = toBlock(st);
  active_ = false;
  ++counters_.results;
  const std::size_t n = encode(r, enc_.data(), enc_.size());
  postAll(MsgType::kResult, enc_.data(), n, now, port);
  if ((current_.accept_mask & resultBit(st.result)) == 0) flushAndHold(now, port);
  // The next status report goes out now, so the stations see the stop without delay.
  last_status_ = -1e300;
}

void RemoteSite::flushAndHold(double now, DatagramPort& port) {
  for (std::size_t i = 0; i < kQueueDepth && q_count_ > 0; ++i) {
    const Queued& q = queue_[q_head_];
    ResultReport r;
    r.command_id = q.command_id;
    r.kind = ResultKind::kFlushed;
    r.result = GcmscResult::kIdle;
    q_head_ = (q_head_ + 1) % kQueueDepth;
    --q_count_;
    ++counters_.flushed;
    const std::size_t n = encode(r, enc_.data(), enc_.size());
    postAll(MsgType::kResult, enc_.data(), n, now, port);
  }
  holding_ = true;
}

void RemoteSite::tick(double now, PrimitiveHost& host, DatagramPort& port) {
  // 1. Link loss of the supervising station.
  const std::uint8_t supervisor = authority_ != 0 ? authority_ : (active_ ? current_.station : 0);
  if (supervisor != 0 && !linkOf(supervisor).alive(now)) {
    if (active_ && host.status().result == GcmscResult::kRunning) {
      host.abort(GcmscResult::kLinkLoss);
      ++counters_.link_loss_stops;
    }
    if (active_ && host.status().result != GcmscResult::kRunning) finishCurrent(host, now, port);
    flushAndHold(now, port);
    if (authority_ != 0) {
      authority_ = 0;
      notifyAuthority(AuthorityEvent::kLinkLost, supervisor, now, port);
    }
  }
  // 2. The running primitive stopped by itself (or through stop/abort).
  if (active_ && host.status().result != GcmscResult::kRunning) finishCurrent(host, now, port);
  // 3. The next queued primitive.
  if (!active_ && !holding_ && q_count_ > 0) {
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
    } else {
      ResultReport r;
      r.command_id = current_.command_id;
      r.kind = ResultKind::kStartRefused;
      r.result = GcmscResult::kInvalidParameters;
      r.error = e;
      r.status = toBlock(host.status());
      ++counters_.start_refused;
      const std::size_t n = encode(r, enc_.data(), enc_.size());
      postAll(MsgType::kResult, enc_.data(), n, now, port);
      flushAndHold(now, port);
    }
  }
  // 4. Decimated status to every station that is listening.
  const double period = active_ ? cfg_.status_period : cfg_.idle_status_period;
  if (now - last_status_ >= period) {
    last_status_ = now;
    for (std::uint8_t s = 1; s <= kMaxStations; ++s) {
      if (linkOf(s).alive(now)) sendStatus(s, host, now, port);
    }
  }
  // 5. Outboxes, retransmissions, acks, heartbeats.
  for (std::uint8_t s = 1; s <= kMaxStations; ++s) {
    drain(s, now, port);
    if (linkOf(s).everHeard()) linkOf(s).poll(now, port);
  }
}

}  // namespace gcmsc::uplink
