// gcmsc-faults: the seeded random-fault campaign (README.md). Run i draws its task, fault class,
// device and time from seed S + i; each run is checked and the classes summarised. Exit 0: every
// run stopped (or carried on) as expected; 1: some did not (each with the command that reruns
// it); 2: bad options.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/devices/protocol.hpp"
#include "executive/driver_faults.hpp"
#include "host_sim/can/can_rig.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/campaign/fault_plan.hpp"
#include "tools/campaign/fault_run.hpp"

using namespace gcmsc;
using namespace gcmsc::campaign;

namespace {

namespace p = can::protocol;

constexpr int kBusRestartTicks = 10;  // bus-off recovery: the port restarts this long after

struct Options {
  std::uint64_t seed = 1;
  int runs = 1000;
  int jobs = 2;
  std::string tasks_dir = "tasks/paper";
  std::string out = "build/faults";
  double env_tol = 0.05;
  bool verbose = false;
  bool plan = false;
};

void help() {
  std::printf(
      "usage: gcmsc-faults [--runs N] [--seed S] [--jobs J] [--tasks DIR] [--out DIR]\n"
      "                    [--env-tol F] [--verbose]\n"
      "The seeded random-fault campaign: 18 classes on the CAN path, 5 on the uplink (the\n"
      "task sent as a station's sequence to the card's remote site: link dropout, link loss\n"
      "with return and for good, station restart, card restart; tools/campaign/README.md).\n"
      "Each task first runs alone (its standalone result). Run i (seed S + i) then draws a\n"
      "task, a fault class, a device and a time within the task (an uplink outage's length),\n"
      "injects the fault there and checks: a fault that concerns the task\n"
      "stops it with the class's own result code and executive stop cause within 3 servo\n"
      "cycles of the first cycle it can be known in; a hand-controller fault on a task that does\n"
      "not teleoperate, or a link dropout shorter than the link timeout, lets it carry on to\n"
      "its standalone result; after the stop (80 more\n"
      "cycles, a bus-off port restarted after 10) the servo's setpoint never moves, no primitive\n"
      "runs and the amplifiers end disabled; log.csv and result.json are complete. Prints one\n"
      "line per failed run with the command that reruns it, and the summary table.\n"
      "  --runs N     runs (default 1000)\n"
      "  --seed S     seed of run 0 (default 1); --seed S --runs 1 reruns seed S alone\n"
      "  --jobs J     parallel worker processes (default 2)\n"
      "  --tasks DIR  the task files (default tasks/paper)\n"
      "  --out DIR    per-worker run files, runs.tsv and summary.md (default build/faults);\n"
      "               the files of a failed run are kept in DIR/fail-SEED\n"
      "  --env-tol F  carry-on runs: env_final within F of max(|standalone env range|, 5)\n"
      "  --verbose    one line per run\n"
      "  --plan       print each run's draw (seed, class, device, task, u) and run nothing\n");
}

int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    char* end = nullptr;
    auto integer = [&](long long lo) {
      const long long v = std::strtoll(argv[++i], &end, 10);
      return *end == '\0' && v >= lo ? v : -1;
    };
    if (a == "-h" || a == "--help") {
      help();
      return 0;
    } else if (a == "--runs" && has) {
      o.runs = static_cast<int>(integer(1));
      if (o.runs < 1) return 2;
    } else if (a == "--seed" && has) {
      const long long v = integer(0);
      if (v < 0) return 2;
      o.seed = static_cast<std::uint64_t>(v);
    } else if (a == "--jobs" && has) {
      o.jobs = static_cast<int>(integer(1));
      if (o.jobs < 1) return 2;
    } else if (a == "--tasks" && has) {
      o.tasks_dir = argv[++i];
    } else if (a == "--out" && has) {
      o.out = argv[++i];
    } else if (a == "--env-tol" && has) {
      o.env_tol = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(o.env_tol >= 0)) return 2;
    } else if (a == "--verbose") {
      o.verbose = true;
    } else if (a == "--plan") {
      o.plan = true;
    } else {
      std::fprintf(stderr, "gcmsc-faults: unknown argument or missing value '%s' (--help)\n",
                   a.c_str());
      return 2;
    }
  }
  return -1;
}

