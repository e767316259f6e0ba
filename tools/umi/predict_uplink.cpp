// Simulate before send, over the link (see predict.hpp, simulateUplink): the station's send
// session (send.cpp, SendStepper) over an in-process LockstepUplink (host_sim/uplink) to core's
// RemoteSite hosting the world runner (host_sim/sim/world_hosts.hpp), all three stepped once per
// servo cycle on the plant's simulated time: the plant's tick, the remote's datagrams and tick,
// then the station's turn. The steps' outcomes are read on the remote's side (what the arm did),
// not from what reached the station.
#include <algorithm>
#include <cstdio>
#include <string>
#include <limits>
#include <memory>
#include <optional>

#include "core/uplink/remote_site.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "host_sim/sim/world_hosts.hpp"
#include "host_sim/uplink/lockstep_uplink.hpp"
#include "tools/umi/predict_out.hpp"
#include "tools/umi/session.hpp"
#include "tools/umi/station_link.hpp"

namespace gcmsc::umi {
namespace {

using namespace gcmsc::uplink;

// Both ends are in this process: the key only has to be the same at both.
Key lockstepKey() {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(37u * i + 11u);
  return k;
}

constexpr std::uint64_t kEpoch = 0x6c6f636b73746570ull;  // any nonzero epoch: one remote run

// After the session ended the remote is followed until nothing runs or waits in its queue, at
// most this long: a primitive nobody supervises any more ends by its own limits or by the
// remote's link timeout (20 s) [s].
constexpr double kAfterSession = 120.0;

/// The steps as the remote runs them: a step starts when the remote's current command is its
/// command id and its primitive (or gripper command) runs; it ends when that stops.
class StepWatch {
 public:
  StepWatch(const Sequence& seq, sim::WorldRunner& runner, const RemoteSite& site,
            PredictFiles& files, std::vector<StepOutcome>& outs)
      : seq_(seq), runner_(runner), site_(site), files_(files), outs_(outs) {}

  /// After the plant's tick at link time now (cartesian: the primitive stepped).
  void afterPlant(double now, bool cartesian) {
    if (cur_ >= 0 && !grip_ && cartesian && runner_.running()) {
      const GcmscStatus& st = runner_.status();
      StepOutcome& o = outs_[static_cast<std::size_t>(cur_)];
      o.peak_force_n = std::max(o.peak_force_n, st.contact_force.head<3>().norm());
      files_.cycle(now, static_cast<std::size_t>(cur_), st, runner_.progress().env_final);
    }
    checkEnd(now);
  }
  /// After the remote's tick (it may have aborted the step, or started the next).
  void afterRemote(double now) {
    checkEnd(now);
    checkStart(now);
  }
  /// A step runs on the remote.
  [[nodiscard]] bool busy() const { return cur_ >= 0; }

 private:
  bool gripperRunning() const { return runner_.runner().gripper().running(); }

  void checkStart(double now) {
    if (cur_ >= 0) return;
    const std::uint32_t id = site_.currentCommand();
    if (id < kFirstStepCommandId || id - kFirstStepCommandId >= seq_.steps.size()) return;
    const std::size_t i = id - kFirstStepCommandId;
    const bool grip = seq_.steps[i].is_gripper;
    if (grip ? !gripperRunning() : !runner_.running()) return;
    cur_ = static_cast<int>(i);
    grip_ = grip;
    outs_[i].ran = true;
    outs_[i].wait_s = now - last_end_;
    if (i > 0) files_.boundary(now);
    std::printf("predict %zu %s: starts on the remote at %.3f s, %.3f s after %s\n", i + 1,
                seq_.steps[i].label.c_str(), now, now - last_end_,
                i == 0 ? "the session started" : "the step before ended");
  }

  void checkEnd(double now) {
    if (cur_ < 0 || (grip_ ? gripperRunning() : runner_.running())) return;
    const std::size_t i = static_cast<std::size_t>(cur_);
    const Step& s = seq_.steps[i];
    StepOutcome& o = outs_[i];
    if (grip_) {
      const board::GripperCommand& g = runner_.runner().gripper();
      o.result = board::toString(g.result());
      o.time_s = g.elapsed();
      o.peak_force_n = g.finalForce();
      o.accepted =
          (s.grip.accept_mask & gripperResultBit(sim::gripperResultCodeOf(g.result()))) != 0;
      std::printf("predict %zu %s: gripper %s after %.2f s, width %.1f mm, force %.1f N\n", i + 1,
                  s.label.c_str(), o.result.c_str(), g.elapsed(), 1e3 * g.finalWidth(),
                  g.finalForce());
    } else {
      const GcmscStatus& st = runner_.status();
      o.result = toString(st.result);
      o.time_s = st.time;
      o.env = runner_.progress().env_final;
      o.accepted = (s.accept_mask & resultBit(st.result)) != 0;
      std::printf("predict %zu %s: %s after %.2f s (%u cycles), env %.3f %s\n", i + 1,
                  s.label.c_str(), o.result.c_str(), st.time, unsigned(st.cycle), o.env,
                  runner_.progress().env_unit.c_str());
    }
    if (!o.accepted)
      std::printf(
          "predict: step %zu's result is not accepted: the remote flushes the rest and holds\n",
          i + 1);
    cur_ = -1;
    last_end_ = now;
  }

