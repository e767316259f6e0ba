// gcmsc-sim TASK.toml [--out DIR] [--cartesian-period-ms N] [--direct] [--can-log FILE]
// Runs one task of the paper in simulation (MuJoCo PUMA 560 + task environment) and prints the
// result. By default the sensors and amplifiers are reached over the simulated CAN buses
// (host_sim/can); --direct bypasses them; --can-log writes every frame in candump log format.
// Exit status: 0 the task ran (whatever its result code), 2 bad arguments or an invalid
// task file (nothing simulated), 3 the simulation diverged (log kept), 4 it could not start.
//
// gcmsc-sim SCENE.toml --remote --key1 FILE [--key2 FILE] [--listen HOST:PORT] [--speed K]
//     [--status-period S] [--link-timeout S] [--rto S] [--delay S] [--jitter S] [--loss P]
//     [--seed N] [--exit-after S] [--direct] [--out DIR]
// gcmsc-sim --remote --world WORLD.toml [the same options]
// Remote mode (host_sim/sim/remote.cpp, docs/uplink.md): a remote site over UDP on this plant;
// SCENE.toml gives the scene (env, [scene], gripper; the hand controller at rest), or
// WORLD.toml the remote's world (host_sim/sim/world.hpp: the scene, gripper action and operator
// script of each primitive); the stations send the primitives.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "host_sim/sim/remote.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "host_sim/taskfile/taskfile.hpp"

