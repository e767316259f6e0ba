// gcmsc-wcet-a64: the aarch64 instruction-count program of make wcet (tools/wcet/wcet.sh), run
// under qemu-aarch64 with tools/wcet/insn_plugin.c. The executive (the card's sources) runs the
// card's frame plan (executive/frame_plan.hpp kPlain) with the card's servo and Cartesian bodies
// (executive/arm_tasks.hpp) for kFrames frames per scenario on a perfect plant
// (tools/wcet/plant_run.hpp), with a stepping fake clock (the instruction counts come from the
// plugin, not from the clock):
//   worst_path            the firmware self-test's all-sources scenario (executive/scenario.hpp)
//   worst_path_singular   the same from 0.03 rad off the wrist singularity, position monitor 1 mm
//                         above the motion
//   card_move             gcmsc-board's CAN move (board/linux/move_task.hpp)
//   <paper task>          every tasks/paper/*.toml parameter set (raw bytes from the host,
//                         gcmsc-wcet-params), wrench = payload weight + force setpoint, hand home
// A primitive that ends is restarted. The plugin counts between marker functions around the
// servo body, the Cartesian body and each whole frame (Executive::runFrame); wcet.sh reads their
// addresses from the ELF with nm. INSTRUCTIONS, NOT CYCLES.
#include <cstdio>
#include <cstring>

#include "board/linux/move_task.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "executive/arm_tasks.hpp"
#include "executive/executive.hpp"
#include "executive/frame_plan.hpp"
#include "executive/scenario.hpp"
#include "tools/wcet/plant_run.hpp"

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

enum class Inputs { kFirmware, kWeight };

struct App {
  wcet::PlantRun run;
  Inputs inputs = Inputs::kFirmware;
  std::uint32_t counts = 0;
};
App g_app;

void servoTask(void* p) {
  wcet::PlantRun& r = static_cast<App*>(p)->run;
  gcmsc_wcet_b_servo();
  servoCycle(r.servo, r.arm, r.q, r.tau);
  gcmsc_wcet_e_servo();
}

void cartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  wcet::PlantRun& r = a->run;
  if (!wcet::keepRunning(r)) return;
  GcmscInputs in;
  if (a->inputs == Inputs::kFirmware) {
    scenario::inputs(r.step % scenario::kSteps, in);
  } else {
    in.wrench = wcet::weightWrench(r);
    in.wrench(2) += 0.2 * static_cast<double>((r.step % 50) - 25) / 25.0;
    in.wrench_valid = true;
    in.hand = handControllerHome();
    in.hand_valid = true;
  }
  gcmsc_wcet_b_cart();
  (void)perfectPlantCycle(r.prim, r.servo, in, r.q);
  gcmsc_wcet_e_cart();
  ++r.step;
}

void countTask(void* p) {
  ++static_cast<App*>(p)->counts;
}

bool ampsOff(void* p) {
  return !static_cast<App*>(p)->run.arm.enabled;
}

// The card's frame plan; command, telemetry and housekeeping only count their runs here.
const TaskSpec g_tasks[] = {
    frame_plan::task(frame_plan::kPlain.servo, servoTask, &g_app),
    frame_plan::task(frame_plan::kPlain.cartesian, cartesianTask, &g_app),
    frame_plan::task(frame_plan::kPlain.command, countTask, &g_app),
    frame_plan::task(frame_plan::kPlain.telemetry, countTask, &g_app),
    frame_plan::task(frame_plan::kPlain.housekeeping, countTask, &g_app),
};
const StartCheck g_checks[] = {{"amplifiers disabled", ampsOff, &g_app}};

// `source` says where the parameter set comes from (printed for the report).
void runScenario(const char* name, const char* source, const GcmscParams& params,
                 const JointVec<6>& q0, Inputs in) {
  App& a = g_app;
  wcet::PlantRun& r = a.run;
  r.params = params;
  r.q0 = q0;
  a.inputs = in;
  r.restarts = r.start_failures = 0;
  static FakeTime clock;
  ExecConfig cfg = kDefaultExecConfig;
  cfg.watchdog_timeout_ns = 1000000000u;
  Executive exec{cfg, g_tasks, 5, g_checks, 1, clock, r.arm, nullptr};
  if (exec.init() != ExecStatus::kOk) {
    std::printf("scenario %s: task table refused\n", name);
    return;
  }
  wcet::restart(r);
  if (!r.prim.running()) {
    std::printf("scenario %s not_started (no start posture of %d accepted)\n", name,
                wcet::kPostures);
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
              r.restarts, r.start_failures, static_cast<unsigned>(exec.state()));
  std::printf("source %s: %s\n", name, source);
  r.prim.abort(GcmscResult::kAborted);
}

}  // namespace

int main(int argc, char** argv) {
  // "only NAME": run one scenario (the harness runs each scenario alone for its maximum).
  const char* only = argc >= 3 && std::strcmp(argv[1], "only") == 0 ? argv[2] : nullptr;
  auto want = [&](const char* n) { return only == nullptr || std::strcmp(only, n) == 0; };
  if (want("worst_path")) {
    runScenario("worst_path", scenario::kName, scenario::params(), scenario::startQ(),
                Inputs::kFirmware);
  }
  if (want("worst_path_singular")) {
    GcmscParams p;
    JointVec<6> q;
    wcet::singularWorstPath(p, q);
    runScenario("worst_path_singular", wcet::kSingularSource, p, q, Inputs::kFirmware);
  }
  if (want("card_move")) {
    runScenario("card_move", "board/linux/move_task.hpp", move_task::params(), move_task::startQ(),
                Inputs::kWeight);
  }
  for (int i = 0; i < kPaperTasks; ++i) {
    if (!want(kPaperNames[i])) continue;
    GcmscParams p;
    std::memcpy(static_cast<void*>(&p), kPaperParams[i], sizeof p);
    // The start posture of host_sim's scene for the task (gcmsc-wcet-params), else the scenario's.
    JointVec<6> q0;
    for (int j = 0; j < 6; ++j) q0(j) = kPaperStartQ[i][j];
    if (q0.isZero()) q0 = scenario::startQ();
    runScenario(kPaperNames[i], "tasks/paper/*.toml", p, q0, Inputs::kWeight);
  }
  std::printf("done\n");
  return 0;
}
