// The arm the WCET programs measure (gcmsc-wcet-a64, gcmsc-wcet-host): a parameter set on the
// perfect plant, stepped by the card's own servo and Cartesian bodies (executive/arm_tasks.hpp)
// in the card's frame plan (executive/frame_plan.hpp kPlain), and restarted from its start
// posture whenever it ends so that every frame runs the Cartesian task. Core and executive only
// (both ISAs).
#pragma once

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/force_control.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/geometry/geometry.hpp"
#include "core/servo/joint_servo.hpp"
#include "executive/safety_latch.hpp"
#include "executive/scenario.hpp"
#include "tools/wcet/start_postures.hpp"

namespace gcmsc::wcet {

struct PlantRun {
  ArmModel<6> model = puma560::model();
  JointServo<6> servo{model, servoGainsForBandwidth(model, board::scenario::startQ(), 10.0, 1.0),
                      0.001};
  Gcmsc prim{model};
  board::SafetyLatch arm;
  GcmscParams params;
  JointVec<6> q0 = JointVec<6>::Zero();  ///< the parameter set's start posture [rad]
  JointVec<6> q = JointVec<6>::Zero();
  JointVec<6> tau = JointVec<6>::Zero();
  int step = 0;
  int restarts = 0;
  int start_failures = 0;
};

/// Starts the parameter set from the first start posture start() accepts (posture 0 is q0).
inline void restart(PlantRun& r) {
  r.step = 0;
  for (int k = 0; k < kPostures; ++k) {
    r.q = posture(k, r.q0);
    r.servo.reset(r.q);
    if (r.prim.start(r.params, r.q).ok()) return;
  }
  ++r.start_failures;
}

/// Restarts an ended primitive (counted in restarts); false if no start posture is accepted.
inline bool keepRunning(PlantRun& r) {
  if (r.prim.running()) return true;
  restart(r);
  ++r.restarts;
  return r.prim.running();
}

/// What the F/T sensor reads when force control holds its setpoint: the payload's weight
/// (massProp, core's gravityWrenchTn) at the sensor, plus the force setpoint (approximately:
/// the axes of SENSE ~ SENSOR) [N, N m].
inline Vec6 weightWrench(const PlantRun& r) {
  const GcmscParams& pp = r.params;
  const Transform tn = pp.system.trBase * forwardKinematics(r.model, r.q) * pp.system.trTool;
  return wrenchToFrame(pp.system.trSensor, gravityWrenchTn(pp.force.massProp, tn.linear())) +
         pp.force.forceSetpoints;
}

/// The worst path near the singularity: the all-sources scenario started with the wrist 0.03 rad
/// from its singularity (the joint-safety monitor fires at 0.01 rad) and the position monitor
/// 1 mm above the motion, so the monitors are evaluated close to firing and the singularity
/// distances computed on every cycle.
inline constexpr const char* kSingularSource =
    "executive/scenario.hpp all-sources, wrist 0.03 rad from its singularity, position monitor "
    "1 mm above the motion";
inline void singularWorstPath(GcmscParams& p, JointVec<6>& q) {
  p = board::scenario::params();
  p.monitor.posThreshold = 0.0235;  // the all-sources motion reaches ~22.5 mm
  q = board::scenario::startQ();
  q(4) = 0.03;  // wrist 0.03 rad from q5 = 0 (joint-safety limit 0.01 rad)
}

}  // namespace gcmsc::wcet
