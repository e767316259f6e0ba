// A serial arm described by standard Denavit-Hartenberg parameters, templated on the number of
// joints N so that a 7-DOF arm can follow the 6-DOF PUMA 560. Kinematic and dynamic parameters
// live together so that core, the KDL oracle in the tests and host_sim's MuJoCo model are all
// built from one source of truth.
#pragma once

#include <array>
#include <type_traits>

#include "core/eigen.hpp"

namespace gcmsc {

/// One link in standard DH convention (Corke): A_i = Rz(θ_i + offset) Tz(d) Tx(a) Rx(alpha).
struct DhLink {
  double a;       ///< link length [m]
  double alpha;   ///< link twist [rad]
  double d;       ///< link offset [m]
  double offset;  ///< joint angle offset [rad]
  double q_min;   ///< lower joint limit [rad]
  double q_max;   ///< upper joint limit [rad]
};

/// Rigid-body and drive-train parameters of one link (the frame is the link's DH frame i).
struct LinkDynamics {
  double mass;              ///< [kg]
  std::array<double, 3> r;  ///< centre of mass in link frame [m]
  /// Inertia about the centre of mass in link frame [kg m^2]: Ixx, Iyy, Izz, Ixy, Iyz, Ixz.
  std::array<double, 6> inertia;
  double jm;            ///< motor armature inertia, motor side [kg m^2]
  double gear;          ///< gear ratio G (motor angle / joint angle, sign = direction)
  double viscous;       ///< viscous friction B, motor side [N m s / rad]
  double coulomb_pos;   ///< Coulomb friction for positive velocity, motor side [N m]
  double coulomb_neg;   ///< Coulomb friction for negative velocity, motor side [N m] (<= 0)
  double torque_limit;  ///< peak joint-side torque the drive can deliver [N m]
};

template <int N>
struct ArmModel {
  static constexpr int kJoints = N;
  std::array<DhLink, N> dh;
  std::array<LinkDynamics, N> dyn;
};

/// Gravity [m/s^2] along -z of WORLD (standard value, fixed: g = 9.81), for every arm.
inline constexpr double kGravity = 9.81;

template <int N>
using JointVec = VecN<N>;
/// Joint vector in a non-deduced context: N is taken from the ArmModel argument only, so that
/// Eigen expressions (Q::Zero(), a + b) can be passed directly.
template <int N>
using JointArg = typename std::common_type<JointVec<N>>::type;
template <int N>
using Jacobian = Eigen::Matrix<double, 6, N>;

}  // namespace gcmsc
