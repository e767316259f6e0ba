#include "core/arm/kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/arm/puma560.hpp"
#include "core/geometry/geometry.hpp"
#include "test/core/arm/arm_test_support.hpp"

namespace gcmsc {
namespace {

using Q = JointVec<6>;

TEST(Puma560Kinematics, ZeroPoseMatchesHandDerivation) {
  const auto arm = puma560::model();
  // At q = 0 (Corke's qz): alpha1 = pi/2 turns z1 (and so z2, along which d3 acts) onto -y0,
  // and alpha3 = -pi/2 turns z3 (along which d4 acts) onto +z0: the wrist centre is at
  // (a2 + a3, -d3, d4) = (0.4521, -0.15005, 0.4318), as RTB's p560.fkine(qz).
  const Transform t = forwardKinematics(arm, Q::Zero());
  EXPECT_NEAR(t.translation().x(), 0.4318 + 0.0203, 1e-12);
  EXPECT_NEAR(t.translation().y(), -0.15005, 1e-12);
  EXPECT_NEAR(t.translation().z(), 0.4318, 1e-12);
  EXPECT_TRUE(isRigidTransform(t.matrix(), 1e-12));
}

TEST(Puma560Kinematics, JacobianMatchesFiniteDifferences) {
  const auto arm = puma560::model();
  std::mt19937 g(11);
  const Vec3 tools[] = {Vec3::Zero(), Vec3(0.0, 0.0, 0.4), Vec3(-0.0903, -0.0045, 0.3366)};
  for (int k = 0; k < 200; ++k) {
    const Q q = testing_support::randomWithinLimits(g, arm);
    for (const Vec3& tool : tools) {
      testing_support::expectJacobianMatchesFiniteDifferences(arm, q, tool);
    }
  }
}

TEST(Puma560Kinematics, JointLimitCheck) {
  const auto arm = puma560::model();
  Q q = Q::Zero();
  EXPECT_TRUE(withinJointLimits(arm, q));
  q(1) = -50.0 * puma560::kDeg;
  EXPECT_FALSE(withinJointLimits(arm, q));
  q(1) = std::nan("");
  EXPECT_FALSE(withinJointLimits(arm, q));
}

}  // namespace
}  // namespace gcmsc
