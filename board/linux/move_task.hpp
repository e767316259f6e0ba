// The card's built-in task for the CAN path (gcmsc-board --can): a guarded free-space move with
// force control holding zero contact force, shared by the board and by the device emulators'
// plant (test/board/emu/), so that both agree on the payload and the sensor mounting. The card
// has no task-file parser (no heap); the paper's tasks need contact scenes host_sim has and the
// emulator's plant does not.
//
// Every value here is not in the paper: chosen so that the run is short (0.6 s of protocol time)
// and its result code says whether the CAN path works end to end:
//  - the F/T reading of the payload's weight goes sensor -> CAN -> calibration -> Gcmsc, which
//    removes it with massProp; if any link of that chain is wrong the residual force exceeds the
//    dead zone and the 1 N end condition, and the run ends in end_time (or force_threshold)
//    instead of end_conditions_met;
//  - the motion (20 mm along TN x, 10 mm along TN z, 0.1 rad about TN z in 0.4 s) is driven by
//    the servo's torques through the amplifier emulators into the plant and read back by the
//    encoders; the emulator reports how far TN moved.
#pragma once

#include "core/arm/arm_model.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc::board::move_task {

/// Payload beyond the sensor [kg] and its centre of mass in TN [m]: a 1 kg tool 0.1 m out
/// (light enough that the servo's PD with gravity compensation tracks it; a chosen value).
inline constexpr double kLoadMassKg = 1.0;
inline Vec3 loadComTn() {
  return Vec3(0.0, 0.0, 0.10);
}
/// TN -> SENSOR: the sensor 50 mm along TN z (as the firmware scenario).
inline Transform trSensor() {
  return trans(0.0, 0.0, 0.05);
}
/// Start posture: the PUMA's home posture, as the firmware scenario's.
inline JointVec<6> startQ() {
  return puma560::homeQ();
}
/// Relative TN motion of the move.
inline Transform motion() {
  return trans(0.02, 0.0, 0.01) * rotZ(0.1);
}

inline GcmscParams params() {
  GcmscParams p;
  p.system.cartesianPeriod = 0.001;
  p.system.trSensor = trSensor();
  p.system.maxSensorAge = 0.005;
  p.trajectory.trTnDest = motion();
  p.trajectory.destIsRelative = true;
  p.trajectory.timeVelSel = TimeVelSel::kTime;
  p.trajectory.timeVelVal = 0.4;
  p.trajectory.accTime = 0.1;
  p.fusion = FusionParams{true, true, false, false, false, false};
  p.force.massProp.mass = kLoadMassKg;
  p.force.massProp.com = loadComTn();
  p.force.deadZone << 1.0, 1.0, 1.0, 0.1, 0.1, 0.1;
  p.force.selVectFc = {true, true, true, false, false, false};
  p.force.forceSetpoints.setZero();
  p.force.forceGains << 2e-5, 2e-5, 2e-5, 0, 0, 0;
  p.force.maxForceVel << 0.01, 0.01, 0.01, 0, 0, 0;
  p.monitor.forceMonitor = true;
  p.monitor.forceThreshold = 20.0;
  p.monitor.posMonitor = true;
  p.monitor.posThreshold = 0.01;  // force control may move TN at most 10 mm off the trajectory
  p.monitor.select = select_bit::kEndForceErr;
  p.monitor.endForceErr = 1.0;
  p.monitor.testTime = 0.2;
  p.monitor.endTime = 1.0;
  return p;
}

}  // namespace gcmsc::board::move_task