  const Sequence& seq_;
  sim::WorldRunner& runner_;
  const RemoteSite& site_;
  PredictFiles& files_;
  std::vector<StepOutcome>& outs_;
  int cur_ = -1;  ///< the step running on the remote, or -1
  bool grip_ = false;
  double last_end_ = 0.0;  ///< link time the last step ended (0: the session's start) [s]
};

void printLink(const linkemu::LinkEmuConfig& e) {
  std::printf(
      "predict: sent as `send` sends it over a link of delay %g s, jitter %g s, loss %g, dup %g, "
      "reorder %g (hold %g s)",
      e.delay, e.jitter, e.loss, e.dup, e.reorder, e.reorder_hold);
  if (e.outage_length > 0)
    std::printf(", outage from %g s for %g s", e.outage_start, e.outage_length);
  std::printf(" each way, to the remote site ticked every servo cycle\n");
}

/// The reason send gives, up to its first "; " or ": giving up" (a sample's cause).
std::string firstClause(const std::string& why) {
  return why.substr(0, std::min(why.find("; "), why.find(": giving up")));
}

/// The station's options: send's defaults over the link e; status reports logged, not printed.
SendOptions stationOptions(const linkemu::LinkEmuConfig& e) {
  SendOptions so;
  so.emu = e;
  so.remote = "the simulated remote";
  so.progress_period = std::numeric_limits<double>::infinity();
  return so;
}

}  // namespace

int simulateUplink(const Sequence& seq, const PredictOptions& opt,
                   std::vector<StepOutcome>* outcomes, std::string* send_end) {
  const linkemu::LinkEmuConfig link = opt.link.value_or(linkemu::LinkEmuConfig{});
  if (const std::string e = linkemu::check(link); !e.empty()) {
    std::fprintf(stderr, "gcmsc-umi simulate: link: %s\n", e.c_str());
    return 2;
  }
  if (!sodiumInit()) {
    std::fprintf(stderr, "gcmsc-umi simulate: libsodium cannot be initialised\n");
    return 2;
  }
  printLink(link);
  PredictFiles files;
  int rc = 0;
  const std::unique_ptr<sim::WorldRunner> prepared = preparePrediction(seq, opt, files, &rc);
  if (!prepared) return rc;
  sim::WorldRunner& runner = *prepared;

  const Key key = lockstepKey();
  SodiumMac mac(key);
  RemoteSite site(mac, mac, RemoteConfig{}, kEpoch);
  sim::WorldPrimitiveHost host(runner);
  sim::WorldGripperHost gripper(runner);
  site.setGripper(&gripper);
  linkemu::LinkEmuConfig down = link;
  down.seed = downlinkSeed(link.seed);
  host::LockstepUplink net(link, down);
  const SendOptions so = stationOptions(link);
  StationLink sl;
  if (!sl.openLockstep(so, key, net)) return 2;

  std::vector<StepOutcome> local;
  std::vector<StepOutcome>& outs = outcomes ? *outcomes : local;
  outs.assign(seq.steps.size(), StepOutcome{});
  for (std::size_t i = 0; i < seq.steps.size(); ++i) outs[i].label = seq.steps[i].label;
  StepWatch watch(seq, runner, site, files, outs);
  SendStepper send(seq, so, sl);
  const double t0 = runner.time();
  sl.setNow(0.0);
  if (!send.begin()) return 2;
  std::optional<int> end;
  double end_at = 0.0;
  for (;;) {
    const bool cartesian = runner.tick();
    const double now = runner.time() - t0;
    if (!runner.faulted()) {
      watch.afterPlant(now, cartesian);
      net.remoteCycle(now, site, host);
      if (const std::string c = host.takeChange(); !c.empty())
        std::printf("predict: world %s\n", c.c_str());
    }
    if (runner.faulted()) {
      std::printf(
          "predict: at %.3f s: %s\n", now,
          runner.faultText().empty() ? runner.finish().error.c_str() : runner.faultText().c_str());
      return 4;
    }
    watch.afterRemote(now);
    if (!end) {
      sl.setNow(now);
      end = send.step(now);
      end_at = now;
    } else if ((!watch.busy() && site.queueDepth() == 0) || now > end_at + kAfterSession) {
      break;
    }
  }
  std::printf("predict: send ended at %.3f s with exit %d: %s\n", end_at, *end,
              sl.endWhy().c_str());
  if (send_end) *send_end = std::to_string(*end) + " (" + firstClause(sl.endWhy()) + ")";
  files.finish();
  for (const StepOutcome& o : outs)
    if (!o.ran || !o.accepted) return 1;
  return 0;
}

}  // namespace gcmsc::umi
