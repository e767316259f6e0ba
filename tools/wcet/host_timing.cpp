// gcmsc-wcet-host: execution-time distributions of the executive's tasks on the host (make wcet,
// tools/wcet/wcet.sh). Reported, never asserted: this is a shared, non-real-time VM.
//
// For every scenario (each paper task file's parameter set, plus the worst path) and every
// condition (plain; under CPU stress; under CPU stress with SCHED_FIFO + mlockall when permitted),
// the host build of the executive (libgcmsc_executive.a, the same sources as the card and the
// firmware) runs FRAMES 1 ms frames paced by clock_nanosleep(TIMER_ABSTIME) with gcmsc-board's
// task table (servo, cartesian, command, telemetry, housekeeping). Each task's every run is timed
// with CLOCK_MONOTONIC; the output is JSON (min, median, p99, p99.9, max, histogram per task).
//
// The plant is perfect (measured joints = the servo's setpoint, as the firmware's self-test):
// the paper tasks' contact scenes are host_sim's (MuJoCo), not linked here. Sensor inputs are
// scripted: the wrench is the parameter set's force setpoint plus the payload's weight (so force
// control sees a small error and keeps running), the hand controller follows the task's operator
// script. When a primitive ends (a monitor or end condition), it is restarted from its start
// posture (counted as "restarts"), so every frame runs the Cartesian task.
// Worst path: the firmware's all-sources scenario (executive/scenario.hpp: every motion
// source and monitor on) started with the wrist 0.03 rad from its singularity (the joint-safety
// monitor fires at 0.01 rad) and the position monitor 1 mm above the motion: the monitors are
// evaluated close to firing and the singularity distances computed on every cycle.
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
#include <time.h>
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

#include "executive/executive.hpp"
#include "executive/primitive_stop.hpp"
#include "executive/scenario.hpp"
#include "tools/wcet/start_postures.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/servo/joint_servo.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "tools/wcet/scene_start.hpp"

namespace {

using namespace gcmsc;
using namespace gcmsc::board;

std::uint64_t nowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

// The executive sees nominal time (each release exactly on time, 1 ns per reading), so a host
// stall (this VM wakes up to 2-3 ms late now and then) does not stop the measurement with a
// deadline miss; the pacing is real: waitUntilNs sleeps until the release in CLOCK_MONOTONIC.
// Execution times are measured by timedTask with CLOCK_MONOTONIC around each task; wake-ups
// later than 1 ms are counted per scenario.
class ClockTime final : public TimeSource {
 public:
  std::uint64_t nominal = 0;
  std::uint64_t real_base = 0;
  int late_wakeups = 0;
  std::uint64_t nowNs() override { return ++nominal; }
  void waitUntilNs(std::uint64_t t) override {
    if (t > nominal) nominal = t;
    const std::uint64_t real = real_base + t;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(real / 1000000000ull);
    ts.tv_nsec = static_cast<long>(real % 1000000000ull);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    if (::nowNs() > real + 1000000) ++late_wakeups;
  }
};

struct Arm final : ArmSafetyPort {
  bool enabled = false;
  double scale = 0.0;
  bool hold = false;
  void setAmplifiersEnabled(bool on) override { enabled = on; }
  void holdPosition() override { hold = true; }
  void setTorqueScale(double s) override { scale = s; }
};

struct Scenario {
  std::string name;
  GcmscParams params;
  JointVec<6> q0;
  taskfile::OperatorScript op;
  bool scripted_firmware_inputs = false;  // worst path: scenario::inputs()
};

struct Run {
  const Scenario* sc = nullptr;
  ArmModel<6> model = puma560::model();
  JointServo<6> servo{model, servoGainsForBandwidth(model, scenario::startQ(), 10.0, 1.0), 0.001};
  Gcmsc prim{model};
  Arm arm;
  JointVec<6> q = JointVec<6>::Zero();
  JointVec<6> tau = JointVec<6>::Zero();
  int step = 0;
  int restarts = 0;
  int start_failures = 0;
  GcmscResult last_end = GcmscResult::kIdle;
  int udp = -1;
  char line[512] = {};
  TimeSource* time = nullptr;
  Executive* exec = nullptr;
};

using gcmsc::wcet::kPostures;
using gcmsc::wcet::posture;

void restart(Run& r) {
  r.step = 0;
  for (int k = 0; k < kPostures; ++k) {
    r.q = posture(k, r.sc->q0);
    r.servo.reset(r.q);
    if (r.prim.start(r.sc->params, r.q).ok()) return;
  }
  ++r.start_failures;
}

void servoTask(void* p) {
  auto* r = static_cast<Run*>(p);
  if (r->arm.hold) {
    r->servo.reset(r->q);
    r->arm.hold = false;
  }
  (void)r->servo.step(r->q, r->tau);
  r->tau *= r->arm.scale;
}

void cartesianTask(void* p) {
  auto* r = static_cast<Run*>(p);
  if (!r->prim.running()) {
    restart(*r);
    ++r->restarts;
    if (!r->prim.running()) return;
  }
  GcmscInputs in;
  in.q = r->q;
  const double t = 0.001 * r->step;
  if (r->sc->scripted_firmware_inputs) {
    scenario::inputs(r->step % scenario::kSteps, in);
  } else {
    const GcmscParams& pp = r->sc->params;
    // Load weight in SENSOR plus the force setpoint (approximately: axes of SENSE ~ SENSOR).
    const Transform tn = forwardKinematics(r->model, r->q) * pp.system.trTool;
    const Transform ws = pp.system.trBase * tn * pp.system.trSensor;
    const Vec3 f =
        ws.linear().transpose() * Vec3(0.0, 0.0, -puma560::kGravity * pp.force.massProp.mass);
    const Vec3 c = pp.system.trSensor.inverse() * pp.force.massProp.com;
    in.wrench << f, c.cross(f);
    in.wrench += pp.force.forceSetpoints;
    in.wrench(2) += 0.2 * std::sin(6.0 * t);  // a small varying error
    in.wrench_valid = true;
    in.hand = handControllerHome() + r->sc->op.offsetAt(t);
    in.hand_valid = true;
  }
  GcmscOutputs out;
  const GcmscResult res = r->prim.step(in, out);
  r->servo.setTarget(out.q_cmd, r->sc->params.system.cartesianPeriod);
  r->q = out.q_cmd;
  ++r->step;
  if (res != GcmscResult::kRunning) r->last_end = res;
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
                static_cast<unsigned>(e.state()), toString(r->prim.result()), r->step,
                static_cast<unsigned long long>(e.framesRun()), e.stats(0).max_ns,
                e.stats(1).max_ns, e.maxFrameBusyNs(), r->arm.enabled ? 1 : 0);
}

