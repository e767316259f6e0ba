// MJCF of a DH arm generated from core's ArmModel: one source of truth for kinematics, inertia
// and drive train (core/arm/puma560.cpp, core/arm/iiwa14.cpp; instantiated for N = 6 and 7).
// The scene (task environment) adds its own bodies.
//
// Mapping (standard DH, A_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)):
//  - body "link<i>" sits at DH frame i-1 rotated by offset_i; its hinge "j<i>" turns about its
//    local z; DH frame i = body frame * P_i with P_i = Tz(d_i) Tx(a_i) Rx(alpha_i). Site "T<i>"
//    marks DH frame i; site "TN" is frame N (T6 for the PUMA 560, the flange for the iiwa).
//  - inertial: mass, COM P_i*r, inertia R_i I R_i^T (fullinertia) of core's LinkDynamics.
//  - drive train reflected to the joint: armature = G^2 Jm, damping = G^2 B,
//    frictionloss = |G| (Tc+ - Tc-)/2 (MuJoCo's dry friction is symmetric: the mean of the two
//    Coulomb levels; the asymmetry of [CA94] is dropped), actuator "m<i>" a motor with
//    ctrlrange = +-torque_limit (joint side).
//  - two corrections MuJoCo's compiler needs, both reported by inertiaAdjustments():
//    a zero mass (PUMA link 1) becomes kMinLinkMass on the joint axis, and principal inertias that
//    violate the triangle inequality A + B >= C (PUMA links 1 and 3 as published) have their two
//    smaller moments raised by half the deficit each. For link 1 this changes nothing physical
//    (it only turns about joint 1, whose moment is kept); for link 3 it adds 3.75e-3 kg m^2.
//    The iiwa 14's inertials need neither.
#pragma once

#include <string>
#include <vector>

#include "core/arm/arm_model.hpp"

namespace gcmsc::sim {

inline constexpr double kMinLinkMass = 1e-3;  // [kg]

/// The tool beyond the wrist flange: F/T sensor, grasp compliance, gripper and what it holds.
struct ToolSpec {
  bool present = true;
  double sensor_offset_m = 0.0;  ///< TN origin to the SENSOR frame, along TN z [m]
  double sensor_mass_kg = 0.3;   ///< tool side of the sensor (inside the measured subtree)
  /// Grasp compliance between the sensor and the gripper: three slides and three hinges about the
  /// SENSOR axes, each a spring-damper. Needed because a stiff position-servoed arm gripping a
  /// rigid object is a stiff environment: position-based force control with the paper's gains is
  /// stable only when (stiffness x gain per sample) < 2.
  double k_trans_n_m = 20000.0;                   ///< [N/m]
  double c_trans_ns_m = 300.0;                    ///< [N s/m]
  double k_rot_nm_rad = 300.0;                    ///< [N m/rad]
  double c_rot_nms_rad = 3.0;                     ///< [N m s/rad]
  double gripper_mass_kg = 1.2;                   ///< gripper body beyond the gauges
  Vec3 gripper_com_m = Vec3(0.0, 0.0, 0.10);      ///< in SENSOR frame [m]
  Vec3 gripper_inertia = Vec3(6e-3, 6e-3, 3e-3);  ///< principal, about its COM [kg m^2]
  /// Extra MJCF placed inside the gripper body (geoms, sites, child bodies), SENSOR frame.
  std::string payload_xml;
};

struct SceneSpec {
  double timestep_s = 0.001;
  std::string integrator = "Euler";
  ToolSpec tool;
  std::string worldbody_xml;  ///< extra bodies in the world
  std::string equality_xml;   ///< inside <equality>
  std::string sensor_xml;     ///< inside <sensor> (the wrist F/T sensor is always there)
  std::string extra_xml;      ///< top-level elements (defaults, contact excludes, ...)
};

/// MJCF text of the arm plus scene. Names: joints j1..jN, actuators m1..mN, bodies link1..linkN,
/// "ft_sensor", "gripper"; sites TN, SENSOR; sensors "ft_force", "ft_torque" (MuJoCo's sign:
/// force the sensor body exerts on the tool, in SENSOR axes).
template <int N>
std::string armMjcf(const ArmModel<N>& arm, const SceneSpec& scene);

/// Human-readable list of the inertia corrections armMjcf made (empty if none).
template <int N>
std::vector<std::string> inertiaAdjustments(const ArmModel<N>& arm);

}  // namespace gcmsc::sim
