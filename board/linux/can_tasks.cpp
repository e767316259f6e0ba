// gcmsc-board --can IF0,IF1,IF2: the arm over CAN (can_arm.hpp). Task "sync" sends SYNC at the
// frame start; task "servo" reads the encoders and the F/T sensor after the sensor window,
// supervises (a typed fault stops the arm with its own cause and the primitive with its own
// result code, executive/driver_faults.hpp), runs the joint servo and sends the amplifier RPDOs
// (CiA 402 enable sequence while the executive has the amplifiers enabled, Shutdown otherwise);
// the Cartesian task runs the primitive (the card's guarded move, move_task.hpp, or with --uplink
// the stations' primitives) on the encoders' angles and the calibrated wrench. Run against the
// device emulators (gcmsc-can-emu) on vcan under qemu-system-aarch64 by
// test/board/board_vcan_test.sh.
#include "board/linux/app.hpp"
#include "core/arm/kinematics.hpp"
#include "executive/driver_faults.hpp"
#include "executive/frame_plan.hpp"

namespace gcmsc::board {
namespace {

std::int64_t protocolTime(const App& a) {
  return static_cast<std::int64_t>(a.frame) * kProtocolCycleNs;
}

void syncTask(void* p) {
  auto* a = static_cast<App*>(p);
  a->can.sync(protocolTime(*a));
}

// Sensors of this cycle, supervision, the joint servo and the amplifier commands.
void canServoTask(void* p) {
  auto* a = static_cast<App*>(p);
  const can::FaultSet& f = a->can.sense(protocolTime(*a));
  a->q = a->can.jointAngles();
  const ExecState st = a->exec->state();
  const bool active = st == ExecState::kRunning || st == ExecState::kStopping;
  // One cause per stop, the root cause; hand-controller faults only while teleoperation is on.
  if (active) (void)reportDriverFaults(*a->exec, relevantFaults(f, a->prim.params().fusion.teleop));
  if (a->arm.hold) {
    a->servo_load.reset(a->q);
    a->arm.hold = false;
  }
  a->tau.setZero();
  if (active) {
    (void)a->servo_load.step(a->q, a->tau);
    a->tau *= a->arm.scale;
  }
  a->can.command(a->tau, a->arm.enabled);
}

// One Cartesian cycle per the primitive's period (every frame for the card's own move; a
// primitive from the uplink brings its own period).
void canCartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->prim.running() || !cartesianDue(*a)) return;
  if (a->prim.status().cycle == 0) a->tn_start = forwardKinematics(a->model, a->q);
  GcmscInputs in;
  in.q = a->q;
  in.wrench = a->can.wrench();
  in.wrench_valid = a->can.wrenchValid();
  in.wrench_age = kCanSampleAge;
  in.hand_valid = false;
  in.sensor_fault = a->can.faults().any();
  GcmscOutputs out;
  const GcmscResult r = a->prim.step(in, out);
  a->servo_load.setTarget(out.q_cmd, a->prim.params().system.cartesianPeriod);
  ++a->step;
  if (!a->prim.running()) {
    // Measured (encoders over CAN), in the start TN frame.
    a->tn_end_mm =
        1000.0 * (a->tn_start.inverse() * forwardKinematics(a->model, a->q).translation());
    a->tn_end_set = true;
  }
  if (r != GcmscResult::kRunning) {
    a->exec->reportFault(StopCause::kPrimitiveEnded, static_cast<std::uint32_t>(r));
  }
}

}  // namespace

bool canSettled(void* app) {
  return static_cast<const App*>(app)->frame >= kCanSettleFrames;
}

// CAN mode: a bus that went bus-off is restarted here, only while the arm is not moving
// (idle or fault); a moving arm has already been stopped by the kFaultBusOff fault.
void housekeepingTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->can_mode) return;
  const ExecState st = a->exec->state();
  if (st != ExecState::kIdle && st != ExecState::kFault) return;
  for (int b = 0; b < can::protocol::kBusCount; ++b) {
    can::Bus& bus = a->can.master().bus(b);
    if (bus.state() == can::BusState::kBusOff) (void)bus.restart();
  }
}

// CAN mode: every device answered this cycle without a typed fault, and every amplifier is
// disabled and not in fault (so the enable sequence starts from a known state).
bool canHealthy(void* p) {
  const App* a = static_cast<App*>(p);
  return !a->can_mode ||
         (a->can.counters().cycles > 0 && !a->can.faults().any() && a->can.allDisabledNoFault());
}

std::size_t canTasks(App& a, const frame_plan::CanArmPlan& plan, void (*command)(void*),
                     TaskSpec (&t)[kMaxTasks]) {
  t[0] = frame_plan::task(plan.sync, syncTask, &a);
  t[1] = frame_plan::task(plan.servo, canServoTask, &a);
  t[2] = frame_plan::task(plan.cartesian, canCartesianTask, &a);
  t[3] = frame_plan::task(plan.command, command, &a);
  t[4] = frame_plan::task(plan.telemetry, telemetryTask, &a);
  t[5] = frame_plan::task(plan.housekeeping, housekeepingTask, &a);
  a.servo_task = 1;
  a.cart_task = 2;
  return 6;
}

void warmUpCan(App& a) {
  a.q = move_task::startQ();
  a.servo_load.reset(a.q);
  (void)a.servo_load.step(a.q, a.tau);
  if (a.prim.start(move_task::params(), a.q).ok()) {
    GcmscInputs in;
    in.q = a.q;
    in.wrench_valid = true;
    GcmscOutputs out;
    (void)a.prim.step(in, out);
    a.prim.abort(GcmscResult::kAborted);
  }
  a.tau.setZero();  // a.q is replaced by the encoders' angles from the first cycle on
}

}  // namespace gcmsc::board
