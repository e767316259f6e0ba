// The uplink classes of gcmsc-faults (README.md): the task's primitive is the sequence of a
// station (core's Station, as gcmsc-umi runs it) sent over the in-process lockstep uplink
// (host_sim/uplink/lockstep_uplink.hpp: a fixed one-way delay, lockstep with the plant) to core's
// RemoteSite on the runner, the remote ticking every servo cycle after the frame as the card's
// command task does; the remote's PrimitiveHost stops
// the arm as the card's does (SimRunner::stopArm). The link's timings are scaled down from the
// ground link's (link timeout 0.3 s, heartbeat 0.05 s) so that an outage and its detection fit
// in a task.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/uplink/remote_site.hpp"
#include "core/uplink/station.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "executive/executive.hpp"
#include "host_sim/uplink/lockstep_uplink.hpp"
#include "tools/campaign/fault_run.hpp"

namespace gcmsc::campaign {
namespace {

using namespace gcmsc::uplink;

constexpr double kDelay = 0.02;        // one way [s]
constexpr double kLinkTimeout = 0.3;   // [s]
constexpr double kHeartbeat = 0.05;    // [s]
constexpr double kAfterStop = 2.0;     // the longest wait for the station's side after the stop [s]
constexpr std::uint32_t kStartId = 2;  // the sequence's step (authority request: 1)

LinkConfig campaignLink() {
  LinkConfig c;
  c.rto = 0.2;
  c.min_rto = 0.05;
  c.max_rto = 1.0;
  c.heartbeat_period = kHeartbeat;
  c.link_timeout = kLinkTimeout;
  return c;
}

Key keyOf(std::uint64_t seed) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i)
    k[i] = static_cast<std::uint8_t>((seed >> (8 * (i % 8))) + 31u * i);
  return k;
}

/// The link both ways: each datagram arrives kDelay after it was sent, in order.
linkemu::LinkEmuConfig campaignWire() {
  linkemu::LinkEmuConfig c;
  c.delay = kDelay;
  return c;
}

/// The remote's primitive: the runner's, stopped as the card's uplink host stops it.
class CampaignHost final : public PrimitiveHost {
 public:
  explicit CampaignHost(sim::SimRunner& s) : s_(s) {}
  [[nodiscard]] ValidationError start(const GcmscParams& p) override { return s_.start(p); }
  void abort(GcmscResult cause) override { s_.stopArm(cause); }
  [[nodiscard]] const GcmscStatus& status() const override { return s_.status(); }

 private:
  sim::SimRunner& s_;
};

/// The station's side of the sequence: authority, then the task's primitive as a start; what
/// comes back. A restarted remote is reported and nothing is sent again (gcmsc-umi send without
/// --resend-after-restart).
struct Operator {
  std::unique_ptr<Station> st;
  bool auth_sent = false, granted = false, start_sent = false, accepted = false;
  std::vector<ResultReport> results;
  bool resend = true;  ///< false: a new run that only takes the session back

  void receive(const std::vector<std::uint8_t>& b, double now) {
    Message m;
    bool got = false;
    (void)st->onDatagram(b.data(), b.size(), now, m, got);
    while (st->popDelivered(m)) {
      CommandReply r;
      ResultReport res;
      if (m.header.type == MsgType::kCommandReply && decode(m, r)) {
        if (r.code == ReplyCode::kAuthorityGranted) granted = true;
        if (r.command_id == kStartId && r.code == ReplyCode::kAccepted) accepted = true;
      } else if (m.header.type == MsgType::kResult && decode(m, res)) {
        results.push_back(res);
      }
    }
  }
  void act(double now, DatagramPort& port, const GcmscParams& p) {
    if (!auth_sent) {
      auth_sent = st->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{1, 0}, now, port) ==
                  SendStatus::kOk;
    } else if (granted && resend && !start_sent && st->link().restarts() == 0) {
      PrimitiveCommand c;
      c.command_id = kStartId;
      c.accept_mask = 0;  // one step: whatever it ends with, the sequence has ended

      c.params = p;
      start_sent = st->sendPrimitive(MsgType::kStart, c, now, port) == SendStatus::kOk;
    }
    st->poll(now, port);
  }
};

struct Times {
  double at = 0.0;   ///< primitive time of the fault [s]
  double len = 0.0;  ///< how long the outage or the station's absence [s]
};

