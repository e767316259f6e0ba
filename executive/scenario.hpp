// The firmware's primitive scenario, shared by the firmware and the host program that records
// the host's outputs (gen/gen_expected.cpp): every motion source on (trajectory, force, dither,
// teleoperation with force reflection, joint sensor, springs) and every monitor enabled, at the
// product's 1 ms Cartesian period, with scripted sensor inputs (a rising contact force, a
// drifting hand controller) and a perfect servo (measured joints = last setpoint). It is the
// worst path of one Cartesian cycle, not the paper's door task: that needs host_sim's recorded
// door-task inputs, which the firmware can take in the same form when they exist.
#pragma once

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc::board::scenario {

/// The scenario's name in the WCET report (tools/wcet: "worst_path") and the benchmark's label
/// (test/bench/gcmsc_bench.cpp BM_GcmscStep_AllSources).
inline constexpr const char* kName = "executive/scenario.hpp all-sources";
inline constexpr int kSteps = 200;
/// Largest allowed |firmware - host| of a joint setpoint [rad] over the whole run (libm ULPs
/// accumulate through the closed loop).
inline constexpr double kQTolerance = 1e-9;

/// The start posture: the PUMA's home posture.
inline JointVec<6> startQ() {
  return puma560::homeQ();
}

inline GcmscParams params() {
  GcmscParams p;
  p.system.cartesianPeriod = 0.001;
  p.system.trSensor = trans(0, 0, 0.05);
  p.trajectory.trNom = trans(0, 0, 0.1);
  p.trajectory.trTnDest = trans(0.01, 0.0, 0.02) * rotZ(0.1);
  p.trajectory.timeVelVal = 0.05;
  p.trajectory.accTime = 0.01;
  p.fusion = FusionParams{true, true, true, true, true, true};
  p.force.massProp.mass = 4.87;
  p.force.massProp.com = Vec3(-0.0903, -0.0045, 0.3366);
  p.force.trForce = trans(0, 0, 0.4);
  p.force.deadZone = Vec6::Constant(0.1);
  p.force.selVectFc = {true, true, true, true, true, true};
  p.force.forceSetpoints << 0, 0, 15, 0, 0, 0;
  p.force.forceGains << 2e-5, 2e-5, 2e-5, 1.7e-4, 1.7e-4, 1.7e-4;
  p.force.maxForceVel << 0.03, 0.03, 0.03, 0.087, 0.087, 0.087;
  p.dither.ditherMag << 0.001, 0, 0, 0, 0, 0.01;
  p.dither.ditherPeriod = Vec6::Constant(0.5);
  p.teleop.teleMode = TeleMode::kCamera;
  p.teleop.trCamera = rotZ(0.5);
  p.teleop.selVectTp = {true, true, false, false, false, true};
  p.teleop.maxTelVel = Vec6::Constant(0.1);
  p.teleop.forceReflection = true;
  p.teleop.reflectGains = Vec6::Constant(0.1);
  p.teleop.maxReflectTorque = Vec6::Constant(1.0);
  p.jointSensor.jointSensorGain = Vec6::Constant(1e-6);
  p.jointSensor.jointSensorZone = Vec6::Constant(0.2);
  p.jointSensor.maxJointSensorVel = Vec6::Constant(0.5);
  p.springs.selVectSp = {true, true, true, true, true, true};
  p.springs.springGains = Vec4(0.007, 0.007, 0.007, 0.015);
  p.springs.maxSpringVel = Vec4(0.01, 0.01, 0.01, 0.05);
  p.monitor.posMonitor = p.monitor.orientMonitor = p.monitor.forceMonitor = true;
  p.monitor.torqueMonitor = p.monitor.jSafetyMonitor = true;
  p.monitor.jSafetyLimit = Vec6::Constant(0.01);
  p.monitor.select = 0xff;
  p.monitor.endTime = 1.0;
  p.monitor.testTime = 0.4;
  return p;
}

/// The scripted sensor inputs of step k (q is filled in by the loop).
inline void inputs(int k, GcmscInputs& in) {
  in.wrench_valid = true;
  in.hand_valid = true;
  in.wrench.setZero();
  in.wrench(2) = 3.0 + 0.01 * k;
  in.hand = handControllerHome();
  in.hand(1) += 1e-4 * (k + 1);
}

}  // namespace gcmsc::board::scenario
