// The bodies of the servo and Cartesian tasks of the arm on a perfect plant (measured joints =
// the last setpoint), shared by gcmsc-board's plain and uplink task sets and the WCET programs
// (tools/wcet), so that the harness times the card's own work. Each target wraps them in its
// task function with its own inputs and end handling.
#pragma once

#include "core/gcmsc/gcmsc.hpp"
#include "core/servo/joint_servo.hpp"
#include "executive/safety_latch.hpp"

namespace gcmsc::board {

/// One joint-servo cycle: a pending hold latches q as the setpoint first; the torques are
/// scaled by the safe stop's torque scale.
/// @param q measured joints [rad]; @param tau out: joint torques [N m]
void servoCycle(JointServo<6>& servo, SafetyLatch& safety, const JointVec<6>& q, JointVec<6>& tau);

/// One Cartesian cycle on the perfect plant: the primitive's step on `in` at the joints q, its
/// setpoint to the servo over the primitive's Cartesian period, and q follows the setpoint.
/// @param in the cycle's sensor inputs (in.q is set to q here)
GcmscResult perfectPlantCycle(Gcmsc& prim, JointServo<6>& servo, GcmscInputs& in, JointVec<6>& q);

}  // namespace gcmsc::board