Standalone standalone(const NamedTask& t, const std::string& dir) {
  sim::RunOptions o;
  o.out_dir = dir;
  sim::SimRunner sim(t.task, o);
  Standalone s;
  if (!sim.setup() || !sim.start(t.task.task.params).ok()) {
    s.r = sim.progress();
    return s;
  }
  s.t_start = sim.time();
  while (sim.running()) (void)sim.tick();
  s.r = sim.finish();
  return s;
}

/// Watches a node's heartbeats on the buses: the last one's time, and the first after arming.
struct HeartbeatWatch final : hostsim::FrameSink {
  std::uint32_t id = 0;
  std::int64_t last_ns = -1;
  bool armed = false;
  int first_after_tick = -1;  ///< the tick in which the first heartbeat after arming completed
  const int* tick = nullptr;
  void onFrame(int, const can::Frame& f) override {
    if (f.id != id) return;
    last_ns = f.timestamp_ns;
    if (armed && first_after_tick < 0) first_after_tick = *tick;
  }
};

std::uint32_t nodeId(int index) {
  if (index < 6) return p::encoderNode(index);
  if (index < 12) return p::amplifierNode(index - 6);
  return index == can::kForceNodeIndex ? p::kForceSensorNode : p::kHandControllerNode;
}

hostsim::NodeEmu& nodeOf(hostsim::CanRig& rig, const FaultClass& c, int index) {
  auto& dev = rig.devices();
  switch (c.device) {
    case Device::kEncoder:
      return dev.encoder(index);
    case Device::kAmplifier:
      return dev.amplifier(index);
    case Device::kForce:
      return dev.forceSensor();
    case Device::kHand:
      return dev.handController();
    default:
      break;
  }
  if (index < 6) return dev.encoder(index);
  if (index < 12) return dev.amplifier(index - 6);
  if (index == can::kForceNodeIndex) return dev.forceSensor();
  return dev.handController();
}

/// The fault of class c at device index, injected into the rig before this cycle's SYNC.
void injectCan(hostsim::CanRig& rig, const FaultClass& c, int index) {
  switch (c.inject) {
    case Inject::kMute:
      nodeOf(rig, c, index).faults.mute = true;
      break;
    case Inject::kFrozen:
      nodeOf(rig, c, index).faults.frozen = true;
      break;
    case Inject::kInvalid:
      nodeOf(rig, c, index).faults.invalid = true;
      break;
    case Inject::kAmplifierFault:
      rig.devices().amplifier(index).injectFault(0x2310);
      break;
    case Inject::kNoHeartbeat:
      nodeOf(rig, c, index).faults.no_heartbeat = true;
      break;
    case Inject::kNotOperational:
      nodeOf(rig, c, index).faults.not_operational = true;
      break;
    case Inject::kSensorEmcy:
      nodeOf(rig, c, index).faults.emcy = 0x5000;  // CiA 301: device hardware
      break;
    case Inject::kForceSpike:
      rig.devices().forceSensor().spike[2] = 5000.0;  // N: far beyond the z gauge's 1365 N
      break;
    case Inject::kBusOff: {
      hostsim::FaultRule f;
      f.kind = hostsim::FaultKind::kBusOff;
      f.port = 0;  // the controller's port
      (void)rig.bus(index).addFault(f);
      break;
    }
    default:
      break;
  }
}

bool isHandDevice(const FaultClass& c, int index) {
  return c.device == Device::kHand ||
         (c.device == Device::kAnyNode && index == can::kHandNodeIndex);
}

