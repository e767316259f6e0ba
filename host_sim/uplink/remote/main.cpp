// gcmsc-uplink-remote: a remote site over UDP for the uplink, running core's RemoteSite with the
// real gcmsc::Gcmsc on the ideal kinematic plant (host_sim/uplink/kinematic_plant.hpp), paced by
// the wall clock. It is not a physics simulation: `gcmsc-sim SCENE.toml --remote` hosts the same
// RemoteSite on host_sim's MuJoCo plant.
//
//   gcmsc-uplink-remote --listen HOST:PORT --key1 FILE [--key2 FILE] [--status-period S]
//       [--link-timeout S] [--delay S] [--jitter S] [--loss P] [--seed N] [--exit-after S]
// --delay/--jitter/--loss emulate the downlink (remote -> stations); the stations emulate
// their uplink themselves (gcmsc-umi send --delay ...).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/uplink/remote_site.hpp"
#include "host_sim/uplink/kinematic_plant.hpp"
#include "host_sim/uplink/remote_transport.hpp"

namespace {

using namespace gcmsc::uplink;
using host::wallNow;

struct Args {
  std::string listen = "127.0.0.1:4610", key1, key2;
  RemoteConfig rc;
  gcmsc::linkemu::LinkEmuConfig emu;
  double exit_after = 0;
};

// The command line into a; false (the bad argument printed) if it is not understood.
bool parseArgs(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    auto num = [&](double& out) {
      const char* v = val();
      char* end = nullptr;
      if (!v) return false;
      out = std::strtod(v, &end);
      return *end == '\0' && end != v;
    };
    auto text = [&](std::string& out) {
      const char* v = val();
      if (v) out = v;
      return v != nullptr;
    };
    bool ok = true;
    double seed = 1;
    if (arg == "--listen")
      ok = text(a.listen);
    else if (arg == "--key1")
      ok = text(a.key1);
    else if (arg == "--key2")
      ok = text(a.key2);
    else if (arg == "--status-period")
      ok = num(a.rc.status_period) && a.rc.status_period > 0;
    else if (arg == "--link-timeout")
      ok = num(a.rc.link.link_timeout) && a.rc.link.link_timeout > 0;
    else if (arg == "--rto")
      ok = num(a.rc.link.rto) && a.rc.link.rto > 0;
    else if (arg == "--delay")
      ok = num(a.emu.delay);
    else if (arg == "--jitter")
      ok = num(a.emu.jitter);
    else if (arg == "--loss")
      ok = num(a.emu.loss);
    else if (arg == "--seed") {
      ok = num(seed);
      a.emu.seed = static_cast<std::uint64_t>(seed);
    } else if (arg == "--exit-after")
      ok = num(a.exit_after);
    else
      ok = false;
    if (!ok) {
      std::fprintf(stderr, "gcmsc-uplink-remote: bad or incomplete argument '%s'\n", arg.c_str());
      return false;
    }
  }
  return true;
}

// Serves the stations until a stop signal or exit_after [s]: datagrams while waiting for the
// next tick, one remote-site tick per Cartesian period of the running primitive (10 ms idle).
void serve(host::RemoteTransport& link, double exit_after) {
  RemoteSite* remote = &link.site();
  host::KinematicPlant plant;
  const double t0 = wallNow();
  double next_tick = 0;
  RemoteState last_state = RemoteState::kIdle;
  while (!host::stopRequested()) {
    const double now = wallNow() - t0;
    if (exit_after > 0 && now > exit_after) break;
    (void)link.receive(now, std::max(0.0, next_tick - now));
    link.flush(now);
    if (now < next_tick) continue;
    const double period =
        plant.primitive().running() ? plant.primitive().params().system.cartesianPeriod : 0.01;
    next_tick += period;
    if (next_tick < now) next_tick = now + period;  // overrun: do not try to catch up
    (void)plant.step();
    remote->tick(now, plant.host(), link.port());
    if (remote->state() != last_state) {
      last_state = remote->state();
      std::printf("[%8.2f s] remote %s (command %u, authority %u, queue %zu)\n", now,
                  toString(last_state), remote->currentCommand(), unsigned(remote->authority()),
                  remote->queueDepth());
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parseArgs(argc, argv, a)) return 2;
  host::RemoteTransport link;
  std::string err;
  if (!link.open({a.listen, a.key1, a.key2, a.rc, a.emu}, err)) {
    std::fprintf(stderr, "gcmsc-uplink-remote: %s\n", err.c_str());
    return 2;
  }
  host::installStopSignals();
  std::printf("gcmsc-uplink-remote: listening on %s (kinematic plant, real gcmsc core)\n",
              link.address().c_str());
  std::fflush(stdout);
  serve(link, a.exit_after);
  link.flushRejectLog();
  const RemoteCounters& n = link.site().counters();
  std::printf("gcmsc-uplink-remote: stopped; %s; %u primitives run, %u link-loss stops\n",
              link.stationSummary().c_str(), n.started, n.link_loss_stops);
  return 0;
}
