// Cortex-M7 firmware self-test, run on qemu-system-arm -M mps2-an500 by test/board/firmware_test.sh
// and tools/wcet. Reports over semihosting; the exit code is the verdict:
//   0 pass, 1 kinematics differ from the host's, 2 executive misbehaved, 3 assert, 4 fault,
//   5 the CAN part failed (the CAN stage, can_selftest.cpp: drivers through the loopback CAN port),
//   6 the door part failed (the door stage, door_selftest.cpp: recorded host_sim door inputs),
//   7 the gripper part failed (gripper_selftest.cpp: the gripper command through the loopback).
// Kinematics stage: core's forward kinematics and Jacobian against values the host build computed.
// Executive stage: the cyclic executive on the SysTick tick for kFrames 1 ms frames with the servo
// task
//   (core's JointServo, gravity compensation), the Cartesian task (Gcmsc::step on the
//   all-sources scenario of scenario.hpp, each step's q_cmd and result compared with the host's),
//   command, telemetry and housekeeping; then an orderly safe stop. Per-task maxima are
//   printed: under -icount shift=0 the "ns" are instructions (resolution 40), not cycles.
// Command line (qemu -append): "perturb" corrupts one expected value, to show the kinematics stage
// can fail; "miss" makes the Cartesian stand-in overrun its deadline once, to show the executive
// stage can fail; "canmute" silences one amplifier emulator, to show the CAN stage (through the
// loopback) can fail; "doorgain" changes one force gain by 1 %, "doortau" moves one expected servo
// torque by 1e-5 N m, to show the door stage (recorded door inputs: q_cmd and servo torques) can
// fail; "gripfault" leaves out the gripper stage's injected fault, to show that stage can fail.
#include <cstring>

#include "executive/executive.hpp"
#include "executive/frame_plan.hpp"
#include "executive/primitive_stop.hpp"
#include "executive/safety_latch.hpp"
#include "board/firmware/can_selftest.hpp"
#include "board/firmware/gripper_selftest.hpp"
#include "board/firmware/door_selftest.hpp"
#include "board/firmware/emergency.hpp"
#include "executive/scenario.hpp"
#include "board/firmware/selftest_cases.hpp"
#include "board/firmware/semihosting.hpp"
#include "board/firmware/systick.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/servo/joint_servo.hpp"

namespace gcmsc::board {
namespace {

#include "fw_expected.inc"

namespace sh = semihost;

constexpr std::uint32_t kFrames = scenario::kSteps;

double kinematicsMaxError(bool perturb) {
  const ArmModel<6> arm = puma560::model();
  double worst = 0.0;
  for (int k = 0; k < selftest::kKinCases; ++k) {
    const auto& qa = selftest::kKinQ[static_cast<std::size_t>(k)];
    JointVec<6> q;
    for (int i = 0; i < 6; ++i) q(i) = qa[static_cast<std::size_t>(i)];
    const Transform t = forwardKinematics(arm, q);
    const Jacobian<6> j = jacobian(arm, q, Vec3(0.0, 0.0, 0.2));
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        double want = kExpectedT[k][r * 4 + c];
        if (perturb && k == 3 && r == 0 && c == 3) want += 1e-9;
        const double e = std::fabs(t.matrix()(r, c) - want);
        if (!(e <= worst)) worst = e;  // NaN propagates as "worse"
      }
    }
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        const double e = std::fabs(j(r, c) - kExpectedJ[k][r * 6 + c]);
        if (!(e <= worst)) worst = e;
      }
    }
  }
  return worst;
}

// ---- the arm side of the self-test: a perfect plant (measured = commanded).
using Arm = SafetyLatch;

struct ServoCtx {
  JointServo<6>* servo;
  Arm* arm;
  JointVec<6> q;
  JointVec<6> tau;
  std::uint32_t bad;
};

void servoTask(void* p) {
  auto* c = static_cast<ServoCtx*>(p);
  const ServoStatus s = c->servo->step(c->q, c->tau);
  if (s != ServoStatus::kOk && s != ServoStatus::kSaturated) ++c->bad;
  c->tau *= c->arm->scale;
}

struct CartCtx {
  Gcmsc* prim;
  ServoCtx* servo;
  JointServo<6>* js;
  std::uint32_t cycles;
  bool miss_once;
  double max_q_err;
  std::uint32_t result_mismatches;
  double sink;
};