/// The run of draw d on task t (standalone s).
Outcome runDraw(const Draw& d, const NamedTask& t, const Standalone& s, const std::string& dir,
                double env_tol) {
  const FaultClass& c = faultClasses()[d.klass];
  Outcome out;
  out.d = d;
  out.task = t.name;
  out.klass = c.name;
  out.device = deviceName(c, d.index);
  const bool teleop = t.task.task.params.fusion.teleop;
  out.concerns = !isHandDevice(c, d.index) || teleop;
  out.expected = out.concerns ? c.result : s.r.result;
  // Heartbeat faults are known up to 70 ms after they begin: leave room before the task's end.
  const bool hb = c.inject == Inject::kNoHeartbeat || c.inject == Inject::kNotOperational;
  const double margin = hb ? 0.12 : 0.05;
  const double span = std::max(0.0, s.r.t_end_s - margin - 0.02);
  out.t_inject = s.t_start + 0.02 + d.u * span;

  sim::RunOptions o;
  o.out_dir = dir;
  int tick = 0, inject_tick = -1, known_tick = -1;
  bool restart_bus = false;
  HeartbeatWatch watch;
  watch.id = p::heartbeatId(nodeId(d.index));
  watch.tick = &tick;
  const std::int64_t hb_timeout_ns = std::int64_t{p::kHeartbeatTimeoutUs} * 1000;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    ++tick;
    if (tick == 1) rig.setSink(&watch);
    if (restart_bus) {
      (void)rig.master().bus(d.index).restart();
      restart_bus = false;
    }
    if (c.inject == Inject::kForceSpike && inject_tick >= 0 && tick == inject_tick + 1)
      rig.devices().forceSensor().spike[2] = 0.0;  // one sample
    if (inject_tick < 0 && t >= out.t_inject && c.inject != Inject::kOverrun &&
        c.inject != Inject::kJointNan && c.inject != Inject::kCardRestart) {
      inject_tick = tick;
      injectCan(rig, c, d.index);
      watch.armed = true;
    }
    // When a heartbeat fault can first be known: the consumer time after the last heartbeat
    // has passed by the supervisor's check of this cycle (SYNC + the sensor window).
    if (c.inject == Inject::kNoHeartbeat && inject_tick >= 0 && known_tick < 0 &&
        rig.now() + hostsim::CanRig::kSensorWindowNs - watch.last_ns > hb_timeout_ns)
      known_tick = tick;
  };
  o.extra_task_ns = [&](double t) -> std::uint32_t {
    if (c.inject != Inject::kOverrun || inject_tick >= 0 || t < out.t_inject) return 0;
    inject_tick = tick + 1;  // this frame's sensing is the next bus tick
    return 1'500'000;
  };
  o.on_sensed = [&](JointVec<6>& q, double t) {
    if (c.inject != Inject::kJointNan || inject_tick >= 0 || t < out.t_inject) return;
    inject_tick = tick;
    q(d.index) = std::nan("");
  };
  sim::SimRunner sim(t.task, o);
  if (!sim.setup() || !sim.start(t.task.task.params).ok()) {
    out.note = "did not start: " + sim.progress().error;
    return out;
  }
  bool restarted_amps_off = true;
  while (sim.running()) {
    if (c.inject == Inject::kCardRestart && sim.time() >= out.t_inject) {
      inject_tick = tick + 1;
      sim.restartCard();
      ++tick;  // the restart takes the place of a cycle: stopped in it
      const board::Executive& ex = sim.executive();
      restarted_amps_off = ex.state() == board::ExecState::kIdle && !ex.amplifiersEnabled() &&
                           !sim.primitive().running();
      break;
    }
    (void)sim.tick();
  }
  const int stop_tick = tick;
  if (c.inject == Inject::kNotOperational) known_tick = watch.first_after_tick;
  if (known_tick < 0) known_tick = inject_tick;
  // The hold: nothing may move the servo's setpoint again (a bus-off port comes back).
  const JointVec<6> ref = sim.servoReference();
  bool moved = false, ran = false;
  for (int k = 0; k < kHoldTicks && !sim.faulted(); ++k) {
    if (c.inject == Inject::kBusOff && k == kBusRestartTicks) restart_bus = true;
    (void)sim.tick();
    moved = moved || !(sim.servoReference() == ref);
    ran = ran || sim.primitive().running() || sim.executive().state() == board::ExecState::kRunning;
  }
  const bool amps_off = !sim.executive().amplifiersEnabled();
  const sim::RunResult r = sim.finish();
  out.result = r.result;
  out.stop_cause = r.stop_cause;
  std::vector<std::string> why;
  if (inject_tick < 0) why.push_back("never injected (the task ended first)");
  judgeEnd(c, r, s, known_tick, stop_tick, env_tol, out, why);
  if (moved) why.push_back("the servo setpoint moved after the stop");
  // A task that carried on ended with its own code: the executive goes on running the arm.
  if (ran && out.concerns) why.push_back("a primitive or the executive ran again after the stop");
  if (!amps_off && out.concerns) why.push_back("amplifiers still enabled after the safe stop");
  if (!restarted_amps_off) why.push_back("the restarted card was not idle with amplifiers off");
  const std::string files = checkRunFiles(dir, r);
  if (!files.empty()) why.push_back(files);
  out.ok = why.empty();
  for (const auto& w : why) out.note += (out.note.empty() ? "" : "; ") + w;
  if (!out.concerns && out.ok) out.note = "carried on (not teleoperating)";
  return out;
}

