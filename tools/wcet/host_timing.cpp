// gcmsc-wcet-host: execution-time distributions of the executive's tasks on the host (make wcet,
// tools/wcet/wcet.sh). Reported, never asserted: this is a shared, non-real-time VM.
//
// For every scenario (each paper task file's parameter set, plus the two worst paths) and every
// condition (plain; under CPU stress; under CPU stress with SCHED_FIFO + mlockall when permitted),
// the host build of the executive (libgcmsc_executive.a, the same sources as the card and the
// firmware) runs FRAMES 1 ms frames paced by clock_nanosleep(TIMER_ABSTIME) with gcmsc-board's
// frame plan (executive/frame_plan.hpp kPlain: servo, cartesian, command, telemetry,
// housekeeping) with the card's servo and Cartesian bodies (executive/arm_tasks.hpp). Each task's
// every run is timed with CLOCK_MONOTONIC; the output is JSON (min, median, p99, p99.9, max,
// histogram per task).
//
// The plant is perfect (measured joints = the servo's setpoint, as the firmware's self-test):
// the paper tasks' contact scenes are host_sim's (MuJoCo), not linked here. Sensor inputs are
// scripted: the wrench is the parameter set's force setpoint plus the payload's weight (so force
// control sees a small error and keeps running), the hand controller follows the task's operator
// script. When a primitive ends (a monitor or end condition), it is restarted from its start
// posture (counted as "restarts"), so every frame runs the Cartesian task.
// Worst paths (tools/wcet/plant_run.hpp): "worst_path", the firmware's all-sources scenario
// (executive/scenario.hpp: every motion source and monitor on, its scripted inputs), and
// "worst_path_singular", the same started with the wrist 0.03 rad from its singularity and the
// position monitor 1 mm above the motion. Each scenario's JSON names its source.
//
// Stress: STRESS threads spinning on floating-point work over a 4 MiB buffer (cache and CPU
// load), started before and stopped after the condition's runs.
//
//   gcmsc-wcet-host [--frames N] [--stress-threads K] [--conditions plain,stress,fifo]
//                   TASKFILE...   (JSON on stdout)
#include <netinet/in.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "board/linux/clock.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "executive/arm_tasks.hpp"
#include "executive/executive.hpp"
#include "executive/frame_plan.hpp"
#include "executive/scenario.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "tools/wcet/plant_run.hpp"
#include "tools/wcet/scene_start.hpp"

