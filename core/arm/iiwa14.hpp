// The KUKA LBR iiwa 14 R820, a 7-DOF arm with one redundant joint, in standard DH.
//
// Sources (cited beside each number below and in iiwa14.cpp):
//  [DRAKE] RobotLocomotion/drake, manipulation/models/iiwa_description/urdf/
//          iiwa14_no_collision.urdf, commit 966464ebfb524ca78d7b360bb7ef50cc3c47b818: joint
//          origins, joint ranges, link masses, centres of mass and inertias.
//  [MENAG] google-deepmind/mujoco_menagerie, kuka_iiwa_14/iiwa14.xml, commit
//          c71a0fa7ee4ebd1c7bc957418eb0f82c7bc1e035: the same bodies and inertials as [DRAKE]
//          (link 1's Ixx and Iyy are swapped there: 0.0333 / 0.033; [DRAKE]'s order is used),
//          the joint ranges and the "home" keyframe.
//  [SPEC]  KUKA Roboter GmbH, "LBR iiwa 7 R800, LBR iiwa 14 R820 Specification", Sec. 4.3.2
//          "Axis data, LBR iiwa 14 R820": joint ranges, maximum joint rates and torques. The
//          rates are as transcribed in RobotLocomotion/drake manipulation/kuka_iiwa/
//          iiwa_constants.cc, commit 15d7360d9ce6848955776e9b781bca964969035a, which cites this
//          section. The document itself was not read here; the torques are the per-axis values
//          quoted from it throughout the iiwa literature and repositories (320 320 176 176 110
//          40 40 N m), not checked against the PDF.
//
// Estimates, not measurements: KUKA publishes no inertial parameters. The masses, centres of
// mass and (diagonal) inertia tensors of [DRAKE] are CAD-derived estimates, rounded; [DRAKE]'s
// own comments give lower "kuka CAD" masses for links 2..7 (3.95 3.18 2.74 1.69 1.8 0.31 kg)
// beside the values its URDF uses (6.35 3.5 3.5 3.5 1.8 1.2 kg), so even the source is unsure
// of them. A controller that needs accurate dynamics identifies them on the real arm.
//
// Motor, gear and friction data (LinkDynamics jm, gear, viscous, coulomb_*) are NOT published by
// KUKA: the values in iiwa14.cpp are assumptions, chosen and documented there.
//
// Conversion to standard DH. [DRAKE] chains link frames with fixed joint origins (xyz, rpy)
// followed by a rotation about the child's z. At q = 0 the arm points straight up and the joint
// axes in the base frame are +z, +y, +z, -y, +z, +y, +z (the origins' rpy of pi/2 and pi turn
// them so), joints 1-2, 3-4 and 5-6-7 intersect, and the axis heights are 0.36, 0.78 and
// 1.18 m. DH frame i is placed on joint i+1's axis with z_i along it, pointing the way [DRAKE]'s
// joint i+1 turns positively; x_i is the common normal, chosen along +x0 at q = 0 so that every
// offset is zero and q_DH = q_URDF for every joint (no sign changes). The URDF link frame i sits
// at a constant pose in DH frame i (kUrdfInDh in iiwa14.cpp), through which the published
// inertials are carried into DH frames. test/core/oracle/iiwa14_urdf_test.cpp checks this
// against a KDL chain built directly from [DRAKE]'s joint origins.
//
// TN = DH frame 7 is the centre of the media flange's mounting face, 0.045 m beyond link 7's
// URDF origin ([DRAKE] "iiwa_link_ee_kuka"), with the URDF link 7 orientation.
#pragma once

#include <array>

#include "core/arm/arm_model.hpp"

namespace gcmsc::iiwa14 {

inline constexpr int kJoints = 7;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// DH link offsets [m], sums of [DRAKE] joint origins (all a_i are zero).
inline constexpr double kD1 = 0.1575 + 0.2025;  // base to joint 2 axis: J1 z + J2 z [DRAKE]
inline constexpr double kD3 = 0.2045 + 0.2155;  // joint 2 axis to joint 4 axis: J3 y + J4 z
inline constexpr double kD5 = 0.1845 + 0.2155;  // joint 4 axis to joint 6 axis: J5 y + J6 z
inline constexpr double kD7 = 0.081 + 0.045;    // joint 6 axis to the flange: J7 y + ee z

/// Maximum joint rates [rad/s] [SPEC] (85 85 100 75 130 135 135 deg/s).
inline constexpr std::array<double, kJoints> kMaxJointRate = {
    85.0 * kDeg, 85.0 * kDeg, 100.0 * kDeg, 75.0 * kDeg, 130.0 * kDeg, 135.0 * kDeg, 135.0 * kDeg};

/// Published inertial data of one link, in its URDF link frame ([DRAKE], as written there).
struct UrdfInertial {
  double mass;                 ///< [kg]
  std::array<double, 3> com;   ///< centre of mass in the URDF link frame [m]
  std::array<double, 3> diag;  ///< Ixx Iyy Izz about the COM, URDF link axes [kg m^2]
};

/// [DRAKE] iiwa_link_1..7 <inertial> (every product of inertia there is zero).
inline constexpr std::array<UrdfInertial, kJoints> kUrdfInertials = {{
    {5.76, {0.0, -0.03, 0.12}, {0.033, 0.0333, 0.0123}},
    {6.35, {0.0003, 0.059, 0.042}, {0.0305, 0.0304, 0.011}},
    {3.5, {0.0, 0.03, 0.13}, {0.025, 0.0238, 0.0076}},
    {3.5, {0.0, 0.067, 0.034}, {0.017, 0.0164, 0.006}},
    {3.5, {0.0001, 0.021, 0.076}, {0.01, 0.0087, 0.00449}},
    {1.8, {0.0, 0.0006, 0.0004}, {0.0049, 0.0047, 0.0036}},
    {1.2, {0.0, 0.0, 0.02}, {0.001, 0.001, 0.001}},
}};

/// Pose of URDF link frame i in DH frame i: p_dh = rot * p_urdf + t (rot's columns are the URDF
/// link axes in DH axes). Constant in q because both frames are fixed to link i.
struct LinkFrameMap {
  std::array<std::array<double, 3>, 3> rot;  ///< row-major
  std::array<double, 3> t;                   ///< [m]
};

/// The seven maps (derived in iiwa14.cpp; checked in test/core/oracle/iiwa14_urdf_test.cpp).
const std::array<LinkFrameMap, kJoints>& urdfInDh();

ArmModel<kJoints> model();

/// The home posture [rad]: [MENAG]'s keyframe "home", q2 = 45 deg and q4 = -90 deg (elbow bent,
/// flange in front of the base), away from the limits and from the straight-arm singularity.
inline JointVec<kJoints> homeQ() {
  JointVec<kJoints> q;
  q << 0.0, 45.0 * kDeg, 0.0, -90.0 * kDeg, 0.0, 0.0, 0.0;
  return q;
}

/// Gravity [m/s^2] along -z of the base frame (standard value, fixed: g = 9.81).
inline constexpr double kGravity = 9.81;

}  // namespace gcmsc::iiwa14
