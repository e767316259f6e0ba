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
// gcmsc-sim TASK.toml --live [--live-speed X] [--live-device N] [--live-virtual FILE]
//     [--live-axes MAP] [--live-buttons MAP] [--live-deadband F] [--live-trans MM_S]
//     [--live-rot DEG_S] [--live-cue-force N] [--live-no-keys] [--live-quiet]
//     [--record-operator FILE] [the options above]
// Live shared control (host_sim/live): the hand controller from an input device, paced to the
// wall clock.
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
#include <utility>
#include <vector>

#include "host_sim/live/live.hpp"
#include "host_sim/sim/remote.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/view/scene_state.hpp"
#include "host_sim/view/sim_view.hpp"
#include "host_sim/view/view.hpp"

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
  bool live = false, paced = false;
  gcmsc::live::LiveOptions lo;
  bool live_opt = false;  // a live-mode option was given
};

/// A live-mode option at argv[i] (host_sim/live): false if a is none; ok: its value was valid.
bool liveOption(const std::string& a, int& i, int argc, char** argv, Args& g, bool& ok) {
  auto text = [&](std::string& out) {
    if (i + 1 >= argc) return false;
    out = argv[++i];
    return true;
  };
  auto num = [&](double& out, double lo, double hi) {
    if (i + 1 >= argc) return false;
    char* end = nullptr;
    const char* v = argv[++i];
    out = std::strtod(v, &end);
    return end != v && *end == '\0' && out >= lo && out <= hi;
  };
  gcmsc::live::LiveOptions& lo = g.lo;
  double dev = 0;
  ok = true;
  if (a == "--live-speed")
    ok = num(lo.speed, 1e-3, 1e6);
  else if (a == "--live-device") {
    ok = num(dev, 0, 64) && dev == static_cast<double>(static_cast<int>(dev));
    lo.input.device_index = static_cast<int>(dev);
  } else if (a == "--live-virtual")
    ok = text(lo.input.virtual_script);
  else if (a == "--live-axes")
    ok = text(lo.input.axis_map);
  else if (a == "--live-buttons")
    ok = text(lo.input.button_map);
  else if (a == "--live-deadband")
    ok = num(lo.input.deadband, 0.0, 0.9);
  else if (a == "--live-trans")
    ok = num(lo.trans_mm_s, 0.0, 1000.0);
  else if (a == "--live-rot")
    ok = num(lo.rot_deg_s, 0.0, 180.0);
  else if (a == "--live-cue-force")
    ok = num(lo.cue_force_n, 0.0, 10000.0);
  else if (a == "--live-no-keys")
    lo.input.keyboard = false;
  else if (a == "--live-quiet")
    lo.status_line = false;
  else if (a == "--record-operator")
    ok = text(lo.record);
  else
    return false;
  return true;
}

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
      "       gcmsc-sim TASK.toml --live [--live-* options below] [--record-operator FILE]\n"
      "                 [--out DIR] [--direct] [--cartesian-period-ms N] [--set ...]\n"
      "       gcmsc-sim TASK.toml --paced [--live-speed X] [--live-quiet] [the options above]\n"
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
      "Live shared control (host_sim/live/README.md): the hand controller from an input device\n"
      "instead of the task's [operator] script, paced to the wall clock:\n"
      "  --live                    take the hand controller from the first SDL joystick or game\n"
      "                            controller (a 3D mouse is a 6-axis joystick), else from the\n"
      "                            terminal's keys; writes log.csv and result.json as a scripted\n"
      "                            run (CAN path by default, --direct as usual)\n"
      "  --paced                   the task's own [operator] script, paced to the wall clock and\n"
      "                            shown as a live run (status line; --live-speed, --live-quiet)\n"
      "  --live-speed X            simulated seconds per wall second (default 1; tests run "
      "faster)\n"
      "  --live-device N           SDL joystick index N (default 0)\n"
      "  --live-virtual FILE       an SDL virtual joystick (6 axes, 4 buttons, no hardware) "
      "played\n"
      "                            from FILE: lines 'T a<N>=V b<N>=0|1 ...', T in task seconds\n"
      "  --live-axes MAP           grip DOFs from device axes/buttons, e.g. the game controller's\n"
      "                            default 'x=a0,y=-a1,z=-a3,rx=a5-a4,ry=b10-b2,rz=a2'; a "
      "joystick's\n"
      "                            'x=a0,y=a1,z=a2,rx=a3,ry=a4,rz=a5'. DOFs are the grip's axes "
      "in\n"
      "                            tool mode, HC-BASE (the operator's) in world and camera mode\n"
      "  --live-buttons MAP        controls, e.g. 'deadman=b0,end=b1,stop=b2,abort=b3' (a "
      "joystick's\n"
      "                            default; game controller: 'deadman=b9,end=b6,stop=b1,abort=b4'\n"
      "                            = left shoulder, start, B, back); '=none': no such button\n"
      "                            (deadman=none: always engaged)\n"
      "  --live-deadband F         deflection below F (0..0.9 of full, default 0.1) is zero\n"
      "  --live-trans MM_S         grip speed at full deflection [mm/s] (default 50)\n"
      "  --live-rot DEG_S          grip rotation rate at full deflection [deg/s] (default 10)\n"
      "  --live-cue-force N        contact force of a full rumble [N] (default: the task's\n"
      "                            forceThreshold if monitored, else 50)\n"
      "  --live-no-keys            do not read the terminal's keys\n"
      "  --live-quiet              no status line\n"
      "  --record-operator FILE    write the session as a task file: TASK.toml with its "
      "[operator]\n"
      "                            replaced by the recorded script (gcmsc-sim FILE replays it "
      "with\n"
      "                            the same log.csv)\n"
      "  Keys (terminal): without a device a/d w/s f/r k/i j/l q/e step x y z rx ry rz by a\n"
      "  quarter deflection, space zeroes them, Tab toggles the deadman; always Enter = end\n"
      "  (operator_end), x = stop (operator_stop), X = abort (aborted), Ctrl-C aborts.\n"
      "Exit status: 0 ran (any result code), 2 bad arguments or an invalid task file, [scene]\n"
      "and --set values included (nothing simulated), 3 diverged, 4 could not start.\n");
}

