// Forward kinematics and the geometric Jacobian of a DH arm. Header-only templates; no heap.
#pragma once

#include <cmath>

#include "core/arm/arm_model.hpp"

namespace gcmsc {

/// Link transform ^{i-1}A_i for joint angle q [rad].
inline Transform dhTransform(const DhLink& l, double q) {
  const double th = q + l.offset;
  const double ct = std::cos(th), st = std::sin(th);
  const double ca = std::cos(l.alpha), sa = std::sin(l.alpha);
  Transform t;
  t.matrix() << ct, -st * ca, st * sa, l.a * ct,  //
      st, ct * ca, -ct * sa, l.a * st,            //
      0.0, sa, ca, l.d,                           //
      0.0, 0.0, 0.0, 1.0;
  return t;
}

/// ^0T_N: base to the last DH frame (TN; for the PUMA 560, T6 at the wrist centre).
template <int N>
Transform forwardKinematics(const ArmModel<N>& arm, const JointArg<N>& q) {
  Transform t = Transform::Identity();
  for (int i = 0; i < N; ++i) {
    t = t * dhTransform(arm.dh[static_cast<std::size_t>(i)], q(i));
  }
  return t;
}

/// All frames ^0T_i, i = 0..N (frames[0] is the identity).
template <int N>
void forwardKinematicsAll(const ArmModel<N>& arm, const JointArg<N>& q,
                          std::array<Transform, N + 1>& frames) {
  frames[0] = Transform::Identity();
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    frames[k + 1] = frames[k] * dhTransform(arm.dh[k], q(i));
  }
}

/// Geometric Jacobian in the base frame, rows (vx vy vz wx wy wz), for the point at
/// `tool_point` [m] given in the TN frame (zero: the TN origin). All joints revolute.
template <int N>
Jacobian<N> jacobian(const ArmModel<N>& arm, const JointArg<N>& q,
                     const Vec3& tool_point = Vec3::Zero()) {
  std::array<Transform, N + 1> f;
  forwardKinematicsAll(arm, q, f);
  const Vec3 pe = f[N] * tool_point;
  Jacobian<N> j;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3 z = f[k].linear().col(2);
    const Vec3 o = f[k].translation();
    j.template block<3, 1>(0, i) = z.cross(pe - o);
    j.template block<3, 1>(3, i) = z;
  }
  return j;
}

/// Geometric Jacobian at the origin of frames[N], from all frames ^0T_0..^0T_N.
template <int N>
Jacobian<N> jacobianAtLastFrame(const std::array<Transform, N + 1>& frames) {
  const Vec3 pe = frames[N].translation();
  Jacobian<N> j;
  for (int k = 0; k < N; ++k) {
    const auto u = static_cast<std::size_t>(k);
    const Vec3 z = frames[u].linear().col(2);
    j.template block<3, 1>(0, k) = z.cross(pe - frames[u].translation());
    j.template block<3, 1>(3, k) = z;
  }
  return j;
}

/// Joint-limit check: true when every q_i lies in [q_min, q_max].
template <int N>
bool withinJointLimits(const ArmModel<N>& arm, const JointArg<N>& q) {
  for (int i = 0; i < N; ++i) {
    const auto& l = arm.dh[static_cast<std::size_t>(i)];
    if (!(q(i) >= l.q_min && q(i) <= l.q_max)) {
      return false;
    }
  }
  return true;
}

}  // namespace gcmsc