std::string tsvLine(const Outcome& x) {
  char b[1024];
  std::snprintf(b, sizeof b, "%llu\t%s\t%s\t%s\t%.3f\t%s\t%s\t%s\t%d\t%d\t%d\t%s\n",
                static_cast<unsigned long long>(x.d.seed), x.klass.c_str(), x.device.c_str(),
                x.task.c_str(), x.t_inject, x.expected.c_str(), x.result.c_str(),
                x.stop_cause.c_str(), x.cycles, x.concerns ? 1 : 0, x.ok ? 1 : 0, x.note.c_str());
  return b;
}

/// Worker w of jobs: runs i = w, w + jobs, ... and writes their lines to its file.
void worker(int w, const Options& o, const std::vector<NamedTask>& tasks,
            const std::vector<Standalone>& ref, const std::vector<std::size_t>& teleop) {
  const std::string dir = o.out + "/w" + std::to_string(w);
  std::ofstream f(o.out + "/w" + std::to_string(w) + ".tsv");
  for (int i = w; i < o.runs; i += o.jobs) {
    const Draw d = drawRun(o.seed + static_cast<std::uint64_t>(i), tasks.size(), teleop);
    const Outcome x = isUplink(faultClasses()[d.klass].inject)
                          ? runUplinkDraw(d, tasks[d.task], ref[d.task], dir, o.env_tol)
                          : runDraw(d, tasks[d.task], ref[d.task], dir, o.env_tol);
    if (!x.ok) {
      std::error_code ec;
      const std::string keep = o.out + "/fail-" + std::to_string(d.seed);
      std::filesystem::remove_all(keep, ec);
      std::filesystem::copy(dir, keep, ec);
    }
    f << tsvLine(x);
    f.flush();
    if (o.verbose) std::printf("%s", tsvLine(x).c_str());
  }
}