// One Cartesian cycle: the primitive's step on the scenario's inputs, its setpoint to the servo,
// and the comparison with what the host computed for the same step.
void cartesianTask(void* p) {
  auto* c = static_cast<CartCtx*>(p);
  const int k = static_cast<int>(c->cycles);
  if (k >= scenario::kSteps) return;
  GcmscInputs in;
  in.q = c->servo->q;
  scenario::inputs(k, in);
  GcmscOutputs out;
  const GcmscResult r = c->prim->step(in, out);
  if (static_cast<int>(r) != kExpectedResult[k]) ++c->result_mismatches;
  for (int i = 0; i < 6; ++i) {
    const double e = std::fabs(out.q_cmd(i) - kExpectedQcmd[k][i]);
    if (!(e <= c->max_q_err)) c->max_q_err = e;
  }
  c->js->setTarget(out.q_cmd, 0.001);
  c->servo->q = out.q_cmd;  // the perfect plant follows
  ++c->cycles;
  if (c->miss_once && c->cycles == 50) {
    // Burn past the 700 us deadline once (about 1.5 ms of instructions under -icount).
    volatile double x = 1.0;
    for (int i = 0; i < 300000; ++i) x = x * 1.0000001;
    c->sink += x;
  }
}

struct Counter {
  std::uint32_t n;
};
void countTask(void* p) {
  ++static_cast<Counter*>(p)->n;
}

void watchdogTick(void* p, std::uint64_t now_ns) {
  (void)static_cast<Executive*>(p)->watchdogCheck(now_ns);
}

void emergencyOff(void* p) {
  static_cast<Arm*>(p)->setAmplifiersEnabled(false);
}

bool checkAmpsDisabled(void* p) {
  return !static_cast<Arm*>(p)->enabled;
}

// Static objects: the firmware has no heap, everything lives here.
const ArmModel<6> g_model = puma560::model();
JointServo<6> g_servo{
    g_model, servoGainsForBandwidth(g_model, JointVec<6>::Zero().eval(), 10.0, 1.0), 0.001};
Arm g_arm;
ServoCtx g_servo_ctx{&g_servo, &g_arm, scenario::startQ(), JointVec<6>::Zero(), 0};
Gcmsc g_prim{g_model};
CartCtx g_cart_ctx{&g_prim, &g_servo_ctx, &g_servo, 0, false, 0.0, 0, 0.0};
Counter g_cmd{0}, g_telem{0}, g_house{0};

constexpr const frame_plan::ArmPlan& kPlan = frame_plan::kPlain;
const TaskSpec g_tasks[] = {
    frame_plan::task(kPlan.servo, servoTask, &g_servo_ctx),
    frame_plan::task(kPlan.cartesian, cartesianTask, &g_cart_ctx),
    frame_plan::task(kPlan.command, countTask, &g_cmd),
    frame_plan::task(kPlan.telemetry, countTask, &g_telem),
    frame_plan::task(kPlan.housekeeping, countTask, &g_house),
};
const StartCheck g_checks[] = {{"amplifiers disabled before start", checkAmpsDisabled, &g_arm}};
Executive g_exec{kDefaultExecConfig, g_tasks, 5, g_checks, 1, sysTick(), g_arm, nullptr};

bool has(const char* cmdline, const char* word) {
  return std::strstr(cmdline, word) != nullptr;
}

// The executive's, every task's and the primitive's figures.
void printExecutiveReport() {
  sh::write("executive: frames ");
  sh::writeUint(g_exec.framesRun());
  sh::write(" skipped ");
  sh::writeUint(g_exec.framesSkipped());
  sh::write(" state ");
  sh::writeUint(static_cast<unsigned>(g_exec.state()));
  sh::write(" cause ");
  sh::writeUint(static_cast<unsigned>(g_exec.stopCause()));
  sh::write("\n");
  for (std::size_t i = 0; i < g_exec.taskCount(); ++i) {
    const TaskStats& s = g_exec.stats(i);
    sh::write("task ");
    sh::write(g_tasks[i].name);
    sh::write(" runs ");
    sh::writeUint(s.runs);
    sh::write(" budget_ns ");
    sh::writeUint(g_tasks[i].budget_ns);
    sh::write(" max_ns ");
    sh::writeUint(s.max_ns);
    sh::write(" mean_ns ");
    sh::writeUint(s.runs ? s.total_ns / s.runs : 0);
    sh::write(" overruns ");
    sh::writeUint(s.overruns);
    sh::write(" deadline_misses ");
    sh::writeUint(s.deadline_misses);
    sh::write(" max_late_ns ");
    sh::writeUint(s.max_release_lateness_ns);
    sh::write("\n");
  }
  sh::write("primitive: ");
  sh::write(toString(g_prim.result()));
  sh::write(" after ");
  sh::writeUint(g_cart_ctx.cycles);
  sh::write(" cycles, max |q_cmd fw - host| = ");
  sh::writeFixed(g_cart_ctx.max_q_err * 1e15, 1);
  sh::write("e-15 rad, result mismatches ");
  sh::writeUint(g_cart_ctx.result_mismatches);
  sh::write("\nframe: max busy ns ");
  sh::writeUint(g_exec.maxFrameBusyNs());
  sh::write("\n");
}

