// Shared fixtures of the uplink tests: fixed keys, a scripted primitive (FakeHost) and a
// virtual-clock network (SimNet) that joins one remote site and two stations through four
// link emulators (one per direction and station) in lockstep.
#pragma once

#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "core/uplink/messages.hpp"
#include "core/uplink/remote_site.hpp"
#include "core/uplink/station.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "host_sim/linkemu/link_emu.hpp"

namespace gcmsc::uplink::testing {

inline Key fixedKey(std::uint8_t salt) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 7 + salt);
  return k;
}

/// A primitive that runs for params.trajectory.timeVelVal seconds and then ends with
/// result_for(duration) (default kEndConditionsMet). Records every start.
class FakeHost final : public PrimitiveHost {
 public:
  ValidationError start(const GcmscParams& p) override {
    if (refuse_next) {
      refuse_next = false;
      return ValidationError{ParamField::kInitialJoints, ParamReason::kUnreachable, -1};
    }
    const ValidationError e = validate(p);
    if (!e.ok()) return e;
    duration_ = p.trajectory.timeVelVal;
    started.push_back(duration_);
    st_ = GcmscStatus{};
    st_.result = GcmscResult::kRunning;
    st_.segment = GcmscSegment::kNominal;
    return e;
  }
  void abort(GcmscResult cause) override {
    if (st_.result != GcmscResult::kRunning) return;
    st_.result = cause;
    st_.segment = GcmscSegment::kStopped;
    aborts.push_back(cause);
  }
  const GcmscStatus& status() const override { return st_; }
  void step(double dt) {
    if (st_.result != GcmscResult::kRunning) return;
    st_.time += dt;
    ++st_.cycle;
    if (st_.time >= duration_ - 1e-9) {
      auto it = results.find(started.size() - 1);
      st_.result = it == results.end() ? GcmscResult::kEndConditionsMet : it->second;
      st_.segment = GcmscSegment::kStopped;
    }
  }
  bool running() const { return st_.result == GcmscResult::kRunning; }

  std::vector<double> started;  ///< durations, in start order
  std::vector<GcmscResult> aborts;
  std::map<std::size_t, GcmscResult> results;  ///< start index -> its result
  bool refuse_next = false;

 private:
  GcmscStatus st_;
  double duration_ = 0;
};

/// A message of type t with payload p[0..n) (what a link delivers).
inline Message asMessage(MsgType t, const std::uint8_t* p, std::size_t n) {
  Message m;
  m.header.type = t;
  m.header.payload_len = static_cast<std::uint16_t>(n);
  std::memcpy(m.payload.data(), p, n);
  return m;
}

/// A gripper that checks an order like the executive's (width 0..0.1 m, close force > 0,
/// speed (0, 0.1], timeout > 0), runs it for timeout/2 s and ends with `end` (kClosedOnObject
/// by default). Records every started order.
class FakeGripper final : public GripperHost {
 public:
  ReplyCode start(const GripperOrder& o) override {
    if (!(o.width_m >= 0 && o.width_m <= 0.1)) return ReplyCode::kBadGripperWidth;
    if (!(o.force_limit_n >= 0 && o.force_limit_n <= 200) ||
        (o.op == GripperOp::kClose && !(o.force_limit_n > 0)))
      return ReplyCode::kBadGripperForceLimit;
    if (!(o.speed_m_s > 0 && o.speed_m_s <= 0.1)) return ReplyCode::kBadGripperSpeed;
    if (!(o.timeout_s > 0 && o.timeout_s <= 600)) return ReplyCode::kBadGripperTimeout;
    started.push_back(o);
    rep_ = GripperReport{};
    rep_.result = GripperResultCode::kRunning;
    left_ = o.timeout_s / 2;
    return ReplyCode::kAccepted;
  }
  void abort() override {
    if (rep_.result == GripperResultCode::kRunning) rep_.result = GripperResultCode::kAborted;
  }
  GripperReport report() const override { return rep_; }
  void step(double dt) {
    if (rep_.result != GripperResultCode::kRunning) return;
    rep_.elapsed_s += dt;
    left_ -= dt;
    if (left_ <= 1e-9) {
      rep_.result = end;
      rep_.width_m = 0.031;
      rep_.force_n = 20.0;
    }
  }
  bool running() const { return rep_.result == GripperResultCode::kRunning; }

  std::vector<GripperOrder> started;
  GripperResultCode end = GripperResultCode::kClosedOnObject;

 private:
  GripperReport rep_;
  double left_ = 0;
};

/// A primitive command whose duration tags it (duration = 1 + 0.01 k).
inline PrimitiveCommand taggedCommand(std::uint32_t id, int k) {
  PrimitiveCommand c;
  c.command_id = id;
  c.accept_mask = resultBit(GcmscResult::kEndConditionsMet) | resultBit(GcmscResult::kEndTime);
  c.params.trajectory.timeVelVal = 1.0 + 0.01 * k;
  return c;
}
inline int tagOf(double duration) {
  return static_cast<int>(std::lround((duration - 1.0) * 100));
}

/// What a station received, decoded.
struct StationLog {
  std::vector<CommandReply> replies;
  std::vector<ResultReport> results;
  std::vector<AuthorityNotice> authority;
  std::vector<StatusReport> status;
  std::vector<GripperReport> gripper;
  std::uint32_t bad_payload = 0;
};

