// Test helpers shared by the arm tests of every model (test/core/arm, test/core/oracle,
// test/host_sim): random configurations inside the limits, the Jacobian against finite
// differences of the forward kinematics, and the iiwa's URDF link frame maps as transforms.
#pragma once

#include <gtest/gtest.h>

#include <random>

#include "core/arm/iiwa14.hpp"
#include "core/arm/kinematics.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc::testing_support {

/// Uniform random joint vector inside the arm's joint limits (each q_i in [q_min, q_max]).
template <int N>
JointVec<N> randomWithinLimits(std::mt19937& rng, const ArmModel<N>& arm) {
  JointVec<N> q;
  for (int i = 0; i < N; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    q(i) = std::uniform_real_distribution<double>(l.q_min, l.q_max)(rng);
  }
  return q;
}

/// Every column of jacobian(arm, q, tool) against central differences of the FK (step 1e-6
/// rad): the tool point's velocity and the frame's angular velocity, to 1e-8.
template <int N>
void expectJacobianMatchesFiniteDifferences(const ArmModel<N>& arm, const JointVec<N>& q,
                                            const Vec3& tool) {
  const Jacobian<N> j = jacobian(arm, q, tool);
  const double h = 1e-6;
  for (int i = 0; i < N; ++i) {
    JointVec<N> qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    const Transform tp = forwardKinematics(arm, qp), tm = forwardKinematics(arm, qm);
    const Vec3 dv = (tp * tool - tm * tool) / (2 * h);
    const Vec3 dw = rotationVector(tp.linear() * tm.linear().transpose()) / (2 * h);
    EXPECT_LT((dv - j.template block<3, 1>(0, i)).norm(), 1e-8) << "joint " << i;
    EXPECT_LT((dw - j.template block<3, 1>(3, i)).norm(), 1e-8) << "joint " << i;
  }
}

/// The pose of the iiwa's URDF link frame in its DH frame (iiwa14::urdfInDh()[i]) as a transform.
inline Transform urdfLinkInDh(std::size_t i) {
  const iiwa14::LinkFrameMap& m = iiwa14::urdfInDh()[i];
  Transform t = Transform::Identity();
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) {
      t.linear()(static_cast<int>(r), static_cast<int>(c)) = m.rot[r][c];
    }
  }
  t.translation() = Vec3(m.t[0], m.t[1], m.t[2]);
  return t;
}

}  // namespace gcmsc::testing_support
