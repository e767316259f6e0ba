// The iiwa 14 model's geometry by hand, its Jacobian by finite differences and the carried
// inertials' invariants (the KDL and URDF comparisons are in test/core/oracle/).
#include "core/arm/iiwa14.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "core/arm/kinematics.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {
namespace {

using Q = JointVec<iiwa14::kJoints>;

Q randomQ(std::mt19937& g, const ArmModel<7>& arm) {
  Q q;
  for (int i = 0; i < 7; ++i) {
    const auto& l = arm.dh[static_cast<std::size_t>(i)];
    q(i) = std::uniform_real_distribution<double>(l.q_min, l.q_max)(g);
  }
  return q;
}

// At q = 0 the arm stands straight up with the flange 1.306 m above the base and its axes
// aligned with the base's; at the home posture (q2 = 45 deg, q4 = -90 deg) the upper arm
// (0.42 m) leans 45 deg from the vertical towards +x and the forearm with the flange
// (0.4 + 0.126 m) points 135 deg from it, in the x-z plane.
TEST(Iiwa14Kinematics, ZeroAndHomePosesMatchHandGeometry) {
  const auto arm = iiwa14::model();
  const Transform t0 = forwardKinematics(arm, Q::Zero());
  EXPECT_LT((t0.translation() - Vec3(0.0, 0.0, 1.306)).norm(), 1e-12);
  EXPECT_LT((t0.linear() - Mat3::Identity()).norm(), 1e-12);
  const double s = std::sqrt(0.5);
  const Vec3 home(0.42 * s + 0.526 * s, 0.0, 0.36 + 0.42 * s - 0.526 * s);
  const Transform th = forwardKinematics(arm, iiwa14::homeQ());
  EXPECT_LT((th.translation() - home).norm(), 1e-12);
  EXPECT_TRUE(isRigidTransform(th.matrix(), 1e-12));
}

// Joint axes at q = 0 in the base frame (+z, +y, +z, -y, +z, +y, +z), the directions the
// URDF's joints turn.
TEST(Iiwa14Kinematics, JointAxesAtZeroFollowTheUrdf) {
  const auto arm = iiwa14::model();
  std::array<Transform, 8> f;
  forwardKinematicsAll(arm, Q::Zero(), f);
  const Vec3 axes[7] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitY(),
                        Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ()};
  for (int i = 0; i < 7; ++i) {
    EXPECT_LT((f[static_cast<std::size_t>(i)].linear().col(2) - axes[i]).norm(), 1e-12)
        << "joint " << i + 1;
  }
}

// The carried link 2 centre of mass at q = 0: the URDF link 2 frame sits at 0.36 m with
// axes (x, y, z) = (-x0, z0, y0), so its COM (0.0003, 0.059, 0.042) is at (-0.0003, 0.042,
// 0.419) in the base frame.
TEST(Iiwa14Dynamics, CarriedComMatchesHandPlacement) {
  const auto arm = iiwa14::model();
  std::array<Transform, 8> f;
  forwardKinematicsAll(arm, Q::Zero(), f);
  const auto& r = arm.dyn[1].r;
  EXPECT_LT((f[2] * Vec3(r[0], r[1], r[2]) - Vec3(-0.0003, 0.042, 0.419)).norm(), 1e-12);
}

// A rotation keeps an inertia tensor's eigenvalues: each carried tensor has the published
// principal moments, so it stays physical (positive, triangle inequality).
TEST(Iiwa14Dynamics, CarriedInertiasKeepThePublishedPrincipalMoments) {
  const auto arm = iiwa14::model();
  for (std::size_t k = 0; k < 7; ++k) {
    const auto& in = arm.dyn[k].inertia;  // Ixx Iyy Izz Ixy Iyz Ixz
    Mat3 m;
    m << in[0], in[3], in[5], in[3], in[1], in[4], in[5], in[4], in[2];
    Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(m).eigenvalues();
    Vec3 published(iiwa14::kUrdfInertials[k].diag[0], iiwa14::kUrdfInertials[k].diag[1],
                   iiwa14::kUrdfInertials[k].diag[2]);
    std::sort(published.data(), published.data() + 3);
    EXPECT_LT((ev - published).norm(), 1e-15) << "link " << k + 1;
    EXPECT_GE(ev(0) + ev(1), ev(2)) << "link " << k + 1;
    EXPECT_EQ(arm.dyn[k].mass, iiwa14::kUrdfInertials[k].mass);
  }
}

TEST(Iiwa14Kinematics, JacobianMatchesFiniteDifferences) {
  const auto arm = iiwa14::model();
  std::mt19937 g(14);
  const Vec3 tools[] = {Vec3::Zero(), Vec3(0.0, 0.0, 0.2), Vec3(0.05, -0.03, 0.15)};
  for (int k = 0; k < 100; ++k) {
    const Q q = randomQ(g, arm);
    for (const Vec3& tool : tools) {
      const Jacobian<7> j = jacobian(arm, q, tool);
      const double h = 1e-6;
      for (int i = 0; i < 7; ++i) {
        Q qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        const Transform tp = forwardKinematics(arm, qp), tm = forwardKinematics(arm, qm);
        const Vec3 dv = (tp * tool - tm * tool) / (2 * h);
        const Vec3 dw = rotationVector(tp.linear() * tm.linear().transpose()) / (2 * h);
        EXPECT_LT((dv - j.block<3, 1>(0, i)).norm(), 1e-8) << "joint " << i;
        EXPECT_LT((dw - j.block<3, 1>(3, i)).norm(), 1e-8) << "joint " << i;
      }
    }
  }
}

TEST(Iiwa14Kinematics, LimitsHoldTheHomePostureAndRejectBeyond) {
  const auto arm = iiwa14::model();
  Q q = iiwa14::homeQ();
  EXPECT_TRUE(withinJointLimits(arm, q));
  q(3) = -121.0 * iiwa14::kDeg;
  EXPECT_FALSE(withinJointLimits(arm, q));
  q(3) = -119.0 * iiwa14::kDeg;
  q(6) = 176.0 * iiwa14::kDeg;
  EXPECT_FALSE(withinJointLimits(arm, q));
  for (double rate : iiwa14::kMaxJointRate) {
    EXPECT_GT(rate, 1.0);  // [rad/s]: the slowest axis (A4) turns 75 deg/s
    EXPECT_LT(rate, 2.5);
  }
}

}  // namespace
}  // namespace gcmsc
