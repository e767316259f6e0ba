// gcmsc-wcet-a64: the aarch64 instruction-count program of make wcet (tools/wcet/wcet.sh), run
// under qemu-aarch64 with tools/wcet/insn_plugin.c. The executive (same sources as the card)
// runs the firmware's task table (servo, cartesian, command, telemetry, housekeeping) for
// kFrames frames per scenario on a perfect plant, with a stepping fake clock (the instruction
// counts come from the plugin, not from the clock):
//   worst_path            the firmware self-test's all-sources scenario
//   (executive/scenario.hpp) worst_path_singular   the same from 0.03 rad off the wrist
//   singularity, position monitor 1 mm
//                         above the motion (the host timing's worst path)
//   card_move             gcmsc-board's CAN move (board/linux/move_task.hpp)
//   <paper task>          every tasks/paper/*.toml parameter set (raw bytes from the host,
//                         gcmsc-wcet-params), wrench = payload weight + force setpoint, hand home
// A primitive that ends is restarted. Marker functions around the servo task, the Cartesian task
// and each whole frame (Executive::runFrame) are where the plugin counts; the program prints the
// marker addresses are read from the ELF by nm. INSTRUCTIONS, NOT CYCLES.
#include <cstdio>
#include <cstring>

#include "executive/executive.hpp"
#include "executive/scenario.hpp"
#include "board/linux/move_task.hpp"
#include "tools/wcet/start_postures.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/servo/joint_servo.hpp"

namespace {
#include "paper_params.inc"
}

// Markers: distinct bodies (no identical-code folding), never inlined.
volatile int g_wcet_mark;
extern "C" {
__attribute__((noinline)) void gcmsc_wcet_b_servo() {
  g_wcet_mark = 1;
}
__attribute__((noinline)) void gcmsc_wcet_e_servo() {
  g_wcet_mark = 2;
}
__attribute__((noinline)) void gcmsc_wcet_b_cart() {
  g_wcet_mark = 3;
}
__attribute__((noinline)) void gcmsc_wcet_e_cart() {
  g_wcet_mark = 4;
}
__attribute__((noinline)) void gcmsc_wcet_b_frame() {
  g_wcet_mark = 5;
}
__attribute__((noinline)) void gcmsc_wcet_e_frame() {
  g_wcet_mark = 6;
}
}

namespace {

using namespace gcmsc;
using namespace gcmsc::board;

static_assert(sizeof(GcmscParams) == kHostParamsSize,
              "GcmscParams layout differs between the host and aarch64");

constexpr int kFrames = 200;

struct FakeTime final : TimeSource {
  std::uint64_t t = 0;
  std::uint64_t nowNs() override { return t += 10; }
  void waitUntilNs(std::uint64_t x) override {
    if (x > t) t = x;
  }
};

struct Arm final : ArmSafetyPort {
  bool enabled = false;
  double scale = 0.0;
  void setAmplifiersEnabled(bool on) override { enabled = on; }
  void holdPosition() override {}
  void setTorqueScale(double s) override { scale = s; }
};

enum class Inputs { kFirmware, kWeight };

struct App {
  ArmModel<6> model = puma560::model();
  JointServo<6> servo{model, servoGainsForBandwidth(model, scenario::startQ(), 10.0, 1.0), 0.001};
  Gcmsc prim{model};
  Arm arm;
  GcmscParams params;
  JointVec<6> q0 = JointVec<6>::Zero();
  JointVec<6> q = JointVec<6>::Zero();
  JointVec<6> tau = JointVec<6>::Zero();
  Inputs inputs = Inputs::kFirmware;
  int step = 0;
  int restarts = 0;
  int start_failures = 0;
  std::uint32_t counts = 0;
};
App g_app;

using gcmsc::wcet::kPostures;
using gcmsc::wcet::posture;

void restart(App& a) {
  a.step = 0;
  for (int k = 0; k < kPostures; ++k) {
    a.q = posture(k, a.q0);
    a.servo.reset(a.q);
    if (a.prim.start(a.params, a.q).ok()) return;
  }
  ++a.start_failures;
}

void servoTask(void* p) {
  auto* a = static_cast<App*>(p);
  gcmsc_wcet_b_servo();
  (void)a->servo.step(a->q, a->tau);
  a->tau *= a->arm.scale;
  gcmsc_wcet_e_servo();
}

void cartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->prim.running()) {
    restart(*a);
    ++a->restarts;
  }
  GcmscInputs in;
  in.q = a->q;
  if (a->inputs == Inputs::kFirmware) {
    scenario::inputs(a->step % scenario::kSteps, in);
  } else {
    const GcmscParams& pp = a->params;
    const Transform ws = pp.system.trBase * forwardKinematics(a->model, a->q) * pp.system.trTool *
                         pp.system.trSensor;
    const Vec3 f =
        ws.linear().transpose() * Vec3(0.0, 0.0, -puma560::kGravity * pp.force.massProp.mass);
    const Vec3 c = pp.system.trSensor.inverse() * pp.force.massProp.com;
    in.wrench << f, c.cross(f);
    in.wrench += pp.force.forceSetpoints;
    in.wrench(2) += 0.2 * static_cast<double>((a->step % 50) - 25) / 25.0;
    in.wrench_valid = true;
    in.hand = handControllerHome();
    in.hand_valid = true;
  }
  GcmscOutputs out;
  gcmsc_wcet_b_cart();
  (void)a->prim.step(in, out);
  gcmsc_wcet_e_cart();
  a->servo.setTarget(out.q_cmd, a->params.system.cartesianPeriod);
  a->q = out.q_cmd;
  ++a->step;
}

