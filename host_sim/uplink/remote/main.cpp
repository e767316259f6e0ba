// gcmsc-uplink-remote: a remote site over UDP for the uplink, running core's RemoteSite with the
// real gcmsc::Gcmsc on the ideal kinematic plant (host_sim/uplink/kinematic_plant.hpp), paced by
// the wall clock. It is not a physics simulation: `gcmsc-sim SCENE.toml --remote` hosts the same
// RemoteSite on host_sim's MuJoCo plant.
//
//   gcmsc-uplink-remote --listen HOST:PORT --key1 FILE [--key2 FILE] [--status-period S]
//       [--link-timeout S] [--delay S] [--jitter S] [--loss P] [--seed N] [--exit-after S]
// --delay/--jitter/--loss emulate the downlink (remote -> stations); the stations emulate
// their uplink themselves (gcmsc-umi send --delay ...).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/uplink/remote_site.hpp"
#include "host_sim/uplink/kinematic_plant.hpp"
#include "host_sim/uplink/remote_transport.hpp"

namespace {

using namespace gcmsc::uplink;
using host::wallNow;

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "127.0.0.1:4610", key1, key2;
  RemoteConfig rc;
  gcmsc::linkemu::LinkEmuConfig emu;
  double exit_after = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    auto num = [&](double& out) {
      const char* v = val();
      char* end = nullptr;
      if (!v) return false;
      out = std::strtod(v, &end);
      return *end == '\0' && end != v;
    };
    bool ok = true;
    double seed = 1;
    if (a == "--listen") {
      const char* v = val();
      ok = v;
      if (v) listen = v;
    } else if (a == "--key1") {
      const char* v = val();
      ok = v;
      if (v) key1 = v;
    } else if (a == "--key2") {
      const char* v = val();
      ok = v;
      if (v) key2 = v;
    } else if (a == "--status-period")
      ok = num(rc.status_period) && rc.status_period > 0;
    else if (a == "--link-timeout")
      ok = num(rc.link.link_timeout) && rc.link.link_timeout > 0;
    else if (a == "--rto")
      ok = num(rc.link.rto) && rc.link.rto > 0;
    else if (a == "--delay")
      ok = num(emu.delay);
    else if (a == "--jitter")
      ok = num(emu.jitter);
    else if (a == "--loss")
      ok = num(emu.loss);
    else if (a == "--seed") {
      ok = num(seed);
      emu.seed = static_cast<std::uint64_t>(seed);
    } else if (a == "--exit-after")
      ok = num(exit_after);
    else
      ok = false;
    if (!ok) {
      std::fprintf(stderr, "gcmsc-uplink-remote: bad or incomplete argument '%s'\n", a.c_str());
      return 2;
    }
  }
  host::RemoteTransport link;
  std::string err;
  if (!link.open({listen, key1, key2, rc, emu}, err)) {
    std::fprintf(stderr, "gcmsc-uplink-remote: %s\n", err.c_str());
    return 2;
  }
  host::installStopSignals();
  RemoteSite* remote = &link.site();
  host::KinematicPlant plant;
  std::printf("gcmsc-uplink-remote: listening on %s (kinematic plant, real gcmsc core)\n",
              link.address().c_str());
  std::fflush(stdout);
  const double t0 = wallNow();
  double next_tick = 0;
  RemoteState last_state = RemoteState::kIdle;
  while (!host::stopRequested()) {
    const double now = wallNow() - t0;
    if (exit_after > 0 && now > exit_after) break;
    (void)link.receive(now, std::max(0.0, next_tick - now));
    link.flush(now);
    if (now >= next_tick) {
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
  const RemoteCounters& n = remote->counters();
  std::printf("gcmsc-uplink-remote: stopped; %s; %u primitives run, %u link-loss stops\n",
              link.stationSummary().c_str(), n.started, n.link_loss_stops);
  return 0;
}
