// gcmsc-sim --remote: core's RemoteSite over UDP on host_sim's MuJoCo plant (remote.cpp).
#pragma once

#include <string>

#include "core/uplink/remote_site.hpp"
#include "host_sim/linkemu/link_emu.hpp"
#include "host_sim/sim/world.hpp"

namespace gcmsc::sim {

struct RemoteOptions {
  std::string listen = "127.0.0.1:4610";
  std::string key1, key2;  ///< key files of stations 1 and 2 (gcmsc-umi keygen)
  uplink::RemoteConfig remote;
  linkemu::LinkEmuConfig emu;  ///< downlink emulation (the stations emulate their uplink)
  double speed = 1.0;          ///< simulated seconds per wall-clock second
  double exit_after = 0.0;     ///< stop after this much simulated time [s] (0: never)
  bool direct = false;         ///< bypass the CAN layer
  std::string out_dir;         ///< log.csv of every primitive, result.json of the last
};

/// Serves the stations until SIGINT/SIGTERM or exit_after, on the simulated world `world` (a
/// world file, or worldOfScene(SCENE.toml)). Exit code: 0 stopped, 2 bad options or keys or
/// address, 3 the simulation diverged (or a scene change failed), 4 the scene could not be
/// built.
int runRemote(const World& world, const RemoteOptions& opt);

}  // namespace gcmsc::sim
