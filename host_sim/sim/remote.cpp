// gcmsc-sim --remote: the remote site of the uplink (docs/uplink.md) on host_sim's MuJoCo plant.
// core's RemoteSite (the same object the board runs) drives a WorldRunner (world.hpp): commands
// from the stations start primitives with their parameter sets, one after the other, on the
// remote's own simulated world (its scenes, gripper actions and hand-controller scripts per
// primitive; a SCENE.toml is a world of one scene, the hand controller at rest); the remote ticks
// once per Cartesian cycle after the primitive's step, in lockstep with the plant. Its clock is the
// plant's simulated time since the end of the settle; --speed K paces it to K times the wall clock
// (the stations must run their clocks K times faster too: gcmsc-umi send --time-scale K), so an 8 s
// round trip costs 8/K s of wall time.
#include "host_sim/sim/remote.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "core/uplink/remote_site.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "host_sim/uplink/remote_transport.hpp"

namespace gcmsc::sim {
namespace {

using namespace gcmsc::uplink;
using host::wallNow;

/// The remote's PrimitiveHost: the world runner's primitive on the MuJoCo plant.
class RunnerHost final : public PrimitiveHost {
 public:
  explicit RunnerHost(WorldRunner& r) : r_(r) {}
  [[nodiscard]] ValidationError start(const GcmscParams& p) override {
    // The previous primitive's final status, for the result line printed after this tick.
    prev_ = r_.status();
    prev_env_ = r_.envValue();
    prev_unit_ = r_.progress().env_unit;
    started_ = true;
    const ValidationError e = r_.start(p);
    if (!r_.lastChange().empty()) change_ = r_.lastChange();
    return e;
  }
  /// The scene change of the last start (printed by the loop), then cleared.
  std::string takeChange() { return std::exchange(change_, std::string()); }
  void abort(GcmscResult cause) override { r_.abort(cause); }
  [[nodiscard]] const GcmscStatus& status() const override { return r_.status(); }
  /// The status of the primitive that ended last: the one before a start() during the tick
  /// (then cleared), else the current one.
  const GcmscStatus& ended() const { return started_ ? prev_ : r_.status(); }
  /// Its environment value and unit (the scene may have changed since).
  double endedEnv() const { return started_ ? prev_env_ : r_.envValue(); }
  const std::string& endedUnit() const { return started_ ? prev_unit_ : r_.progress().env_unit; }
  void clearStarted() { started_ = false; }

 private:
  WorldRunner& r_;
  GcmscStatus prev_;
  double prev_env_ = 0.0;
  std::string prev_unit_;
  std::string change_;
  bool started_ = false;
};

int fail(const std::string& msg) {
  std::fprintf(stderr, "gcmsc-sim --remote: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int runRemote(const World& world, const RemoteOptions& o) {
  if (!(o.speed > 0)) return fail("--speed must be > 0");
  host::RemoteTransport link;
  std::string err;
  if (!link.open({o.listen, o.key1, o.key2, o.remote, o.emu}, err)) return fail(err);

  // The remote site's world is its own configuration (a world file, or SCENE.toml's env,
  // [scene] and gripper with the hand controller at rest): a station's commands carry only
  // parameter sets, no scene and no hand-controller input.
  RunOptions ro;
  ro.direct = o.direct;
  ro.out_dir = o.out_dir;
  ro.max_sim_time_s = 1e12;  // the primitives' own time limits end them
  WorldRunner runner(world, ro);
  if (!runner.setup()) {
    std::fprintf(stderr, "gcmsc-sim --remote: %s: %s\n", runner.progress().result.c_str(),
                 runner.progress().error.c_str());
    return 4;
  }
  RunnerHost host(runner);
  RemoteSite* remote = &link.site();
  host::installStopSignals();
  const taskfile::Task& first = *world.parts.front().scene;
  if (world.file.empty()) {
    std::printf(
        "gcmsc-sim --remote: listening on %s (scene '%s' from %s, MuJoCo plant, %s path, speed "
        "%gx real time)\n",
        link.address().c_str(), first.env.c_str(), first.file.c_str(), o.direct ? "direct" : "CAN",
        o.speed);
  } else {
    std::printf(
        "gcmsc-sim --remote: listening on %s (world '%s' from %s, %zu parts, first scene '%s', "
        "MuJoCo plant, %s path, speed %gx real time)\n%s",
        link.address().c_str(), world.name.c_str(), world.file.c_str(), world.parts.size(),
        first.env.c_str(), o.direct ? "direct" : "CAN", o.speed, world.describe().c_str());
  }
  std::fflush(stdout);

  const double sim0 = runner.time();
  const double wall0 = wallNow();
  RemoteState last_state = RemoteState::kIdle;
  std::uint32_t running_id = 0, results_seen = 0;
  int rc = 0;
  while (!host::stopRequested()) {
    if (!runner.tick()) continue;  // not a Cartesian cycle: the plant only
    if (runner.faulted()) {
      const std::string why =
          runner.faultText().empty() ? runner.finish().error : runner.faultText();
      std::printf("gcmsc-sim --remote: the simulation diverged (%s); stopping\n", why.c_str());
      rc = 3;
      break;
    }
    const double now = runner.time() - sim0;
    if (o.exit_after > 0 && now > o.exit_after) break;
    // Pace: simulated time runs at `speed` times the wall clock; wait for datagrams meanwhile.
    const double target = wall0 + now / o.speed;
    for (;;) {
      const double wait = target - wallNow();
      if (!link.receive(now, wait > 0 ? wait : 0.0) && wait <= 0) break;
    }
    link.flush(now);
    remote->tick(now, host, link.port());
    if (remote->counters().results != results_seen) {
      results_seen = remote->counters().results;
      const GcmscStatus& st = host.ended();
      std::printf("[%8.2f s] result #%u: %s after %.2f s (%u cycles), env %.3f %s\n", now,
                  running_id, toString(st.result), st.time, unsigned(st.cycle), host.endedEnv(),
                  host.endedUnit().c_str());
    }
    host.clearStarted();
    if (const std::string c = host.takeChange(); !c.empty())
      std::printf("[%8.2f s] world %s\n", now, c.c_str());
    if (remote->state() != last_state || remote->currentCommand() != running_id) {
      last_state = remote->state();
      running_id = remote->currentCommand();
      std::printf("[%8.2f s] remote %s (command %u, authority %u, queue %zu)\n", now,
                  toString(last_state), running_id, unsigned(remote->authority()),
                  remote->queueDepth());
    }
    std::fflush(stdout);
  }
  if (rc == 0 && !o.out_dir.empty()) (void)runner.finish();  // result.json of the last primitive
  const RemoteCounters& n = remote->counters();
  std::printf(
      "gcmsc-sim --remote: stopped at %.2f s simulated (%.2f s wall), env %.3f %s; %s; %u "
      "primitives run, %u results, %u flushed, %u link-loss stops\n",
      runner.time() - sim0, wallNow() - wall0, runner.envValue(),
      runner.progress().env_unit.c_str(), link.stationSummary().c_str(), n.started, n.results,
      n.flushed, n.link_loss_stops);
  std::fflush(stdout);
  return rc;
}

}  // namespace gcmsc::sim