class SimNet {
 public:
  explicit SimNet(const linkemu::LinkEmuConfig& emu, const RemoteConfig& rcfg = RemoteConfig{},
                  const LinkConfig& scfg = LinkConfig{})
      : mac1_(fixedKey(1)),
        mac2_(fixedKey(2)),
        remote(std::make_unique<RemoteSite>(mac1_, mac2_, rcfg, 0x5e55)),
        st1(std::make_unique<Station>(kStation1, mac1_, scfg)),
        st2(std::make_unique<Station>(kStation2, mac2_, scfg)) {
    for (int i = 0; i < 2; ++i) {
      linkemu::LinkEmuConfig u = emu, d = emu;
      u.seed = emu.seed * 4 + static_cast<std::uint64_t>(i) * 2;
      d.seed = u.seed + 1;
      up[i] = std::make_unique<linkemu::LinkEmu>(u);
      down[i] = std::make_unique<linkemu::LinkEmu>(d);
    }
    wire();
  }

  /// Advances the virtual clock by dt: deliver what is due, step the primitive, tick the
  /// remote, poll the stations (unless muted).
  void step(double dt) {
    now += dt;
    std::vector<std::uint8_t> b;
    for (int i = 0; i < 2; ++i) {
      while (up[i]->pop(now, b)) {
        std::uint8_t src = 0;
        last_remote_rx = remote->onDatagram(b.data(), b.size(), now, src);
      }
      Station& s = i == 0 ? *st1 : *st2;
      while (down[i]->pop(now, b)) {
        Message m;
        bool got = false;
        if (s.onDatagram(b.data(), b.size(), now, m, got) == DecodeStatus::kOk && got) {
          StatusReport r;
          if (decode(m, r))
            log[i].status.push_back(r);
          else
            ++log[i].bad_payload;
        }
        while (s.popDelivered(m)) record(i, m);
      }
    }
    if (step_prim)
      step_prim(dt);
    else
      host.step(dt);
    gripper.step(dt);
    remote->tick(now, *prim, rport_);
    if (!mute[0]) st1->poll(now, sport_[0]);
    if (!mute[1]) st2->poll(now, sport_[1]);
  }
  /// Steps until pred() or the virtual time limit; returns pred().
  bool runUntil(const std::function<bool()>& pred, double limit, double dt = 0.01) {
    const double end = now + limit;
    while (!pred() && now < end) step(dt);
    return pred();
  }
  void run(double duration, double dt = 0.01) {
    const double end = now + duration;
    while (now < end) step(dt);
  }
  DatagramPort& stationPort(int i) { return sport_[i]; }
  Station& station(int i) { return i == 0 ? *st1 : *st2; }
  bool grant(int i) {
    SimpleCommand c{900u + static_cast<std::uint32_t>(i), 0};
    if (station(i).sendSimple(MsgType::kAuthorityRequest, c, now, sport_[i]) != SendStatus::kOk)
      return false;
    return runUntil([&] { return remote->authority() == i + 1; }, 30);
  }

  double now = 0;
  FakeHost host;
  /// The primitive the remote drives: host (the FakeHost) unless a test points it elsewhere
  /// and sets step_prim (called once per step with dt).
  PrimitiveHost* prim = &host;
  FakeGripper gripper;  ///< stepped each step; the remote uses it once a test sets it
  std::function<void(double)> step_prim;
  SodiumMac mac1_, mac2_;
  std::unique_ptr<RemoteSite> remote;
  std::unique_ptr<Station> st1, st2;
  std::unique_ptr<linkemu::LinkEmu> up[2], down[2];
  StationLog log[2];
  bool mute[2] = {false, false};  ///< a muted station sends nothing (its link is cut)
  DecodeStatus last_remote_rx = DecodeStatus::kOk;
  bool capture = false;  ///< record every station datagram in captured[i] (an eavesdropper)
  std::vector<std::vector<std::uint8_t>> captured[2];
  /// The remote starts again: a new RemoteSite with a new epoch (nothing kept) and the plant
  /// at rest.
  void restartRemote(std::uint64_t epoch, const RemoteConfig& rcfg = RemoteConfig{}) {
    remote = std::make_unique<RemoteSite>(mac1_, mac2_, rcfg, epoch);
    host.abort(GcmscResult::kAborted);
  }

 private:
  void record(int i, const Message& m) {
    switch (m.header.type) {
      case MsgType::kCommandReply: {
        CommandReply r;
        if (decode(m, r))
          log[i].replies.push_back(r);
        else
          ++log[i].bad_payload;
        break;
      }
      case MsgType::kResult: {
        ResultReport r;
        if (decode(m, r))
          log[i].results.push_back(r);
        else
          ++log[i].bad_payload;
        break;
      }
      case MsgType::kAuthority: {
        AuthorityNotice a;
        if (decode(m, a))
          log[i].authority.push_back(a);
        else
          ++log[i].bad_payload;
        break;
      }
      case MsgType::kGripperResult: {
        GripperReport g;
        if (decode(m, g))
          log[i].gripper.push_back(g);
        else
          ++log[i].bad_payload;
        break;
      }
      default:
        ++log[i].bad_payload;
    }
  }
  struct StationSide final : DatagramPort {
    SimNet* net = nullptr;
    int i = 0;
    void send(std::uint8_t, const std::uint8_t* d, std::size_t n) override {
      if (net->capture) net->captured[i].emplace_back(d, d + n);
      if (!net->mute[i]) net->up[i]->push(net->now, d, n);
    }
  };
  struct RemoteSide final : DatagramPort {
    SimNet* net = nullptr;
    void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override {
      if (dst >= 1 && dst <= 2) net->down[dst - 1]->push(net->now, d, n);
    }
  };
  StationSide sport_[2];
  RemoteSide rport_;

 public:
  SimNet(const SimNet&) = delete;
  SimNet& operator=(const SimNet&) = delete;

 private:
  void wire() {
    for (int i = 0; i < 2; ++i) {
      sport_[i].net = this;
      sport_[i].i = i;
    }
    rport_.net = this;
  }
};

}  // namespace gcmsc::uplink::testing
