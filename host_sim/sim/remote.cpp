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

#include "core/uplink/remote_site.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "host_sim/sim/world_hosts.hpp"
#include "host_sim/uplink/remote_transport.hpp"

namespace gcmsc::sim {
namespace {

using namespace gcmsc::uplink;
using host::wallNow;

int fail(const std::string& msg) {
  std::fprintf(stderr, "gcmsc-sim --remote: %s\n", msg.c_str());
  return 2;
}

const char* pathName(const RemoteOptions& o) {
  return o.direct ? "direct" : "CAN";
}

void printListening(const World& world, const host::RemoteTransport& link, const RemoteOptions& o) {
  const taskfile::Scene& first = world.parts.front().scene->scene;
  if (world.file.empty()) {
    std::printf(
        "gcmsc-sim --remote: listening on %s (scene '%s' from %s, MuJoCo plant, %s path, speed "
        "%gx real time)\n",
        link.address().c_str(), first.env.c_str(), first.file.c_str(), pathName(o), o.speed);
  } else {
    std::printf(
        "gcmsc-sim --remote: listening on %s (world '%s' from %s, %zu parts, first scene '%s', "
        "MuJoCo plant, %s path, speed %gx real time)\n%s",
        link.address().c_str(), world.name.c_str(), world.file.c_str(), world.parts.size(),
        first.env.c_str(), pathName(o), o.speed, world.describe().c_str());
  }
  std::fflush(stdout);
}

/// The remote site's loop: each Cartesian cycle of the runner, the datagrams that arrived by
/// then (paced to speed times the wall clock), the remote's tick, and a line for what changed.
class Serve {
 public:
  Serve(WorldRunner& runner, host::RemoteTransport& link, WorldPrimitiveHost& host,
        const RemoteOptions& o)
      : runner_(runner), link_(link), host_(host), o_(o), remote_(link.site()) {}

  /// Until a stop signal or exit_after. Exit code: 0, or 3 when the plant diverged.
  int run() {
    while (!host::stopRequested()) {
      if (!runner_.tick()) continue;  // not a Cartesian cycle: the plant only
      if (runner_.faulted()) {
        const std::string why =
            runner_.faultText().empty() ? runner_.finish().error : runner_.faultText();
        std::printf("gcmsc-sim --remote: the simulation diverged (%s); stopping\n", why.c_str());
        return 3;
      }
      const double now = runner_.time() - sim0_;
      if (o_.exit_after > 0 && now > o_.exit_after) break;
      receiveUntil(now);
      link_.flush(now);
      remote_.tick(now, host_, link_.port());
      printChanges(now);
      std::fflush(stdout);
    }
    return 0;
  }

  void printSummary() {
    link_.flushRejectLog();
    const RemoteCounters& n = remote_.counters();
    std::printf(
        "gcmsc-sim --remote: stopped at %.2f s simulated (%.2f s wall), env %.3f %s; %s; %u "
        "primitives run, %u results, %u flushed, %u link-loss stops\n",
        runner_.time() - sim0_, wallNow() - wall0_, runner_.envValue(),
        runner_.progress().env_unit.c_str(), link_.stationSummary().c_str(), n.started, n.results,
        n.flushed, n.link_loss_stops);
    std::fflush(stdout);
  }

 private:
  // Pace: simulated time runs at `speed` times the wall clock; wait for datagrams meanwhile.
  void receiveUntil(double now) {
    const double target = wall0_ + now / o_.speed;
    for (;;) {
      const double wait = target - wallNow();
      if (!link_.receive(now, wait > 0 ? wait : 0.0) && wait <= 0) break;
    }
  }

  // A result, a scene change, the remote's state or command.
  void printChanges(double now) {
    if (remote_.counters().results != results_seen_) {
      results_seen_ = remote_.counters().results;
      const GcmscStatus& st = host_.ended();
      std::printf("[%8.2f s] result #%u: %s after %.2f s (%u cycles), env %.3f %s\n", now,
                  running_id_, toString(st.result), st.time, unsigned(st.cycle), host_.endedEnv(),
                  host_.endedUnit().c_str());
    }
    if (remote_.counters().gripper_started != grips_started_) {
      grips_started_ = remote_.counters().gripper_started;
      std::printf("[%8.2f s] gripper command #%u started\n", now, remote_.currentCommand());
    }
    if (remote_.counters().gripper_results != grips_seen_) {
      grips_seen_ = remote_.counters().gripper_results;
      const board::GripperCommand& g = runner_.runner().gripper();
      std::printf("[%8.2f s] gripper result: %s after %.2f s, width %.1f mm, force %.1f N\n", now,
                  board::toString(g.result()), g.elapsed(), 1000.0 * g.finalWidth(),
                  g.finalForce());
    }
    host_.clearStarted();
    if (const std::string c = host_.takeChange(); !c.empty())
      std::printf("[%8.2f s] world %s\n", now, c.c_str());
    if (remote_.state() != last_state_ || remote_.currentCommand() != running_id_) {
      last_state_ = remote_.state();
      running_id_ = remote_.currentCommand();
      std::printf("[%8.2f s] remote %s (command %u, authority %u, queue %zu)\n", now,
                  toString(last_state_), running_id_, unsigned(remote_.authority()),
                  remote_.queueDepth());
    }
  }

  WorldRunner& runner_;
  host::RemoteTransport& link_;
  WorldPrimitiveHost& host_;
  const RemoteOptions& o_;
  RemoteSite& remote_;
  const double sim0_ = runner_.time();
  const double wall0_ = wallNow();
  RemoteState last_state_ = RemoteState::kIdle;
  std::uint32_t running_id_ = 0, results_seen_ = 0, grips_started_ = 0, grips_seen_ = 0;
};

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
  WorldPrimitiveHost host(runner);
  WorldGripperHost gripper(runner);
  link.site().setGripper(&gripper);
  host::installStopSignals();
  printListening(world, link, o);

  Serve serve(runner, link, host, o);
  const int rc = serve.run();
  if (rc == 0 && !o.out_dir.empty()) (void)runner.finish();  // result.json of the last primitive
  serve.printSummary();
  return rc;
}

}  // namespace gcmsc::sim