void housekeepingTask(void* p) {
  auto* r = static_cast<Run*>(p);
  (void)r->exec->watchdogCheck(r->time->nowNs());
}

bool ampsOff(void* p) {
  return !static_cast<Run*>(p)->arm.enabled;
}

// Per-task samples: a wrapper around each task function.
struct Timed {
  void (*fn)(void*);
  void* ctx;
  std::vector<std::uint32_t>* samples;
};
void timedTask(void* p) {
  auto* t = static_cast<Timed*>(p);
  const std::uint64_t a = nowNs();
  t->fn(t->ctx);
  t->samples->push_back(static_cast<std::uint32_t>(std::min<std::uint64_t>(nowNs() - a, ~0u)));
}

constexpr int kTasks = 5;
const char* const kTaskNames[kTasks] = {"servo", "cartesian", "command", "telemetry",
                                        "housekeeping"};

struct Result {
  std::vector<std::uint32_t> samples[kTasks];
  int restarts = 0, start_failures = 0, misses = 0, overruns = 0;
  bool not_started = false;
  int late_wakeups = 0;
  std::string last_end;
};

Result runScenario(const Scenario& sc, int frames) {
  static ClockTime clock;
  Result res;
  auto* r = new Run;  // host tool: heap is fine
  r->sc = &sc;
  r->udp = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  static Timed timed[kTasks];
  void (*fns[kTasks])(void*) = {servoTask, cartesianTask, commandTask, telemetryTask,
                                housekeepingTask};
  for (int i = 0; i < kTasks; ++i) {
    timed[i] = Timed{fns[i], r, &res.samples[i]};
    res.samples[i].reserve(static_cast<std::size_t>(frames) + 1);
  }
  constexpr std::uint32_t kUs = 1000;
  // gcmsc-board's table (without --can).
  const TaskSpec tasks[kTasks] = {
      {"servo", 1, 0, 0, 150 * kUs, 200 * kUs, kActiveStates, timedTask, &timed[0]},
      {"cartesian", 1, 0, 200 * kUs, 400 * kUs, 700 * kUs, stateBit(ExecState::kRunning), timedTask,
       &timed[1]},
      {"command", 1, 0, 700 * kUs, 50 * kUs, 800 * kUs, kAlwaysStates, timedTask, &timed[2]},
      {"telemetry", 10, 0, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, timedTask, &timed[3]},
      {"housekeeping", 100, 5, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, timedTask,
       &timed[4]},
  };
  const StartCheck checks[] = {{"amplifiers disabled", ampsOff, r}};
  // The watchdog is generous: a host stall must not stop the measurement (misses are counted).
  ExecConfig cfg{1000000u, 1000000000u, 2u, 50u};
  Executive exec{cfg, tasks, kTasks, checks, 1, clock, r->arm, nullptr};
  r->exec = &exec;
  r->time = &clock;
  if (exec.init() != ExecStatus::kOk) {
    std::fprintf(stderr, "gcmsc-wcet-host: task table refused\n");
    std::exit(1);
  }
  restart(*r);
  if (!r->prim.running()) {  // no start posture accepted: reported, not measured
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
  clock.real_base = nowNs() + 1000000 - t0;
  for (int f = 0; f < frames; ++f) {
    const std::uint64_t start = t0 + static_cast<std::uint64_t>(f) * 1000000ull;
    clock.waitUntilNs(start);
    exec.runFrame(static_cast<std::uint64_t>(f), start);
    if (exec.state() != ExecState::kRunning) ++res.misses;  // not expected: nominal time
  }
  res.late_wakeups = clock.late_wakeups;
  for (int i = 0; i < kTasks; ++i)
    res.overruns += static_cast<int>(exec.stats(static_cast<std::size_t>(i)).overruns);
  res.restarts = r->restarts;
  res.start_failures = r->start_failures;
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

}  // namespace

int main(int argc, char** argv) {
  int frames = 1000;
  int stress_threads = 2;
  std::string conditions = "plain,stress,fifo";
  std::vector<Scenario> scs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (a == "--stress-threads" && i + 1 < argc) {
      stress_threads = std::atoi(argv[++i]);
    } else if (a == "--conditions" && i + 1 < argc) {
      conditions = argv[++i];
    } else {
      const taskfile::LoadResult lr = taskfile::loadFile(a);
      if (!lr.ok()) {
        std::fprintf(stderr, "gcmsc-wcet-host: %s\n", lr.errorText().c_str());
        return 2;
      }
      Scenario s;
      s.name = lr.task->name;
      s.params = lr.task->params;
      // Where host_sim's scene starts the arm; the scenario's posture for a task without one.
      if (!wcet::sceneStart(*lr.task, *lr.scene, s.q0)) s.q0 = scenario::startQ();
      s.op = lr.scene->operator_script;
      scs.push_back(s);
    }
  }
  if (frames < 10) {
    std::fprintf(stderr, "gcmsc-wcet-host: --frames >= 10\n");
    return 2;
  }
  {
    Scenario w;
    w.name = "worst_path";
    w.params = scenario::params();
    w.params.monitor.posThreshold = 0.0235;  // the all-sources motion reaches ~22.5 mm
    w.q0 = scenario::startQ();
    w.q0(4) = 0.03;  // wrist 0.03 rad from q5 = 0 (joint-safety limit 0.01 rad)
    w.scripted_firmware_inputs = true;
    scs.push_back(w);
  }
  std::string out = "{\"frames_per_run\": " + std::to_string(frames) +
                    ", \"stress_threads\": " + std::to_string(stress_threads) +
                    ", \"conditions\": [";
  bool first_cond = true;
  std::size_t pos = 0;
  while (pos <= conditions.size()) {
    const std::size_t comma = conditions.find(',', pos);
    const std::string cond =
        conditions.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? conditions.size() + 1 : comma + 1;
    if (cond != "plain" && cond != "stress" && cond != "fifo") {
      std::fprintf(stderr, "gcmsc-wcet-host: unknown condition '%s'\n", cond.c_str());
      return 2;
    }
    std::vector<std::thread> spin;
    if (cond != "plain") {  // started before SCHED_FIFO so that they stay SCHED_OTHER
      g_spin = true;
      for (int k = 0; k < stress_threads; ++k) spin.emplace_back(spinner, k);
    }
    std::string fifo_note = "not requested";
    bool fifo = false;
    if (cond == "fifo") {
      sched_param sp{};
      sp.sched_priority = 80;
      if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0 && sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
        fifo = true;
        fifo_note = "SCHED_FIFO 80 + mlockall";
      } else {
        fifo_note = std::string("SCHED_FIFO not permitted: ") + std::strerror(errno);
      }
    }
    std::string c = std::string(first_cond ? "" : ", ") + "{\"condition\": " + jsonStr(cond) +
                    ", \"sched\": " + jsonStr(fifo_note) + ", \"scenarios\": [";
    first_cond = false;
    std::vector<std::uint32_t> all[kTasks];
    for (std::size_t s = 0; s < scs.size(); ++s) {
      Result r = runScenario(scs[s], frames);
      c += std::string(s ? ", " : "") + "{\"scenario\": " + jsonStr(scs[s].name) +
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
      c += "}}";
      std::fprintf(
          stderr, "  %s %s: cartesian max %u ns\n", cond.c_str(), scs[s].name.c_str(),
          r.samples[1].empty() ? 0u : *std::max_element(r.samples[1].begin(), r.samples[1].end()));
    }
    c += "], \"all_scenarios\": {";
    for (int i = 0; i < kTasks; ++i)
      c += std::string(i ? ", " : "") + jsonStr(kTaskNames[i]) + ": " + stats(all[i]);
    c += "}}";
    out += c;
    g_spin = false;
    for (std::thread& t : spin) t.join();
    if (fifo) {
      sched_param sp{};
      (void)sched_setscheduler(0, SCHED_OTHER, &sp);
    }
  }
  out += "]}\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}