struct Row {
  int runs = 0, ok = 0, carried = 0, max_cycles = 0;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int rc = parse(argc, argv, o);
  if (rc >= 0) {
    if (rc == 2) std::fprintf(stderr, "gcmsc-faults: bad option value (--help)\n");
    return rc;
  }
  std::string err;
  const auto tasks = loadTasks(o.tasks_dir, {}, &err);
  if (tasks.empty()) {
    std::fprintf(stderr, "%sgcmsc-faults: no tasks\n", err.c_str());
    return 2;
  }
  if (o.plan) {
    std::vector<std::size_t> tele;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i].task.task.params.fusion.teleop) tele.push_back(i);
    for (int i = 0; i < o.runs; ++i) {
      const Draw d = drawRun(o.seed + static_cast<std::uint64_t>(i), tasks.size(), tele);
      const FaultClass& c = faultClasses()[d.klass];
      std::printf("%llu\t%s\t%s\t%s\t%.3f\n", static_cast<unsigned long long>(d.seed), c.name,
                  deviceName(c, d.index).c_str(), tasks[d.task].name.c_str(), d.u);
    }
    return 0;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  std::vector<Standalone> ref;
  std::vector<std::size_t> teleop;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    ref.push_back(standalone(tasks[i], o.out + "/standalone"));
    if (tasks[i].task.task.params.fusion.teleop) teleop.push_back(i);
    if (!ref.back().r.started) {
      std::fprintf(stderr, "gcmsc-faults: %s did not run alone: %s\n", tasks[i].name.c_str(),
                   ref.back().r.error.c_str());
      return 1;
    }
  }
  std::fflush(stdout);
  const int jobs = std::min(o.jobs, o.runs);
  std::vector<pid_t> pids;
  for (int w = 0; w < jobs; ++w) {
    const pid_t pid = fork();
    if (pid == 0) {
      worker(w, o, tasks, ref, teleop);
      std::fflush(stdout);
      _exit(0);
    }
    pids.push_back(pid);
  }
  bool workers_ok = true;
  for (const pid_t pid : pids) {
    int st = 0;
    waitpid(pid, &st, 0);
    workers_ok = workers_ok && WIFEXITED(st) && WEXITSTATUS(st) == 0;
  }
  std::map<std::string, Row> rows;
  for (const auto& c : faultClasses()) rows[c.name];
  std::ofstream all(o.out + "/runs.tsv");
  all << "seed\tclass\tdevice\ttask\tt_inject_s\texpected\tresult\tstop_cause\tcycles\tconcerns"
         "\tok\tnote\n";
  int n = 0, failed = 0;
  for (int w = 0; w < jobs; ++w) {
    std::ifstream f(o.out + "/w" + std::to_string(w) + ".tsv");
    for (std::string line; std::getline(f, line);) {
      all << line << "\n";
      std::vector<std::string> col;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, '\t');) col.push_back(x);
      if (col.size() < 11) continue;
      ++n;
      Row& row = rows[col[1]];
      ++row.runs;
      const bool ok = col[10] == "1";
      if (ok) ++row.ok;
      if (col[9] == "0") ++row.carried;
      if (ok && col[9] == "1") row.max_cycles = std::max(row.max_cycles, std::atoi(col[8].c_str()));
      if (!ok) {
        ++failed;
        std::printf(
            "FAIL seed %s: %s on %s (%s) at %s s: %s\n  rerun: gcmsc-faults --seed %s --runs 1 "
            "--verbose\n",
            col[0].c_str(), col[1].c_str(), col[3].c_str(), col[2].c_str(), col[4].c_str(),
            col.size() > 11 ? col[11].c_str() : "", col[0].c_str());
      }
    }
  }
  std::ostringstream t;
  t << "| fault class | runs | stopped correctly | carried on correctly | cycles to stop: max |\n"
       "|---|---|---|---|---|\n";
  for (const auto& c : faultClasses()) {
    const Row& r = rows[c.name];
    t << "| " << c.name << " | " << r.runs << " | " << (r.ok - std::min(r.ok, r.carried)) << " | "
      << r.carried << " | " << r.max_cycles << " |\n";
  }
  std::ofstream(o.out + "/summary.md") << t.str();
  std::printf("%s", t.str().c_str());
  std::printf("faults: %d runs (seeds %llu..%llu), %d failed\n", n,
              static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + static_cast<std::uint64_t>(o.runs) - 1),
              failed + (n == o.runs ? 0 : o.runs - n));
  return workers_ok && failed == 0 && n == o.runs ? 0 : 1;
}
