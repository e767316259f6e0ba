// The firmware self-test's door stage: the door task's servo and Cartesian loops against inputs
// recorded from host_sim (gen/record_door.cpp: door_open_auto at 1 ms, MuJoCo arm and door, the
// first door_task::kCycles cycles: measured joints, F/T wrench, hand controller) and compared
// with the host's outputs for the same inputs: each cycle's q_cmd (within kQTolerance) and result
// code from host_sim's own Gcmsc, and each cycle's joint servo torques (core's JointServo on the
// recorded angles, the firmware's gains and order) within kTauTolerance of the host build of
// core's (test/board/gen/record_door.cpp). The torque comparison guards against a known miscompile:
// arm-none-eabi-g++ 12.2 at -O2 without -fno-ivopts deletes dynamics_detail::linkFrames, so
// servoGainsForBandwidth's inertiaMatrix reads unwritten memory (mk/toolchain-cortexm7.mk).
// Run by an executive (servo, cartesian) on the SysTick tick.
#include <cmath>

#include "executive/executive.hpp"
#include "executive/frame_plan.hpp"
#include "executive/safety_latch.hpp"
#include "board/firmware/door_selftest.hpp"
#include "board/firmware/door_task.hpp"
#include "board/firmware/semihosting.hpp"
#include "board/firmware/systick.hpp"
#include "core/arm/puma560.hpp"
#include "core/servo/joint_servo.hpp"