/// The command line into g: kContinue, or the exit code (help printed, or a bad argument).
int parseArgs(int argc, char** argv, Args& g) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    bool ok = true;
    bool* mode_opt = remoteOption(a, i, argc, argv, g, ok) ? &g.remote_opt
                     : liveOption(a, i, argc, argv, g, ok) ? &g.live_opt
                                                           : nullptr;
    if (mode_opt) {
      *mode_opt = true;
      if (!ok) {
        std::fprintf(stderr, "gcmsc-sim: %s: missing or bad value (see --help)\n", a.c_str());
        return 2;
      }
      continue;
    }
    if (a == "--live") {
      g.live = true;
    } else if (a == "--paced") {
      g.paced = true;
    } else if (a == "--remote") {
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
  if (g.live_opt && !g.live && !g.paced) {
    std::fprintf(stderr, "gcmsc-sim: --live-*, --record-operator need --live\n");
    return 2;
  }
  if ((g.live || g.paced) && g.remote) {
    std::fprintf(stderr, "gcmsc-sim: --live and --paced exclude --remote\n");
    return 2;
  }
  if (g.paced && (g.live || !g.lo.record.empty())) {
    std::fprintf(
        stderr, "gcmsc-sim: --paced runs the task's own script: no --live, no --record-operator\n");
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

/// The view's window as the live loop's display (--live or --paced with --view): opened at the
/// first frame, from the runner's own model; Esc, Q or closing the window ends the run.
class LiveWindow final : public gcmsc::live::LiveView {
 public:
  LiveWindow(std::string task, const gcmsc::view::ViewRun& v) : task_(std::move(task)), v_(v) {}
  void frame(const gcmsc::live::LiveFrame& f) override {
    if (!view_ && error_.empty()) {
      gcmsc::view::ViewOptions o;
      o.width = v_.width;
      o.height = v_.height;
      view_ = gcmsc::view::View::open(f.runner->plant()->mjcf(), o, &error_);
    }
    if (!view_) {
      quit_ = true;
      return;
    }
    if (view_->frame(gcmsc::view::sampleState(*f.runner, task_)).quit) quit_ = true;
  }
  [[nodiscard]] bool closeRequested() const override { return quit_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  /// --view-screenshot: the window's last picture as a PPM; false when it could not be written.
  bool writeScreenshot() {
    if (v_.screenshot.empty() || !view_) return true;
    int w = 0, h = 0;
    const std::vector<unsigned char> rgb = view_->screenshot(&w, &h);
    return gcmsc::view::writePpm(v_.screenshot, rgb, w, h);
  }

 private:
  std::string task_;
  gcmsc::view::ViewRun v_;
  std::unique_ptr<gcmsc::view::View> view_;
  std::string error_;
  bool quit_ = false;
};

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
  if (g.live || g.paced) {
    gcmsc::live::LiveOptions lo = g.lo;
    lo.scripted = g.paced;
    LiveWindow window(loaded.task->name, g.vr);
    if (g.view) lo.view = &window;
    const int rc =
        gcmsc::live::runLive(g.path, g.overrides, *gcmsc::sim::simTaskOf(loaded), opt, lo);
    states->close();
    if (!window.writeScreenshot())
      std::fprintf(stderr, "gcmsc-sim: --view-screenshot: cannot write %s\n",
                   g.vr.screenshot.c_str());
    if (!window.error().empty()) {
      std::fprintf(stderr, "gcmsc-sim: --view: %s\n", window.error().c_str());
      return 4;
    }
    return rc;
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