namespace {

using namespace gcmsc;
using namespace gcmsc::board;

using board::monotonicNs;

// The executive sees nominal time (each release exactly on time, 1 ns per reading), so a host
// stall (this VM wakes up to 2-3 ms late now and then) does not stop the measurement with a
// deadline miss; the pacing is real: waitUntilNs sleeps until the release in CLOCK_MONOTONIC.
// Execution times are measured by timedTask with CLOCK_MONOTONIC around each task; wake-ups
// later than 1 ms are counted per scenario.
class NominalClock final : public TimeSource {
 public:
  std::uint64_t nominal = 0;
  std::uint64_t real_base = 0;
  int late_wakeups = 0;
  std::uint64_t nowNs() override { return ++nominal; }
  void waitUntilNs(std::uint64_t t) override {
    if (t > nominal) nominal = t;
    const std::uint64_t real = real_base + t;
    board::sleepUntilNs(real);
    if (monotonicNs() > real + 1000000) ++late_wakeups;
  }
};

struct Scenario {
  std::string name;
  std::string source;  // where the parameter set comes from
  GcmscParams params;
  JointVec<6> q0;
  taskfile::OperatorScript op;
  bool scripted_firmware_inputs = false;  // worst paths: scenario::inputs()
};

struct Run {
  const Scenario* sc = nullptr;
  wcet::PlantRun plant;
  GcmscResult last_end = GcmscResult::kIdle;
  int udp = -1;
  char line[512] = {};
  TimeSource* time = nullptr;
  Executive* exec = nullptr;
};

void servoTask(void* p) {
  wcet::PlantRun& r = static_cast<Run*>(p)->plant;
  servoCycle(r.servo, r.arm, r.q, r.tau);
}

void cartesianTask(void* p) {
  auto* run = static_cast<Run*>(p);
  wcet::PlantRun& r = run->plant;
  if (!wcet::keepRunning(r)) return;
  GcmscInputs in;
  const double t = 0.001 * r.step;
  if (run->sc->scripted_firmware_inputs) {
    scenario::inputs(r.step % scenario::kSteps, in);
  } else {
    in.wrench = wcet::weightWrench(r);
    in.wrench(2) += 0.2 * std::sin(6.0 * t);  // a small varying error
    in.wrench_valid = true;
    in.hand = handControllerHome() + run->sc->op.offsetAt(t);
    in.hand_valid = true;
  }
  const GcmscResult res = perfectPlantCycle(r.prim, r.servo, in, r.q);
  ++r.step;
  if (res != GcmscResult::kRunning) run->last_end = res;
}

void commandTask(void* p) {
  auto* r = static_cast<Run*>(p);
  char buf[64];
  sockaddr_in from{};
  socklen_t len = sizeof from;
  for (int i = 0; i < 4; ++i) {  // as gcmsc-board: up to 4 datagrams; here always EAGAIN
    if (recvfrom(r->udp, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len) < 0) break;
  }
}

void telemetryTask(void* p) {
  auto* r = static_cast<Run*>(p);
  const Executive& e = *r->exec;
  std::snprintf(r->line, sizeof r->line,
                "state=%u primitive=%s step=%d frames=%llu servo_max_ns=%u cart_max_ns=%u "
                "frame_busy_max_ns=%u amps=%d\n",
                static_cast<unsigned>(e.state()), toString(r->plant.prim.result()), r->plant.step,
                static_cast<unsigned long long>(e.framesRun()), e.stats(0).max_ns,
                e.stats(1).max_ns, e.maxFrameBusyNs(), r->plant.arm.enabled ? 1 : 0);
}

void housekeepingTask(void* p) {
  auto* r = static_cast<Run*>(p);
  (void)r->exec->watchdogCheck(r->time->nowNs());
}

bool ampsOff(void* p) {
  return !static_cast<Run*>(p)->plant.arm.enabled;
}

// Per-task samples: a wrapper around each task function.
struct Timed {
  void (*fn)(void*);
  void* ctx;
  std::vector<std::uint32_t>* samples;
};
void timedTask(void* p) {
  auto* t = static_cast<Timed*>(p);
  const std::uint64_t a = monotonicNs();
  t->fn(t->ctx);
  t->samples->push_back(
      static_cast<std::uint32_t>(std::min<std::uint64_t>(monotonicNs() - a, ~0u)));
}

constexpr int kTasks = 5;
constexpr const frame_plan::ArmPlan& kPlan = frame_plan::kPlain;
const char* const kTaskNames[kTasks] = {kPlan.servo.name, kPlan.cartesian.name, kPlan.command.name,
                                        kPlan.telemetry.name, kPlan.housekeeping.name};

struct Result {
  std::vector<std::uint32_t> samples[kTasks];
  int restarts = 0, start_failures = 0, misses = 0, overruns = 0;
  bool not_started = false;
  int late_wakeups = 0;
  std::string last_end;
};

Result runScenario(const Scenario& sc, int frames) {
  static NominalClock clock;
  Result res;
  auto* r = new Run;  // host tool: heap is fine
  r->sc = &sc;
  r->plant.params = sc.params;
  r->plant.q0 = sc.q0;
  r->udp = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  static Timed timed[kTasks];
  void (*fns[kTasks])(void*) = {servoTask, cartesianTask, commandTask, telemetryTask,
                                housekeepingTask};
  for (int i = 0; i < kTasks; ++i) {
    timed[i] = Timed{fns[i], r, &res.samples[i]};
    res.samples[i].reserve(static_cast<std::size_t>(frames) + 1);
  }
  // The card's plan (gcmsc-board without --can), each body wrapped by timedTask.
  const TaskSpec tasks[kTasks] = {
      frame_plan::task(kPlan.servo, timedTask, &timed[0]),
      frame_plan::task(kPlan.cartesian, timedTask, &timed[1]),
      frame_plan::task(kPlan.command, timedTask, &timed[2]),
      frame_plan::task(kPlan.telemetry, timedTask, &timed[3]),
      frame_plan::task(kPlan.housekeeping, timedTask, &timed[4]),
  };
  const StartCheck checks[] = {{"amplifiers disabled", ampsOff, r}};
  // The watchdog is generous: a host stall must not stop the measurement (misses are counted).
  ExecConfig cfg{1000000u, 1000000000u, 2u, 50u};
  Executive exec{cfg, tasks, kTasks, checks, 1, clock, r->plant.arm, nullptr};
  r->exec = &exec;
  r->time = &clock;
  if (exec.init() != ExecStatus::kOk) {
    std::fprintf(stderr, "gcmsc-wcet-host: task table refused\n");
    std::exit(1);
  }
  wcet::restart(r->plant);
  if (!r->plant.prim.running()) {  // no start posture accepted: reported, not measured
    res.not_started = true;
    close(r->udp);
    delete r;
    return res;
  }
  if (exec.requestStart() != ExecStatus::kOk) {
    std::fprintf(stderr, "gcmsc-wcet-host: start refused\n");
    std::exit(1);
  }
  clock.late_wakeups = 0;
  const std::uint64_t t0 = clock.nominal + 1000000;
  clock.real_base = monotonicNs() + 1000000 - t0;
  for (int f = 0; f < frames; ++f) {
    const std::uint64_t start = t0 + static_cast<std::uint64_t>(f) * 1000000ull;
    clock.waitUntilNs(start);
    exec.runFrame(static_cast<std::uint64_t>(f), start);
    if (exec.state() != ExecState::kRunning) ++res.misses;  // not expected: nominal time
  }
  res.late_wakeups = clock.late_wakeups;
  for (int i = 0; i < kTasks; ++i)
    res.overruns += static_cast<int>(exec.stats(static_cast<std::size_t>(i)).overruns);
  res.restarts = r->plant.restarts;
  res.start_failures = r->plant.start_failures;
  res.last_end = toString(r->last_end);
  close(r->udp);
  delete r;
  return res;
}

// ---- stress
std::atomic<bool> g_spin{false};
void spinner(int id) {
  // Never real-time: a SCHED_FIFO spinner would starve the machine (Linux: per thread).
  sched_param sp{};
  (void)sched_setscheduler(0, SCHED_OTHER, &sp);
  std::vector<double> buf(512 * 1024, 1.0 + id);  // 4 MiB
  double acc = 0.0;
  std::size_t k = 0;
  while (g_spin.load(std::memory_order_relaxed)) {
    for (int i = 0; i < 4096; ++i) {
      k = (k * 1103515245u + 12345u) % buf.size();
      buf[k] = std::sqrt(buf[k] * 1.0000001 + acc);
      acc += buf[k] * 1e-9;
    }
  }
  if (acc == 42.0) std::puts("");  // keep the work
}

// ---- JSON
std::string stats(std::vector<std::uint32_t> v) {
  if (v.empty()) return "null";
  std::sort(v.begin(), v.end());
  auto pct = [&](double q) {
    const std::size_t i =
        std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
    return v[i];
  };
  // Histogram: bins of doubling width from 250 ns (<250, 250-500, ..., >= 256 us).
  const int kBins = 12;
  std::uint32_t hist[kBins] = {};
  for (std::uint32_t x : v) {
    int b = 0;
    double edge = 250.0;
    while (b < kBins - 1 && x >= edge) {
      ++b;
      edge *= 2.0;
    }
    ++hist[b];
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"n\": %zu, \"min_ns\": %u, \"median_ns\": %u, \"p99_ns\": %u, \"p999_ns\": %u, "
                "\"max_ns\": %u, \"histogram_edges_ns\": [250, 500, 1000, 2000, 4000, 8000, "
                "16000, 32000, 64000, 128000, 256000], \"histogram\": [",
                v.size(), v.front(), pct(0.5), pct(0.99), pct(0.999), v.back());
  std::string s = buf;
  for (int b = 0; b < kBins; ++b) s += std::to_string(hist[b]) + (b + 1 < kBins ? ", " : "]}");
  return s;
}

std::string jsonStr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

struct Options {
  int frames = 1000;
  int stress_threads = 2;
  std::string conditions = "plain,stress,fifo";
  std::vector<Scenario> scenarios;
};

// The command line; every task file becomes a scenario. False (after a message): exit 2.
bool parseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      o.frames = std::atoi(argv[++i]);
    } else if (a == "--stress-threads" && i + 1 < argc) {
      o.stress_threads = std::atoi(argv[++i]);
    } else if (a == "--conditions" && i + 1 < argc) {
      o.conditions = argv[++i];
    } else {
      const taskfile::LoadResult lr = taskfile::loadFile(a);
      if (!lr.ok()) {
        std::fprintf(stderr, "gcmsc-wcet-host: %s\n", lr.errorText().c_str());
        return false;
      }
      Scenario s;
      s.name = lr.task->name;
      s.source = a;
      s.params = lr.task->params;
      // Where host_sim's scene starts the arm; the scenario's posture for a task without one.
      if (!wcet::sceneStart(*lr.task, *lr.scene, s.q0)) s.q0 = scenario::startQ();
      s.op = lr.scene->operator_script;
      o.scenarios.push_back(s);
    }
  }
  if (o.frames < 10) {
    std::fprintf(stderr, "gcmsc-wcet-host: --frames >= 10\n");
    return false;
  }
  return true;
}