// When (primitive time) and how long: the fault is known while the primitive still runs.
Times timesOf(const FaultClass& c, const Draw& d, const Standalone& s) {
  Times t;
  double margin = 0.05;
  switch (c.inject) {
    case Inject::kLinkDropout:
      t.len = 0.05 + d.v * (kLinkTimeout - kHeartbeat - 2 * kDelay - 0.07);
      margin = t.len + 0.05;
      break;
    case Inject::kLinkLossReturn:
      t.len = kLinkTimeout + 0.1 + d.v * 0.5;
      margin = kLinkTimeout + 0.1;
      break;
    case Inject::kLinkLossPermanent:
      t.len = 1e9;
      margin = kLinkTimeout + 0.1;
      break;
    case Inject::kStationRestart:
      t.len = 0.01 + d.v * 0.19;  // the new run is up before the link timeout
      margin = t.len + 2 * kDelay + 0.05;
      break;
    default:
      break;
  }
  t.at = 0.02 + d.u * std::max(0.0, s.r.t_end_s - margin - 0.02);
  return t;
}

/// One uplink run, in lockstep: the frame, the datagrams due, the remote's tick, the station.
class UplinkRun {
 public:
  UplinkRun(const Draw& d, const NamedTask& t, const std::string& dir)
      : t_(t), mac_(keyOf(d.seed)) {
    sim::RunOptions o;
    o.out_dir = dir;
    sim_ = std::make_unique<sim::SimRunner>(t.task, o);
    host_ = std::make_unique<CampaignHost>(*sim_);
    newRemote();
    op_.st = std::make_unique<Station>(kStation1, mac_, campaignLink(), packet_base_);
  }
  sim::SimRunner& sim() { return *sim_; }
  RemoteSite& remote() { return *remote_; }
  Operator& op() { return op_; }
  host::LockstepUplink& net() { return net_; }
  /// Link time [s]: plant time since start().
  double now() const { return now_; }
  int tick() const { return tick_; }
  bool station_up = true;

  void newRemote() {
    ++epoch_;
    remote_ =
        std::make_unique<RemoteSite>(mac_, mac_, remote_cfg(), epoch_ * 0x9e3779b97f4a7c15ull);
  }
  /// The station's process dies; a new run starts with packet numbers far above (its clock).
  void restartStation() {
    packet_base_ = op_.st->link().nextPacket() + 1'000'000;
    op_ = Operator{};
    op_.resend = false;
    op_.st = std::make_unique<Station>(kStation1, mac_, campaignLink(), packet_base_);
  }
  void cycle() {
    (void)sim_->tick();
    ++tick_;
    now_ = sim_->time() - t0_;
    net_.remoteCycle(now_, *remote_, *host_);
    if (known_restart_ < 0 && remote_->counters().station_restarts > 0) known_restart_ = tick_;
    std::vector<std::uint8_t> b;
    while (net_.popDown(now_, b)) {
      if (station_up) op_.receive(b, now_);
    }
    if (station_up) op_.act(now_, net_.stationPort(now_), t_.task.task.params);
  }
  void start() { t0_ = sim_->time(); }
  int knownRestart() const { return known_restart_; }

 private:
  static RemoteConfig remote_cfg() {
    RemoteConfig r;
    r.link = campaignLink();
    return r;
  }
  const NamedTask& t_;
  SodiumMac mac_;
  std::unique_ptr<sim::SimRunner> sim_;
  std::unique_ptr<CampaignHost> host_;
  std::unique_ptr<RemoteSite> remote_;
  Operator op_;
  host::LockstepUplink net_{campaignWire(), campaignWire()};
  double t0_ = 0.0;
  double now_ = 0.0;
  int tick_ = 0;
  int known_restart_ = -1;
  std::uint64_t epoch_ = 0;
  std::uint64_t packet_base_ = 1;
};

}  // namespace