int main(int argc, char** argv) {
  std::string path, out, can_log, world_file;
  bool direct = false, remote = false;
  double period_ms = 0.0;
  gcmsc::sim::RemoteOptions ro;
  bool remote_opt = false;  // a remote-mode option was given
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // Remote-mode options.
    auto text = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    auto num = [&](double& out) {
      if (i + 1 >= argc) return false;
      char* end = nullptr;
      const char* v = argv[++i];
      out = std::strtod(v, &end);
      return end != v && *end == '\0';
    };
    double seed = 0;
    bool ok = true, is_remote_opt = true;
    if (a == "--listen")
      ok = text(ro.listen);
    else if (a == "--key1")
      ok = text(ro.key1);
    else if (a == "--key2")
      ok = text(ro.key2);
    else if (a == "--speed")
      ok = num(ro.speed) && ro.speed > 0;
    else if (a == "--status-period")
      ok = num(ro.remote.status_period) && ro.remote.status_period > 0;
    else if (a == "--link-timeout")
      ok = num(ro.remote.link.link_timeout) && ro.remote.link.link_timeout > 0;
    else if (a == "--rto")
      ok = num(ro.remote.link.rto) && ro.remote.link.rto > 0;
    else if (a == "--delay")
      ok = num(ro.emu.delay);
    else if (a == "--jitter")
      ok = num(ro.emu.jitter);
    else if (a == "--loss")
      ok = num(ro.emu.loss);
    else if (a == "--seed") {
      ok = num(seed) && seed >= 0;
      ro.emu.seed = static_cast<std::uint64_t>(seed);
    } else if (a == "--exit-after")
      ok = num(ro.exit_after) && ro.exit_after >= 0;
    else if (a == "--world")
      ok = text(world_file);
    else
      is_remote_opt = false;
    if (is_remote_opt) {
      remote_opt = true;
      if (!ok) {
        std::fprintf(stderr, "gcmsc-sim: %s: missing or bad value\n", a.c_str());
        return 2;
      }
      continue;
    }
    if (a == "--remote") {
      remote = true;
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--cartesian-period-ms" && i + 1 < argc) {
      char* end = nullptr;
      period_ms = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(period_ms >= 1.0 && period_ms <= 100.0) ||
          period_ms != static_cast<double>(static_cast<long>(period_ms))) {
        std::fprintf(stderr, "gcmsc-sim: --cartesian-period-ms: a whole number 1..100, got '%s'\n",
                     argv[i]);
        return 2;
      }
    } else if (a == "--direct") {
      direct = true;
    } else if (a == "--can-log" && i + 1 < argc) {
      can_log = argv[++i];
    } else if (a == "-h" || a == "--help") {
      std::printf(
          "usage: gcmsc-sim TASK.toml [--out DIR] [--cartesian-period-ms N] [--direct] "
          "[--can-log FILE]\n"
          "       gcmsc-sim SCENE.toml --remote --key1 FILE [--key2 FILE] [--listen HOST:PORT]\n"
          "                 [--speed K] [--status-period S] [--link-timeout S] [--rto S]\n"
          "                 [--delay S] [--jitter S] [--loss P] [--seed N] [--exit-after S]\n"
          "                 [--direct] [--out DIR]\n"
          "       gcmsc-sim --remote --world WORLD.toml --key1 FILE [the same options]\n");
      return 0;
    } else if (path.empty() && a.rfind("--", 0) != 0) {
      path = a;
    } else {
      std::fprintf(stderr, "gcmsc-sim: unexpected argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (remote_opt && !remote) {
    std::fprintf(stderr, "gcmsc-sim: --listen, --key1, --speed, --world, ... need --remote\n");
    return 2;
  }
  // Both remote forms (--world FILE, SCENE.toml --remote): the stations send the parameter
  // sets, so a run's own period and CAN log do not apply; the plant path and output do.
  const auto remoteOptionsOk = [&]() {
    if (!can_log.empty() || period_ms > 0) {
      std::fprintf(stderr,
                   "gcmsc-sim: --remote runs the stations' parameter sets: no --can-log or "
                   "--cartesian-period-ms\n");
      return false;
    }
    ro.direct = direct;
    ro.out_dir = out;
    return true;
  };
  if (remote && !world_file.empty()) {
    if (!path.empty()) {
      std::fprintf(stderr,
                   "gcmsc-sim: --world gives the remote's scenes: no SCENE.toml as well ('%s')\n",
                   path.c_str());
      return 2;
    }
    const auto w = gcmsc::sim::loadWorld(world_file);
    if (!w.ok()) {
      std::fprintf(stderr, "%sgcmsc-sim: invalid world file, nothing simulated\n",
                   w.errorText().c_str());
      return 2;
    }
    if (!remoteOptionsOk()) return 2;
    return gcmsc::sim::runRemote(*w.world, ro);
  }
  if (path.empty()) {
    std::fprintf(stderr,
                 "usage: gcmsc-sim TASK.toml [--out DIR] [--cartesian-period-ms N] "
                 "[--direct] [--can-log FILE]\n");
    return 2;
  }
  const auto loaded = gcmsc::taskfile::loadFile(path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s", loaded.errorText().c_str());
    std::fprintf(stderr, "gcmsc-sim: invalid task file, nothing simulated\n");
    return 2;
  }
  if (remote) {
    if (!remoteOptionsOk()) return 2;
    return gcmsc::sim::runRemote(gcmsc::sim::worldOfScene(*loaded.task), ro);
  }
  if (direct && !can_log.empty()) {
    std::fprintf(stderr, "gcmsc-sim: --can-log needs the CAN path, not --direct\n");
    return 2;
  }
  gcmsc::sim::RunOptions opt;
  opt.out_dir = out;
  opt.direct = direct;
  opt.can_log = can_log;
  opt.progress = true;
  opt.cartesian_period_s = period_ms / 1000.0;
  const auto r = gcmsc::sim::runTask(*loaded.task, opt);
  const double period =
      period_ms > 0 ? period_ms / 1000.0 : loaded.task->params.system.cartesianPeriod;
  std::printf("%s", gcmsc::sim::resultJson(*loaded.task, r, period).c_str());
  if (r.result == "sim_diverged") return 3;
  if (!r.started) {
    std::fprintf(stderr, "gcmsc-sim: %s\n", r.error.c_str());
    return 4;
  }
  return 0;
}
