// The PUMA 560 as used by the paper (Sec. VII), standard DH as in Corke's model.
//
// Sources (cited beside each number below):
//  [RTB]  P. Corke, Robotics Toolbox for MATLAB, mdl_puma560.m ("params of 8/95").
//  [CA94] P. Corke and B. Armstrong-Helouvry, "A search for consensus among model parameters
//         reported for the PUMA 560 robot", Proc. IEEE ICRA 1994, pp. 1608-1613 (the source
//         RTB's inertial, motor and friction numbers are taken from).
//  [AKB86] B. Armstrong, O. Khatib, J. Burdick, "The explicit dynamic model and inertial
//         parameters of the PUMA 560 arm", Proc. IEEE ICRA 1986.
// TN = T6 is DH frame 6 (the wrist centre, since d6 = 0); a tool is a separate tool transform.
#pragma once

#include "core/arm/arm_model.hpp"

namespace gcmsc::puma560 {

inline constexpr int kJoints = 6;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// DH geometry [RTB] (d3 = 150.05 mm per RTB's 2/8/95 note, "closer to data from Lee, AKB86 and
// Tarn"). Joint limits [RTB] qlim, in degrees.
inline constexpr double kA2 = 0.4318;   // [m] [RTB]
inline constexpr double kA3 = 0.0203;   // [m] [RTB]
inline constexpr double kD3 = 0.15005;  // [m] [RTB]
inline constexpr double kD4 = 0.4318;   // [m] [RTB]

ArmModel<kJoints> model();

/// The home posture [rad]: q2 = 45 deg, q3 = -180 deg, q5 = 45 deg, away from the wrist and
/// elbow singularities. The start of the firmware's scenario, the card's built-in move and the
/// uplink's kinematic plant.
inline JointVec<kJoints> homeQ() {
  JointVec<kJoints> q;
  q << 0.0, 0.7853981633974483, -3.141592653589793, 0.0, 0.7853981633974483, 0.0;
  return q;
}

/// Gravity [m/s^2] along -z of the base frame (arm_model.hpp).
using gcmsc::kGravity;

}  // namespace gcmsc::puma560
