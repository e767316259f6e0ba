// The door task's parameter set for the firmware's recorded-input self-test (the door stage),
// written out in SI from tasks/paper/door_open_auto.toml (the firmware has no TOML parser), at the
// product's 1 ms Cartesian period. trSensor comes from host_sim's plant, as gcmsc-sim's runner
// sets it; the recorder (gen/record_door.cpp) replays the recorded inputs through the host's core
// with this set and fails the build unless it reproduces host_sim's outputs exactly, so a wrong
// value here cannot pass silently.
#pragma once

#include "core/gcmsc/gcmsc.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc::board::door_task {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;
/// Recorded Cartesian cycles (the start of the opening: acceleration, contact forces building).
inline constexpr int kCycles = 300;
/// Largest allowed |firmware - host| of a joint setpoint [rad] and of a servo torque [N m].
inline constexpr double kQTolerance = 1e-9;
inline constexpr double kTauTolerance = 1e-6;

inline Transform rpy(double x, double y, double z) {
  Transform t = Transform::Identity();
  t.linear() =
      (Eigen::AngleAxisd(z * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(y * kDeg, Vec3::UnitY()) *
       Eigen::AngleAxisd(x * kDeg, Vec3::UnitX()))
          .toRotationMatrix();
  return t;
}

inline GcmscParams params(const Transform& tr_sensor) {
  GcmscParams p;
  p.system.cartesianPeriod = 0.001;
  p.system.trSensor = tr_sensor;
  p.fusion = FusionParams{true, true, false, false, false, true};
  p.trajectory.trNom = trans(0.0, -0.5, 0.2) * rpy(0, 90, 0);
  p.trajectory.trTnDest = rpy(0, 0, 30);
  p.trajectory.destIsRelative = true;
  p.trajectory.timeVelSel = TimeVelSel::kTime;
  p.trajectory.timeVelVal = 10.0;
  p.trajectory.accTime = 1.0;
  p.force.trForce = trans(0.0, 0.5, 0.0) * rpy(0, -90, 0);
  p.force.trSense =
      p.force.trForce;  // the task file gives no trSense: host_sim/taskfile uses trForce
  p.force.selVectFc = {true, true, true, true, true, true};
  p.force.forceSetpoints.setZero();
  const double rot_gain = 0.00002 * kDeg / 0.001;  // deg/(N mm) -> rad/(N m)
  p.force.forceGains << 0.015e-3, 0.015e-3, 0.015e-3, rot_gain, rot_gain, rot_gain;
  p.force.maxForceVel << 0.02, 0.02, 0.02, 5 * kDeg, 5 * kDeg, 5 * kDeg;
  p.springs.selVectSp = {true, true, true, true, true, true};
  p.springs.springGains = Vec4(0.007, 0.007, 0.007, 0.015);
  p.springs.maxSpringVel = Vec4(0.01, 0.01, 0.01, 5 * kDeg);
  p.monitor.posMonitor = true;
  p.monitor.posThreshold = 0.15;
  p.monitor.orientMonitor = true;
  p.monitor.orientThreshold = 30 * kDeg;
  p.monitor.forceMonitor = true;
  p.monitor.forceThreshold = 60.0;
  p.monitor.torqueMonitor = true;
  p.monitor.torqueThreshold = 10.0;
  p.monitor.select = select_bit::kEndAngErr;
  p.monitor.endAngErr = 0.1 * kDeg;
  p.monitor.testTime = 1.0;
  p.monitor.endTime = 20.0;
  return p;
}

}  // namespace gcmsc::board::door_task