// The two worst paths of tools/wcet/plant_run.hpp, after the task files' scenarios.
void addWorstPaths(std::vector<Scenario>& scs) {
  Scenario w;
  w.name = "worst_path";
  w.source = scenario::kName;
  w.params = scenario::params();
  w.q0 = scenario::startQ();
  w.scripted_firmware_inputs = true;
  scs.push_back(w);
  w.name = "worst_path_singular";
  w.source = wcet::kSingularSource;
  wcet::singularWorstPath(w.params, w.q0);
  scs.push_back(w);
}

// One condition's stress threads and scheduling, held while its scenarios run.
struct ConditionEnv {
  std::vector<std::thread> spin;
  bool fifo = false;
  std::string sched = "not requested";
};

void enterCondition(const std::string& cond, int stress_threads, ConditionEnv& env) {
  if (cond != "plain") {  // started before SCHED_FIFO so that they stay SCHED_OTHER
    g_spin = true;
    for (int k = 0; k < stress_threads; ++k) env.spin.emplace_back(spinner, k);
  }
  if (cond == "fifo") {
    sched_param sp{};
    sp.sched_priority = 80;
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0 && sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      env.fifo = true;
      env.sched = "SCHED_FIFO 80 + mlockall";
    } else {
      env.sched = std::string("SCHED_FIFO not permitted: ") + std::strerror(errno);
    }
  }
}

