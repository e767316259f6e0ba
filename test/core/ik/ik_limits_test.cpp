// PUMA 560 inverse kinematics at its limits: unreachable poses, the reach boundary, joint limits,
// invalid input, joint-6 wrap, poses exactly on the limits, the arm's own geometry, and no heap on
// the tracking path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test/core/ik/ik_test_util.hpp"

namespace gcmsc::puma560 {
namespace {

using namespace ik_test;  // NOLINT(google-build-using-namespace): the tests' helpers
/// A pose with wrist centre p (and some fixed orientation).
Transform poseAt(const Vec3& p) {
  Transform t = Transform(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  t.translation() = p;
  return t;
}

void expectOutOfReach(const Vec3& p, const char* what) {
  const auto arm = model();
  std::array<Q, 8> sols;
  std::array<bool, 8> valid;
  EXPECT_EQ(ikAll(poseAt(p), sols, valid), 0) << what;
  for (const bool v : valid) EXPECT_FALSE(v) << what;
  Q out = Q::Constant(99.0);
  for (int c = 0; c < 8; ++c) {
    Q seed;
    seed << 0.1, (c & 1) ? kPi : 0.5, (c & 2) ? 0.5 : -0.5, 0, (c & 4) ? -0.5 : 0.5, 0;
    EXPECT_EQ(ik(arm, poseAt(p), seed, out), IkStatus::kOutOfReach) << what;
  }
  EXPECT_EQ(out(0), 99.0);
}

TEST(Puma560Ik, UnreachablePoses) {
  const double l3 = std::hypot(kA3, kD4);
  const double reach = kA2 + l3;
  // Beyond full stretch: wrist centre at arm-plane distance reach + e (u > 0, pz = 0).
  for (const double e : {1e-9, 1e-6, 1e-3, 1.0}) {
    expectOutOfReach(Vec3(reach + e, -kD3, 0.0), "beyond reach");
    expectOutOfReach(rotZ(1.0) * Vec3(0.1, -kD3, reach + e), "beyond reach, up");
  }
  // Inside the hole of the folded elbow: arm-plane distance below L3 - a2 = 0.48 mm.
  const double hole = l3 - kA2;
  ASSERT_GT(hole, 4e-4);
  expectOutOfReach(Vec3(0.5 * hole, -kD3, 0.5 * hole), "inner hole");
  expectOutOfReach(Vec3(0.0, -kD3, 0.0), "shoulder point");
  // Inside the d3 cylinder about the joint-1 axis.
  expectOutOfReach(Vec3(0.0, 0.0, 0.3), "on joint-1 axis");
  expectOutOfReach(Vec3(0.1, 0.05, -0.4), "inside d3 cylinder");
  expectOutOfReach(Vec3(kD3 - 1e-6, 0.0, 0.3), "just inside d3 cylinder");
}

TEST(Puma560Ik, BoundaryWithinToleranceIsClamped) {
  const auto arm = model();
  const double reach = kA2 + std::hypot(kA3, kD4);
  // Just beyond full stretch but within kReachTol: solved, residual at most the excess.
  const Transform t = poseAt(Vec3(reach + 0.5 * kReachTol, -kD3, 0.0));
  Q seed;
  seed << 0.0, 0.0, -1.5, 0.0, 0.5, 0.0;
  Q out;
  ASSERT_EQ(ik(arm, t, seed, out), IkStatus::kOk);
  EXPECT_TRUE(out.allFinite());
  EXPECT_LT(residual(forwardKinematics(arm, out), t), kReachTol);
  // On the d3 cylinder within tolerance (px^2 + py^2 slightly below d3^2).
  const Transform tc = poseAt(Vec3(kD3 - 0.5 * kReachTol, 0.0, 0.4));
  ASSERT_EQ(ik(arm, tc, seed, out), IkStatus::kOk);
  EXPECT_TRUE(out.allFinite());
  EXPECT_LT(residual(forwardKinematics(arm, out), tc), kReachTol);
}

// Reachable only with joint 1 beyond its limit: the right arm needs q1 = 170 deg.
TEST(Puma560Ik, JointLimitOnly) {
  const auto arm = model();
  Q q;
  q << 170.0 * kDeg, 0.6, -0.4, 0.2, 0.5, 0.3;
  ASSERT_FALSE(withinJointLimits(arm, q));
  const Transform t = forwardKinematics(arm, q);
  Q seed = q;
  seed(0) = 159.0 * kDeg;
  Q out = Q::Constant(99.0);
  EXPECT_EQ(ik(arm, t, seed, out), IkStatus::kJointLimit);
  EXPECT_EQ(out, Q::Constant(99.0));
  // Same pose with q5 = 110 deg: every branch is outside some limit.
  q(0) = 0.3;
  q(4) = 110.0 * kDeg;
  q(3) = 0.0;
  const Transform t5 = forwardKinematics(arm, q);
  std::array<Q, 8> sols;
  std::array<bool, 8> valid;
  ASSERT_EQ(ikAll(t5, sols, valid), 8);
  int limited = 0;
  for (int k = 0; k < 8; ++k) {
    const IkStatus st = ik(arm, t5, sols[static_cast<std::size_t>(k)], out);
    if (st == IkStatus::kJointLimit)
      ++limited;
    else
      EXPECT_TRUE(withinJointLimits(arm, out));
  }
  EXPECT_GE(limited, 2);  // at least q's own branch and its flip twin (q5 = +-110 deg)
  Q seed5 = q;
  seed5(4) = 99.0 * kDeg;
  EXPECT_EQ(ik(arm, t5, seed5, out), IkStatus::kJointLimit);
}

// A random search for poses where every branch violates a limit: ik must say kJointLimit for
// every configuration, never kOk with an out-of-limit answer.
TEST(Puma560Ik, PosesReachableOnlyOutsideLimits) {
  const auto arm = model();
  std::mt19937 g(7);
  int found = 0;
  for (int n = 0; n < 4000 && found < 20; ++n) {
    const Q q = uniformQ(g, -kPi, kPi);
    const Transform t = forwardKinematics(arm, q);
    std::array<Q, 8> sols;
    std::array<bool, 8> valid;
    if (ikAll(t, sols, valid) != 8) continue;
    int ok = 0;
    for (int k = 0; k < 8; ++k) {
      Q out;
      const IkStatus st = ik(arm, t, sols[static_cast<std::size_t>(k)], out);
      ASSERT_TRUE(st == IkStatus::kOk || st == IkStatus::kJointLimit);
      if (st == IkStatus::kOk) {
        ++ok;
        ASSERT_TRUE(withinJointLimits(arm, out));
      }
    }
    if (ok == 0) ++found;
  }
  EXPECT_EQ(found, 20);
}

TEST(Puma560Ik, InvalidPose) {
  const auto arm = model();
  const Q seed = Q::Constant(0.1);
  Q good_q;
  good_q << 0.1, 0.5, -0.5, 0.2, 0.4, 0.3;
  const Transform good = forwardKinematics(arm, good_q);
  Q out;
  ASSERT_EQ(ik(arm, good, seed, out), IkStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::array<Transform, 7> bad;
  bad.fill(good);
  bad[0].matrix()(0, 0) = nan;
  bad[1].matrix()(2, 3) = inf;
  bad[2].matrix()(1, 3) = nan;
  bad[3].matrix().topLeftCorner<3, 3>() *= 1.01;  // scaled
  bad[4].matrix().col(0) *= -1.0;                 // reflection, det -1
  bad[4].matrix()(3, 0) = 0.0;
  bad[5].matrix()(0, 1) += 1e-6;  // skewed
  bad[6].matrix()(3, 2) = 0.5;    // not a homogeneous transform
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Q o = Q::Constant(99.0);
    EXPECT_EQ(ik(arm, bad[i], seed, o), IkStatus::kInvalidPose) << i;
    EXPECT_EQ(o, Q::Constant(99.0)) << i;
    std::array<Q, 8> sols;
    std::array<bool, 8> valid;
    EXPECT_EQ(ikAll(bad[i], sols, valid), 0) << i;
  }
  Q bad_seed = seed;
  bad_seed(3) = nan;
  Q o = Q::Constant(99.0);
  EXPECT_EQ(ik(arm, good, bad_seed, o), IkStatus::kInvalidPose);
  EXPECT_EQ(o, Q::Constant(99.0));
  // Within kPoseTol is accepted.
  Transform slightly = good;
  slightly.matrix()(0, 1) += 0.1 * kPoseTol;
  EXPECT_EQ(ik(arm, slightly, seed, o), IkStatus::kOk);
}

// Rotating the tool 3 turns about its own axis (z6) in 1 deg steps: q1..q5 stay put; q6 follows
// the rotation continuously (also across +-pi, where a wrapped answer would jump) and stays
// within its +-266 deg range: where the continuous value would leave it, ik returns the value
// one turn back (the only discontinuity, exactly 2 pi).
TEST(Puma560Ik, Joint6WrapContinuity) {
  const auto arm = model();
  for (const double dir : {1.0, -1.0}) {
    Q q;
    q << 0.3, 0.5, -0.4, 0.2, 0.6, -dir * 265.5 * kDeg;
    const Transform t0 = forwardKinematics(arm, q);
    const double step = dir * kDeg;
    const int steps = 3 * 360;
    int unwinds = 0, crossed_pi = 0;
    double expected_unwinds = 0;
    double unwrapped = q(5);
    for (int k = 1; k <= steps; ++k) {
      const Transform t = t0 * Transform(Eigen::AngleAxisd(k * step, Vec3::UnitZ()));
      Q out;
      ASSERT_EQ(ik(arm, t, q, out), IkStatus::kOk) << "step " << k;
      ASSERT_LT((out.head<5>() - q.head<5>()).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
      ASSERT_TRUE(withinJointLimits(arm, out)) << "step " << k;
      const double dq6 = out(5) - q(5);
      unwrapped += step;
      if (std::abs(unwrapped) > 266.0 * kDeg) {
        unwrapped -= dir * kTwoPi;
        ++expected_unwinds;
      }
      if (std::abs(dq6 - step) < 1e-9) {
        if (std::abs(out(5)) > kPi && std::abs(q(5)) <= kPi) ++crossed_pi;
      } else {
        ASSERT_NEAR(dq6, step - dir * kTwoPi, 1e-9) << "step " << k;
        ASSERT_GT(std::abs(q(5) + step), 266.0 * kDeg) << "unwound although within range";
        ++unwinds;
      }
      ASSERT_NEAR(out(5), unwrapped, 1e-9);
      q = out;
    }
    EXPECT_EQ(unwinds, expected_unwinds);
    EXPECT_GE(unwinds, 1);
    EXPECT_GE(crossed_pi, 1);
  }
}

// A joint exactly on its limit (as FK of the limit gives it back) is accepted and kept there.
TEST(Puma560Ik, ExactlyOnLimits) {
  const auto arm = model();
  for (int i = 0; i < 6; ++i) {
    for (const bool upper : {false, true}) {
      Q q;
      q << 0.3, 0.5, -0.4, 0.2, 0.6, 0.1;
      const auto& l = arm.dh[static_cast<std::size_t>(i)];
      q(i) = upper ? l.q_max : l.q_min;
      if (minSingularDistance(q) < 1e-3) continue;
      Q out;
      ASSERT_EQ(ik(arm, forwardKinematics(arm, q), q, out), IkStatus::kOk) << i << " " << upper;
      EXPECT_NEAR(out(i), q(i), 1e-9);
      EXPECT_TRUE(withinJointLimits(arm, out));
    }
  }
}

// The IK honours a model's joint offsets and calibrated lengths (read from the ArmModel).
TEST(Puma560Ik, UsesArmGeometryAndOffsets) {
  auto arm = model();
  arm.dh[1].a = 0.44;
  arm.dh[2].d = 0.16;
  arm.dh[1].offset = 0.1;
  std::mt19937 g(8);
  for (int n = 0; n < 200; ++n) {
    const Q q = inLimitsQ(g, arm);
    Q th = q;
    th(1) += 0.1;
    if (minSingularDistance(th) < 1e-2) continue;
    const Transform t = forwardKinematics(arm, q);
    Q out;
    ASSERT_EQ(ik(arm, t, q, out), IkStatus::kOk);
    EXPECT_LT(residual(forwardKinematics(arm, out), t), 1e-9);
  }
}

TEST(Puma560Ik, NoHeapOnTheTrackingPath) {
  const auto arm = model();
  Q q;
  q << 0.1, 0.5, -0.5, 0.2, 0.4, 0.3;
  const Transform t = forwardKinematics(arm, q);
  Eigen::internal::set_is_malloc_allowed(false);
  Q out;
  const IkStatus st = ik(arm, t, q, out);
  std::array<Q, 8> sols;
  std::array<bool, 8> valid;
  const int n = ikAll(t, sols, valid);
  const auto s = singularApproaches(q);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(st, IkStatus::kOk);
  EXPECT_EQ(n, 8);
  EXPECT_GT(s[0].distance, 0.0);
}

}  // namespace
}  // namespace gcmsc::puma560
