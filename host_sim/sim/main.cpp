// gcmsc-sim TASK.toml [--out DIR] [--cartesian-period-ms N] [--direct] [--can-log FILE]
//     [--set SECTION.KEY=VALUE]... [--states [--states-fps N]] [--view [--view-speed K]
//     [--view-size WxH] [--view-close] [--view-screenshot FILE]]
// Runs one task of the paper in simulation (MuJoCo PUMA 560 + task environment) and prints the
// result. By default the sensors and amplifiers are reached over the simulated CAN buses
// (host_sim/can); --direct bypasses them; --can-log writes every frame in candump log format.
// --set replaces one task-file value (a TOML value, checked like the file's own: a variant of a
// task without a copy of its file). --states writes states.csv and scene.xml beside log.csv (what
// gcmsc-render draws the video from); --view runs the task in a window paced to the wall clock
// (host_sim/view).
// Exit status: 0 the task ran (whatever its result code), 2 bad arguments or an invalid
// task file, its [scene] values and --set values included (nothing simulated), 3 the simulation
// diverged (log kept), 4 it could not start.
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
#include <memory>
#include <string>
#include <vector>

#include "host_sim/sim/remote.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/view/sim_view.hpp"

namespace {

constexpr int kContinue = -1;  // parseArgs: go on and run

struct Args {
  std::string path, out, can_log, world_file;
  std::vector<std::string> overrides;  ///< --set SECTION.KEY=VALUE, in order
  bool direct = false, remote = false;
  double period_ms = 0.0;
  bool view = false, states = false;  ///< --view, --states
  gcmsc::view::ViewRun vr;            ///< --view-speed, --view-close, --view-screenshot
  double states_fps = 25.0;
  gcmsc::sim::RemoteOptions ro;
  bool remote_opt = false;  // a remote-mode option was given
};

/// A remote-mode option at argv[i] (its value taken, i advanced): false if a is none; ok: its
/// value was there and valid.
bool remoteOption(const std::string& a, int& i, int argc, char** argv, Args& g, bool& ok) {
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
  gcmsc::sim::RemoteOptions& ro = g.ro;
  double seed = 0;
  ok = true;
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
    ok = text(g.world_file);
  else
    return false;
  return true;
}

/// --cartesian-period-ms's value: a whole number of ms in 1..100.
bool periodMs(const char* v, double& out) {
  char* end = nullptr;
  out = std::strtod(v, &end);
  if (*end != '\0' || !(out >= 1.0 && out <= 100.0) ||
      out != static_cast<double>(static_cast<long>(out))) {
    std::fprintf(stderr, "gcmsc-sim: --cartesian-period-ms: a whole number 1..100, got '%s'\n", v);
    return false;
  }
  return true;
}

void printHelp() {
  std::printf(
      "usage: gcmsc-sim TASK.toml [--out DIR] [--cartesian-period-ms N] [--direct] "
      "[--can-log FILE]\n"
      "                 [--set SECTION.KEY=VALUE]... [--states [--states-fps N]]\n"
      "                 [--view [--view-speed K] [--view-size WxH] [--view-close]\n"
      "                 [--view-screenshot FILE]]\n"
      "       gcmsc-sim SCENE.toml --remote --key1 FILE [--key2 FILE] [--listen HOST:PORT]\n"
      "                 [--speed K] [--status-period S] [--link-timeout S] [--rto S]\n"
      "                 [--delay S] [--jitter S] [--loss P] [--seed N] [--exit-after S]\n"
      "                 [--direct] [--out DIR]\n"
      "       gcmsc-sim --remote --world WORLD.toml --key1 FILE [the same options]\n"
      "\n"
      "Runs one task file (tasks/README.md) on the simulated PUMA 560 in its scene and prints\n"
      "its result.json.\n"
      "  --out DIR                 write log.csv and result.json to DIR\n"
      "  --cartesian-period-ms N   Cartesian loop period, whole ms 1..100 (default: the file's)\n"
      "  --direct                  sensors and amplifiers without the simulated CAN buses\n"
      "  --can-log FILE            every CAN frame in candump log format (CAN path only)\n"
      "  --states                  also write states.csv and scene.xml to DIR (what gcmsc-render\n"
      "                            draws the run's video from; log.csv is unchanged)\n"
      "  --states-fps N            states.csv rows per simulated second (default 25)\n"
      "  --view                    run in real time in a window (needs a display): left drag\n"
      "                            turns, right drag moves, wheel zooms; space pause, right\n"
      "                            arrow one step, R restart, Esc/Q quit\n"
      "  --view-speed K            pace K simulated seconds per wall second (default 1)\n"
      "  --view-size WxH           the window's size in pixels (default 960x720)\n"
      "  --view-close              close the window when the task ends (SIGINT, SIGTERM and\n"
      "                            Esc/Q close it too, the run ending with operator_stop)\n"
      "  --view-screenshot FILE    write the window's last picture as a PPM at the end\n"
      "  --set SECTION.KEY=VALUE   replace (or add) one task-file value before it is read;\n"
      "                            VALUE is TOML as the file writes it, e.g.\n"
      "                            --set monitor.posThreshold=120 --set scene.door_open_deg=10\n"
      "                            --set 'sensor.force.forceSetpoints=[0,0,-20,0,0,0]';\n"
      "                            checked like the file (an invalid value exits 2); repeatable\n"
      "  --remote                  a remote site over UDP (docs/uplink.md) with its options\n"
      "Exit status: 0 ran (any result code), 2 bad arguments or an invalid task file, [scene]\n"
      "and --set values included (nothing simulated), 3 diverged, 4 could not start.\n");
}

/// The command line into g: kContinue, or the exit code (help printed, or a bad argument).
int parseArgs(int argc, char** argv, Args& g) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    bool ok = true;
    if (remoteOption(a, i, argc, argv, g, ok)) {
      g.remote_opt = true;
      if (!ok) {
        std::fprintf(stderr, "gcmsc-sim: %s: missing or bad value\n", a.c_str());
        return 2;
      }
      continue;
    }
    if (a == "--remote") {
      g.remote = true;
    } else if (a == "--out" && i + 1 < argc) {
      g.out = argv[++i];
    } else if (a == "--cartesian-period-ms" && i + 1 < argc) {
      if (!periodMs(argv[++i], g.period_ms)) return 2;
    } else if (a == "--direct") {
      g.direct = true;
    } else if (a == "--view") {
      g.view = true;
    } else if (a == "--view-size" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%dx%d", &g.vr.width, &g.vr.height) != 2 || g.vr.width < 64 ||
          g.vr.height < 64 || g.vr.width > 4096 || g.vr.height > 4096) {
        std::fprintf(stderr, "gcmsc-sim: --view-size: WxH in 64..4096, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (a == "--view-close") {
      g.vr.close_at_end = true;
    } else if (a == "--view-screenshot" && i + 1 < argc) {
      g.vr.screenshot = argv[++i];
    } else if ((a == "--view-speed" || a == "--states-fps") && i + 1 < argc) {
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(v > 0.0 && v <= 1000.0)) {
        std::fprintf(stderr, "gcmsc-sim: %s: a number in (0, 1000], got '%s'\n", a.c_str(),
                     argv[i]);
        return 2;
      }
      (a == "--view-speed" ? g.vr.speed : g.states_fps) = v;
    } else if (a == "--states") {
      g.states = true;
    } else if (a == "--can-log" && i + 1 < argc) {
      g.can_log = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      g.overrides.push_back(argv[++i]);
    } else if (a == "-h" || a == "--help") {
      printHelp();
      return 0;
    } else if (g.path.empty() && a.rfind("--", 0) != 0) {
      g.path = a;
    } else {
      std::fprintf(stderr, "gcmsc-sim: unexpected argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (g.remote && (g.view || g.states)) {
    std::fprintf(stderr, "gcmsc-sim: --view and --states run one task file, not --remote\n");
    return 2;
  }
  if (g.remote_opt && !g.remote) {
    std::fprintf(stderr, "gcmsc-sim: --listen, --key1, --speed, --world, ... need --remote\n");
    return 2;
  }
  return kContinue;
}

/// Both remote forms (--world FILE, SCENE.toml --remote): the stations send the parameter
/// sets, so a run's own period and CAN log do not apply; the plant path and output do.
bool remoteOptionsOk(Args& g) {
  if (!g.can_log.empty() || g.period_ms > 0) {
    std::fprintf(stderr,
                 "gcmsc-sim: --remote runs the stations' parameter sets: no --can-log or "
                 "--cartesian-period-ms\n");
    return false;
  }
  g.ro.direct = g.direct;
  g.ro.out_dir = g.out;
  return true;
}

/// gcmsc-sim --remote --world WORLD.toml.
int runWorldFile(Args& g) {
  if (!g.path.empty()) {
    std::fprintf(stderr,
                 "gcmsc-sim: --world gives the remote's scenes: no SCENE.toml as well ('%s')\n",
                 g.path.c_str());
    return 2;
  }
  const auto w = gcmsc::sim::loadWorld(g.world_file);
  if (!w.ok()) {
    std::fprintf(stderr, "%sgcmsc-sim: invalid world file, nothing simulated\n",
                 w.errorText().c_str());
    return 2;
  }
  if (!remoteOptionsOk(g)) return 2;
  return gcmsc::sim::runRemote(*w.world, g.ro);
}

/// gcmsc-sim TASK.toml: one task, its result.json on stdout.
int runOneTask(const Args& g, const gcmsc::taskfile::LoadResult& loaded) {
  if (g.direct && !g.can_log.empty()) {
    std::fprintf(stderr, "gcmsc-sim: --can-log needs the CAN path, not --direct\n");
    return 2;
  }
  gcmsc::sim::RunOptions opt;
  opt.out_dir = g.out;
  opt.direct = g.direct;
  opt.can_log = g.can_log;
  opt.progress = true;
  opt.cartesian_period_s = g.period_ms / 1000.0;
  auto states = std::make_shared<gcmsc::view::StatesWriter>();
  if (g.states) {
    if (g.out.empty()) {
      std::fprintf(stderr, "gcmsc-sim: --states needs --out DIR\n");
      return 2;
    }
    opt.observe = gcmsc::view::statesObserver(states, g.out, loaded.task->name, g.states_fps);
  }
  gcmsc::sim::RunResult r;
  if (g.view) {
    std::string err;
    r = gcmsc::view::runViewed(*gcmsc::sim::simTaskOf(loaded), opt, loaded.task->name, g.vr, &err);
    if (!err.empty()) {
      std::fprintf(stderr, "gcmsc-sim: --view: %s\n", err.c_str());
      return 4;
    }
  } else {
    r = gcmsc::sim::runTask(*gcmsc::sim::simTaskOf(loaded), opt);
  }
  states->close();
  const double period =
      g.period_ms > 0 ? g.period_ms / 1000.0 : loaded.task->params.system.cartesianPeriod;
  std::printf("%s",
              gcmsc::sim::resultJson(loaded.task->name, loaded.scene->env, r, period).c_str());
  if (r.result == "sim_diverged") return 3;
  if (!r.started) {
    std::fprintf(stderr, "gcmsc-sim: %s\n", r.error.c_str());
    return 4;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args g;
  const int rc = parseArgs(argc, argv, g);
  if (rc != kContinue) return rc;
  if (g.remote && !g.world_file.empty()) return runWorldFile(g);
  if (g.path.empty()) {
    std::fprintf(stderr,
                 "usage: gcmsc-sim TASK.toml [--out DIR] [--cartesian-period-ms N] "
                 "[--direct] [--can-log FILE]\n");
    return 2;
  }
  const auto loaded = gcmsc::taskfile::loadFile(g.path, g.overrides);
  std::string scene_error;
  bool bad_scene_value = false;
  if (loaded.ok() &&
      !gcmsc::sim::makeSceneOf(*gcmsc::sim::simTaskOf(loaded), &scene_error, &bad_scene_value) &&
      bad_scene_value) {
    std::fprintf(stderr, "%s\n", scene_error.c_str());
    std::fprintf(stderr, "gcmsc-sim: invalid scene, nothing simulated\n");
    return 2;
  }
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s", loaded.errorText().c_str());
    std::fprintf(stderr, "gcmsc-sim: invalid task file, nothing simulated\n");
    return 2;
  }
  if (g.remote) {
    if (!remoteOptionsOk(g)) return 2;
    return gcmsc::sim::runRemote(gcmsc::sim::worldOfScene(*gcmsc::sim::simTaskOf(loaded)), g.ro);
  }
  return runOneTask(g, loaded);
}