void leaveCondition(ConditionEnv& env) {
  g_spin = false;
  for (std::thread& t : env.spin) t.join();
  if (env.fifo) {
    sched_param sp{};
    (void)sched_setscheduler(0, SCHED_OTHER, &sp);
  }
}

// One scenario's result as JSON; its samples are added to all.
std::string scenarioJson(const Scenario& sc, const Result& r, std::vector<std::uint32_t>* all) {
  std::string c = "{\"scenario\": " + jsonStr(sc.name) + ", \"source\": " + jsonStr(sc.source) +
                  ", \"restarts\": " + std::to_string(r.restarts) +
                  ", \"start_failures\": " + std::to_string(r.start_failures) +
                  ", \"not_started\": " + (r.not_started ? "true" : "false") +
                  ", \"not_running_frames\": " + std::to_string(r.misses) +
                  ", \"late_wakeups\": " + std::to_string(r.late_wakeups) +
                  ", \"overruns\": " + std::to_string(r.overruns) +
                  ", \"last_end\": " + jsonStr(r.last_end) + ", \"tasks\": {";
  for (int i = 0; i < kTasks; ++i) {
    c += std::string(i ? ", " : "") + jsonStr(kTaskNames[i]) + ": " + stats(r.samples[i]);
    all[i].insert(all[i].end(), r.samples[i].begin(), r.samples[i].end());
  }
  return c + "}}";
}

// Every scenario under one condition, as JSON.
std::string runCondition(const std::string& cond, const Options& o) {
  ConditionEnv env;
  enterCondition(cond, o.stress_threads, env);
  std::string c = "{\"condition\": " + jsonStr(cond) + ", \"sched\": " + jsonStr(env.sched) +
                  ", \"scenarios\": [";
  std::vector<std::uint32_t> all[kTasks];
  for (std::size_t s = 0; s < o.scenarios.size(); ++s) {
    const Result r = runScenario(o.scenarios[s], o.frames);
    c += std::string(s ? ", " : "") + scenarioJson(o.scenarios[s], r, all);
    std::fprintf(
        stderr, "  %s %s: cartesian max %u ns\n", cond.c_str(), o.scenarios[s].name.c_str(),
        r.samples[1].empty() ? 0u : *std::max_element(r.samples[1].begin(), r.samples[1].end()));
  }
  c += "], \"all_scenarios\": {";
  for (int i = 0; i < kTasks; ++i)
    c += std::string(i ? ", " : "") + jsonStr(kTaskNames[i]) + ": " + stats(all[i]);
  leaveCondition(env);
  return c + "}}";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseArgs(argc, argv, o)) return 2;
  addWorstPaths(o.scenarios);
  std::string out = "{\"frames_per_run\": " + std::to_string(o.frames) +
                    ", \"stress_threads\": " + std::to_string(o.stress_threads) +
                    ", \"conditions\": [";
  bool first = true;
  std::size_t pos = 0;
  while (pos <= o.conditions.size()) {
    const std::size_t comma = o.conditions.find(',', pos);
    const std::string cond =
        o.conditions.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? o.conditions.size() + 1 : comma + 1;
    if (cond != "plain" && cond != "stress" && cond != "fifo") {
      std::fprintf(stderr, "gcmsc-wcet-host: unknown condition '%s'\n", cond.c_str());
      return 2;
    }
    out += std::string(first ? "" : ", ") + runCondition(cond, o);
    first = false;
  }
  out += "]}\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}