// The verdict of the executive stage: 0, or the exit code (after its FAIL line).
int executiveVerdict(bool stop_sent) {
  if (g_exec.stopCause() == StopCause::kDeadlineMissed &&
      g_prim.result() != GcmscResult::kDeadlineMissed) {
    sh::write("primitive: FAIL (not ended with deadline_missed)\n");
    return 2;
  }
  if (!(g_cart_ctx.max_q_err <= scenario::kQTolerance) || g_cart_ctx.result_mismatches != 0) {
    sh::write("primitive: FAIL (differs from the host)\n");
    return 1;
  }
  bool ok = stop_sent && g_exec.state() == ExecState::kIdle &&
            g_exec.stopCause() == StopCause::kStopRequested && !g_arm.enabled &&
            g_servo_ctx.bad == 0 && g_exec.stats(0).runs >= kFrames &&
            g_exec.stats(1).runs == kFrames && g_telem.n >= kFrames / 10 && g_house.n >= 1;
  for (std::size_t i = 0; i < g_exec.taskCount(); ++i) {
    ok = ok && g_exec.stats(i).deadline_misses == 0;
  }
  if (!ok) {
    sh::write("executive: FAIL");
    if (g_exec.stopCause() == StopCause::kDeadlineMissed) {
      sh::write(" (deadline missed by task ");
      sh::writeUint(g_exec.deadlineTask());
      sh::write(")");
    }
    sh::write("\n");
    return 2;
  }
  sh::write("executive: ok\n");
  return 0;
}

// Executive stage: the executive on the SysTick tick with the scenario, then its safe stop. The
// start and the frame loop stay in this one function: the instructions between a tick and the first
// task set the phase of the SysTick counts the self-test prints.
int runExecutive(bool miss) {
  g_cart_ctx.miss_once = miss;
  setFirmwareEmergencyStop(emergencyOff, &g_arm);
  if (g_exec.init() != ExecStatus::kOk) {
    sh::write("executive: init refused the table\n");
    return 2;
  }
  g_servo.reset(g_servo_ctx.q);
  g_exec.setStopHook(abortPrimitiveOnStop, &g_prim);
  if (!g_prim.start(scenario::params(), g_servo_ctx.q).ok()) {
    sh::write("primitive: the scenario's parameter set was refused\n");
    return 2;
  }
  SysTickTime& st = sysTick();
  st.setTickHook(watchdogTick, &g_exec);
  st.start(kDefaultExecConfig.frame_ns);
  if (g_exec.requestStart() != ExecStatus::kOk || !g_arm.enabled) {
    sh::write("executive: safe start refused\n");
    return 2;
  }
  // Frame k starts at SysTick tick first + k, whose time is (first + k) * frame_ns by the time
  // source's definition (the first reload may come at once after start()).
  const std::uint64_t first = st.ticks() + 1;
  std::uint64_t frame = 0;
  bool stop_sent = false;
  // kFrames running, then the safe stop (bounded: hold + ramp frames, plus margin).
  const std::uint64_t limit =
      kFrames + kDefaultExecConfig.hold_frames + kDefaultExecConfig.ramp_frames + 10;
  for (; frame < limit; ++frame) {
    st.waitForTick(first + frame);
    g_exec.runFrame(frame, (first + frame) * kDefaultExecConfig.frame_ns);
    if (frame + 1 == kFrames && g_exec.state() == ExecState::kRunning) {
      stop_sent = g_exec.requestStop() == ExecStatus::kOk;
    }
    if (g_exec.state() == ExecState::kIdle || g_exec.state() == ExecState::kFault) break;
  }
  st.setTickHook(nullptr, nullptr);
  printExecutiveReport();
  return executiveVerdict(stop_sent);
}

}  // namespace
}  // namespace gcmsc::board

int main() {
  using namespace gcmsc::board;
  char cmdline[128];
  if (!semihost::commandLine(cmdline, sizeof cmdline)) cmdline[0] = '\0';
  semihost::write("gcmsc firmware self-test (Cortex-M7, mps2-an500)\n");
  const double err = kinematicsMaxError(has(cmdline, "perturb"));
  semihost::write("kinematics: 8 cases, max |fw - host| = ");
  semihost::writeFixed(err * 1e15, 1);
  semihost::write("e-15\n");
  if (!(err <= selftest::kKinTolerance)) {
    semihost::write("kinematics: FAIL (tolerance 1e-12)\n");
    return 1;
  }
  semihost::write("kinematics: ok\n");
  const int rc = runExecutive(has(cmdline, "miss"));
  if (rc != 0) return rc;
  const int can_rc = runCanSelfTest(has(cmdline, "canmute"));
  if (can_rc != 0) return can_rc;
  const int door_rc = runDoorSelfTest(has(cmdline, "doorgain"), has(cmdline, "doortau"));
  if (door_rc != 0) return door_rc;
  const int grip_rc = runGripperSelfTest(has(cmdline, "gripfault"));
  if (grip_rc != 0) return grip_rc;
  semihost::write("self-test: PASS\n");
  return 0;
}