Outcome runUplinkDraw(const Draw& d, const NamedTask& t, const Standalone& s,
                      const std::string& dir, double env_tol) {
  const FaultClass& c = faultClasses()[d.klass];
  Outcome out;
  out.d = d;
  out.task = t.name;
  out.klass = c.name;
  out.device = "uplink";
  out.concerns = !c.carry_on;
  out.expected = out.concerns ? c.result : s.r.result;
  const Times tm = timesOf(c, d, s);
  std::vector<std::string> why;
  UplinkRun run(d, t, dir);
  sim::SimRunner& sim = run.sim();
  if (!sim.setup()) {
    out.note = "did not set up: " + sim.progress().error;
    return out;
  }
  run.start();
  // The sequence's step starts (authority, start: a few round trips).
  while (!sim.running() && run.now() < 2.0) run.cycle();
  if (!sim.running()) {
    out.note = "the sequence's step did not start";
    return out;
  }
  out.t_inject = sim.time() + tm.at;  // plant time, as the CAN classes report it
  int inject_tick = -1, known_tick = -1, stop_tick = -1;
  double back_at = 1e300;
  bool amps_off_after_restart = true;
  // The end of an outage: the link back, or the station's new run up.
  const auto comeBack = [&] {
    if (run.now() < back_at) return;
    back_at = 1e300;
    if (c.inject == Inject::kStationRestart) {
      run.restartStation();
      run.station_up = true;
    } else {
      run.net().cut = false;
    }
  };
  while (sim.running()) {
    if (inject_tick < 0 && sim.status().time >= tm.at) {
      inject_tick = run.tick() + 1;
      switch (c.inject) {
        case Inject::kLinkDropout:
        case Inject::kLinkLossReturn:
        case Inject::kLinkLossPermanent:
          run.net().cut = true;
          back_at = run.now() + tm.len;
          break;
        case Inject::kStationRestart:
          run.station_up = false;
          back_at = run.now() + tm.len;
          break;
        case Inject::kCardRestartSequence: {
          sim.restartCard();
          run.newRemote();
          const board::Executive& ex = sim.executive();
          amps_off_after_restart = ex.state() == board::ExecState::kIdle &&
                                   !ex.amplifiersEnabled() && !sim.primitive().running();
          break;
        }
        default:
          break;
      }
      if (c.inject == Inject::kCardRestartSequence) break;
    }
    run.cycle();
    comeBack();
    if (known_tick < 0 && inject_tick >= 0 && c.inject != Inject::kStationRestart &&
        !run.remote().link(kStation1).alive(run.now()))
      known_tick = run.tick();
  }
  stop_tick = c.inject == Inject::kCardRestartSequence ? inject_tick : run.tick();
  if (c.inject == Inject::kStationRestart) known_tick = run.knownRestart();
  if (c.inject == Inject::kCardRestartSequence) known_tick = inject_tick;
  // The hold: the stop's hold position latches in the frame after the stop; from then on
  // nothing may move the servo's setpoint, and no primitive nor the executive runs again.
  run.cycle();
  const JointVec<6> ref = sim.servoReference();
  bool moved = false, ran = false;
  const double hold_end = run.now() + kAfterStop;
  for (int k = 0; !sim.faulted(); ++k) {
    comeBack();
    const bool station_done = [&] {
      switch (c.inject) {
        case Inject::kLinkDropout:
        case Inject::kLinkLossReturn:
          return !run.op().results.empty();
        case Inject::kStationRestart:
          return run.op().granted;
        case Inject::kCardRestartSequence:
          return run.op().st->link().restarts() > 0;
        default:
          return true;
      }
    }();
    if (k >= kHoldTicks && (station_done || run.now() > hold_end)) break;
    run.cycle();
    moved = moved || !(sim.servoReference() == ref);
    ran = ran || sim.primitive().running() || sim.executive().state() == board::ExecState::kRunning;
  }
  const bool amps_off = !sim.executive().amplifiersEnabled();
  const sim::RunResult r = sim.finish();
  out.result = r.result;
  out.stop_cause = r.stop_cause;
  if (inject_tick < 0) why.push_back("never injected (the task ended first)");
  const Operator& op = run.op();
  const RemoteCounters& rc = run.remote().counters();
  judgeEnd(c, r, s, known_tick, stop_tick, env_tol, out, why);
  if (out.concerns) {
    if (moved) why.push_back("the servo setpoint moved after the stop");
    if (ran) why.push_back("a primitive or the executive ran again after the stop");
    if (!amps_off) why.push_back("amplifiers still enabled after the safe stop");
  }
  // What the station learnt, class by class.
  switch (c.inject) {
    case Inject::kLinkDropout:
    case Inject::kLinkLossReturn:
      if (op.results.size() != 1 || op.results[0].command_id != kStartId ||
          toString(op.results[0].result) != r.result)
        why.push_back("the station did not get the step's result once the link was back");
      if ((rc.link_loss_stops == 0) == out.concerns)
        why.push_back("link-loss stops " + std::to_string(rc.link_loss_stops));
      break;
    case Inject::kLinkLossPermanent:
      if (!op.results.empty()) why.push_back("a result crossed a link that was down");
      break;
    case Inject::kStationRestart:
      if (!op.granted) why.push_back("the restarted station did not get authority back");
      if (!op.results.empty()) why.push_back("the old session's result reached the new run");
      if (rc.station_restarts != 1) why.push_back("the remote saw no station restart");
      break;
    case Inject::kCardRestartSequence:
      if (!amps_off_after_restart) why.push_back("the restarted card was not idle, amplifiers off");
      if (op.st->link().restarts() != 1) why.push_back("the station did not see the restart");
      if (op.st->link().droppedAtRestart() == 0 && !op.accepted)
        why.push_back("the station had nothing cut short");
      if (rc.commands != 0 || rc.started != 0)
        why.push_back("the station sent again after the restart");
      break;
    default:
      break;
  }
  const std::string files = checkRunFiles(dir, r);
  if (!files.empty()) why.push_back(files);
  out.ok = why.empty();
  for (const auto& w : why) out.note += (out.note.empty() ? "" : "; ") + w;
  if (!out.concerns && out.ok) out.note = "carried on (an outage shorter than the link timeout)";
  return out;
}

}  // namespace gcmsc::campaign