namespace gcmsc::board {
namespace {

#include "door_recorded.inc"

namespace sh = semihost;

JointVec<6> vec6(const double* x) {
  JointVec<6> v;
  for (int i = 0; i < 6; ++i) v(i) = x[i];
  return v;
}

// The model, servo and primitive are constructed in runDoorSelfTest, not at static
// initialisation: puma560::model()'s dynamics tables live in another translation unit and need
// not be initialised before this one's statics. (The "wrong servo torques" once blamed on this
// were the linkFrames miscompile described above.)
JointServo<6>* g_door_servo_p = nullptr;
Gcmsc* g_door_prim_p = nullptr;
SafetyLatch g_door_arm;

struct DoorState {
  int k = 0;  // cycle of this frame
  double max_q_err = 0.0;
  double max_tau_err = 0.0;
  std::uint32_t result_mismatches = 0;
  std::uint32_t cart_cycles = 0;
  int first_bad_k = -1;
  bool plant_tau = false;  // "doortau": one expected torque moved by 10x kTauTolerance
};
DoorState g_ds;

void doorServoTask(void*) {
  if (g_ds.k >= door_task::kCycles) return;
  const DoorCycle& c = kDoorCycles[g_ds.k];
  JointVec<6> tau;
  (void)g_door_servo_p->step(vec6(c.q), tau);
  for (int i = 0; i < 6; ++i) {
    const double want = c.tau[i] + (g_ds.plant_tau && g_ds.k == 150 && i == 2 ? 1e-5 : 0.0);
    const double e = std::fabs(tau(i) - want);
    if (!(e <= g_ds.max_tau_err)) g_ds.max_tau_err = e;
    if (!(e <= door_task::kTauTolerance) && g_ds.first_bad_k < 0) g_ds.first_bad_k = g_ds.k;
  }
}

void doorCartesianTask(void*) {
  if (g_ds.k >= door_task::kCycles) return;
  const DoorCycle& c = kDoorCycles[g_ds.k];
  GcmscInputs in;
  in.q = vec6(c.q);
  in.wrench = vec6(c.w);
  in.wrench_valid = c.wv;
  in.wrench_age = c.wa;
  in.hand = vec6(c.h);
  in.hand_valid = c.hv;
  in.hand_age = c.ha;
  in.operator_stop = c.stop;
  in.sensor_fault = c.fault;
  GcmscOutputs out;
  const GcmscResult r = g_door_prim_p->step(in, out);
  if (static_cast<int>(r) != c.result) ++g_ds.result_mismatches;
  for (int i = 0; i < 6; ++i) {
    const double e = std::fabs(out.q_cmd(i) - c.qcmd[i]);
    if (!(e <= g_ds.max_q_err)) g_ds.max_q_err = e;
  }
  g_door_servo_p->setTarget(out.q_cmd, 0.001);
  ++g_ds.cart_cycles;
}

bool doorAmpsOff(void*) {
  return !g_door_arm.enabled;
}

const TaskSpec g_door_tasks[] = {
    frame_plan::task(frame_plan::kPlain.servo, doorServoTask, nullptr),
    frame_plan::task(frame_plan::kPlain.cartesian, doorCartesianTask, nullptr),
};
const StartCheck g_door_checks[] = {{"amplifiers disabled before start", doorAmpsOff, nullptr}};
Executive g_door_exec{kDefaultExecConfig, g_door_tasks, 2,      g_door_checks, 1,
                      sysTick(),          g_door_arm,   nullptr};

}  // namespace

int runDoorSelfTest(bool perturb, bool plant_tau) {
  g_ds.plant_tau = plant_tau;
  Transform tr_sensor;
  for (int i = 0; i < 16; ++i) tr_sensor.matrix()(i % 4, i / 4) = kDoorTrSensor[i];
  GcmscParams p = door_task::params(tr_sensor);
  if (perturb) p.force.forceGains(0) *= 1.01;  // a 1 % different gain must show
  const JointVec<6> q0 = vec6(kDoorQ0);
  static const ArmModel<6> model = puma560::model();
  static JointServo<6> servo{model, servoGainsForBandwidth(model, q0, 10.0, 1.0), 0.001};
  static Gcmsc prim{model};
  g_door_servo_p = &servo;
  g_door_prim_p = &prim;
  servo.reset(q0);
  if (!prim.start(p, q0).ok() || g_door_exec.init() != ExecStatus::kOk ||
      g_door_exec.requestStart() != ExecStatus::kOk) {
    sh::write("door: start refused\n");
    return 6;
  }
  SysTickTime& st = sysTick();
  const std::uint64_t first = st.ticks() + 1;
  for (int f = 0; f < door_task::kCycles; ++f) {
    g_ds.k = f;
    st.waitForTick(first + static_cast<std::uint64_t>(f));
    g_door_exec.runFrame(static_cast<std::uint64_t>(f),
                         (first + static_cast<std::uint64_t>(f)) * kDefaultExecConfig.frame_ns);
  }
  g_door_arm.setAmplifiersEnabled(false);
  sh::write("door: ");
  sh::writeUint(g_ds.cart_cycles);
  sh::write(" recorded host_sim cycles (door_open_auto, 1 ms), max |q_cmd fw - host| = ");
  sh::writeFixed(g_ds.max_q_err * 1e15, 1);
  sh::write("e-15 rad, result mismatches ");
  sh::writeUint(g_ds.result_mismatches);
  sh::write(", max |tau fw - host| = ");
  sh::writeFixed(g_ds.max_tau_err * 1e9, 3);
  sh::write("e-9 N m (tolerance ");
  sh::writeFixed(door_task::kTauTolerance * 1e9, 0);
  sh::write("e-9)");
  if (g_ds.first_bad_k >= 0) {
    sh::write(", servo torques differ from cycle ");
    sh::writeUint(static_cast<std::uint64_t>(g_ds.first_bad_k));
  }
  sh::write(", servo max_ns ");
  sh::writeUint(g_door_exec.stats(0).max_ns);
  sh::write(", cartesian max_ns ");
  sh::writeUint(g_door_exec.stats(1).max_ns);
  sh::write("\n");
  std::uint32_t misses =
      g_door_exec.stats(0).deadline_misses + g_door_exec.stats(1).deadline_misses;
  if (g_ds.cart_cycles != static_cast<std::uint32_t>(door_task::kCycles) ||
      !(g_ds.max_q_err <= door_task::kQTolerance) || g_ds.result_mismatches != 0 ||
      g_ds.first_bad_k >= 0 || !(g_ds.max_tau_err <= door_task::kTauTolerance) || misses != 0) {
    sh::write("door: FAIL (differs from the host)\n");
    return 6;
  }
  sh::write("door: ok\n");
  return 0;
}

}  // namespace gcmsc::board