void countTask(void* p) {
  ++static_cast<App*>(p)->counts;
}

bool ampsOff(void* p) {
  return !static_cast<App*>(p)->arm.enabled;
}

constexpr std::uint32_t kUs = 1000;
const TaskSpec g_tasks[] = {
    {"servo", 1, 0, 0, 150 * kUs, 200 * kUs, kActiveStates, servoTask, &g_app},
    {"cartesian", 1, 0, 200 * kUs, 400 * kUs, 700 * kUs, stateBit(ExecState::kRunning),
     cartesianTask, &g_app},
    {"command", 1, 0, 700 * kUs, 50 * kUs, 800 * kUs, kAlwaysStates, countTask, &g_app},
    {"telemetry", 10, 0, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, countTask, &g_app},
    {"housekeeping", 100, 5, 800 * kUs, 100 * kUs, 950 * kUs, kAlwaysStates, countTask, &g_app},
};
const StartCheck g_checks[] = {{"amplifiers disabled", ampsOff, &g_app}};

void runScenario(const char* name, const GcmscParams& params, const JointVec<6>& q0, Inputs in) {
  App& a = g_app;
  a.params = params;
  a.q0 = q0;
  a.inputs = in;
  a.restarts = a.start_failures = 0;
  static FakeTime clock;
  ExecConfig cfg = kDefaultExecConfig;
  cfg.watchdog_timeout_ns = 1000000000u;
  Executive exec{cfg, g_tasks, 5, g_checks, 1, clock, a.arm, nullptr};
  if (exec.init() != ExecStatus::kOk) {
    std::printf("scenario %s: task table refused\n", name);
    return;
  }
  restart(a);
  if (!a.prim.running()) {
    std::printf("scenario %s not_started (no start posture of %d accepted)\n", name, kPostures);
    return;
  }
  if (exec.requestStart() != ExecStatus::kOk) {
    std::printf("scenario %s: start refused\n", name);
    return;
  }
  const std::uint64_t t0 = clock.t + 1000000;
  for (int f = 0; f < kFrames; ++f) {
    const std::uint64_t start = t0 + static_cast<std::uint64_t>(f) * 1000000u;
    clock.waitUntilNs(start);
    gcmsc_wcet_b_frame();
    exec.runFrame(static_cast<std::uint64_t>(f), start);
    gcmsc_wcet_e_frame();
  }
  std::printf("scenario %s frames %d restarts %d start_failures %d state %u\n", name, kFrames,
              a.restarts, a.start_failures, static_cast<unsigned>(exec.state()));
  a.prim.abort(GcmscResult::kAborted);
}

}  // namespace

int main(int argc, char** argv) {
  // "only NAME": run one scenario (the harness runs each scenario alone for its maximum).
  const char* only = argc >= 3 && std::strcmp(argv[1], "only") == 0 ? argv[2] : nullptr;
  auto want = [&](const char* n) { return only == nullptr || std::strcmp(only, n) == 0; };
  if (want("worst_path")) {
    runScenario("worst_path", scenario::params(), scenario::startQ(), Inputs::kFirmware);
  }
  if (want("worst_path_singular")) {
    GcmscParams p = scenario::params();
    p.monitor.posThreshold = 0.0235;
    JointVec<6> q = scenario::startQ();
    q(4) = 0.03;
    runScenario("worst_path_singular", p, q, Inputs::kFirmware);
  }
  if (want("card_move")) {
    runScenario("card_move", move_task::params(), move_task::startQ(), Inputs::kWeight);
  }
  for (int i = 0; i < kPaperTasks; ++i) {
    if (!want(kPaperNames[i])) continue;
    GcmscParams p;
    std::memcpy(static_cast<void*>(&p), kPaperParams[i], sizeof p);
    // The start posture of host_sim's scene for the task (gcmsc-wcet-params), else the scenario's.
    JointVec<6> q0;
    for (int j = 0; j < 6; ++j) q0(j) = kPaperStartQ[i][j];
    if (q0.isZero()) q0 = scenario::startQ();
    runScenario(kPaperNames[i], p, q0, Inputs::kWeight);
  }
  std::printf("done\n");
  return 0;
}
