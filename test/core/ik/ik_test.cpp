// PUMA 560 inverse kinematics: round trips over all 8 branches, tracking (configuration and
// continuity), near-singular poses (limits and failures: ik_limits_test.cpp).
#include "core/arm/puma560_ik.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/arm/puma560_singularity.hpp"
#include "core/geometry/geometry.hpp"
#include "test/core/ik/ik_test_util.hpp"

namespace gcmsc::puma560 {
namespace {

using namespace ik_test;  // NOLINT(google-build-using-namespace): the tests' helpers

TEST(Puma560Ik, ConfigNamesAndKnownPoses) {
  EXPECT_STREQ(configName(0), "right-up-noflip");
  EXPECT_STREQ(configName(kLeftArm | kElbowDown | kWristFlip), "left-down-flip");
  EXPECT_STREQ(configName(kElbowDown), "right-down-noflip");
  EXPECT_STREQ(configName(8), "invalid");
  EXPECT_STREQ(toString(IkStatus::kOutOfReach), "out of reach");
  EXPECT_STREQ(toString(IkStatus::kJointLimit), "joint limit");
  EXPECT_STREQ(toString(IkStatus::kInvalidPose), "invalid pose");
  EXPECT_STREQ(toString(IkStatus::kOk), "ok");
  // Corke's qn is right-up-noflip (RVC Sec. 7.3: ikine6s(fkine(qn), 'ru') = qn); qz (arm
  // horizontal, forearm up) has the elbow below the shoulder-wrist line.
  Q qn;
  qn << 0, kPi / 4, kPi, 0, kPi / 4, 0;
  EXPECT_EQ(configOf(qn), 0);
  EXPECT_EQ(configOf(Q::Zero()), kElbowDown);
  Q qf = qn;
  qf(4) = -kPi / 4;
  EXPECT_EQ(configOf(qf), kWristFlip);
  // Upper arm pointing backwards (q2 = pi), forearm further back: the wrist centre is behind
  // the shoulder (u < 0), the left arm.
  Q ql;
  ql << 0, kPi, -kPi / 2 - 0.2, 0, 0.3, 0;
  EXPECT_EQ(configOf(ql) & kLeftArm, kLeftArm);
}

TEST(Puma560Ik, WrapToPi) {
  EXPECT_DOUBLE_EQ(wrapToPi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapToPi(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapToPi(3 * kPi), kPi);
  EXPECT_NEAR(wrapToPi(kPi + 0.1), -kPi + 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(wrapToPi(-0.0), 0.0);
  EXPECT_NEAR(wrapToPi(7.0), 7.0 - kTwoPi, 1e-15);
}

// 10,000 random joint vectors over the full circle (so every branch occurs): FK -> ikAll must
// contain q's own branch equal to q modulo 2 pi, and every valid solution reproduces the pose.
TEST(Puma560Ik, RoundTripAllBranches) {
  const auto arm = model();
  std::mt19937 g(1);
  std::array<int, 8> per_branch{};
  int near_singular = 0;
  constexpr int kSamples = 10000;
  for (int n = 0; n < kSamples; ++n) {
    const Q q = uniformQ(g, -kPi, kPi);
    const Transform t = forwardKinematics(arm, q);
    std::array<Q, 8> sols;
    std::array<bool, 8> valid;
    ASSERT_EQ(ikAll(t, sols, valid), 8) << "sample " << n;
    for (int k = 0; k < 8; ++k) {
      const Q& s = sols[static_cast<std::size_t>(k)];
      ASSERT_TRUE(s.allFinite());
      ASSERT_LT(residual(forwardKinematics(arm, s), t), 1e-9) << "sample " << n << " branch " << k;
      for (int i = 0; i < 6; ++i) {
        ASSERT_TRUE(s(i) > -kPi && s(i) <= kPi);
      }
    }
    const ArmConfig c = configOf(q);
    if (minSingularDistance(q) < 1e-4) {
      ++near_singular;  // branch labels ill-conditioned there; covered by the tests below
      continue;
    }
    ++per_branch[c];
    const Q& mine = sols[c];
    ASSERT_LT(angleDiff(mine, q), 1e-7) << "sample " << n << " config " << configName(c);
    // Every entry carries its own configuration.
    for (int k = 0; k < 8; ++k) {
      ASSERT_EQ(configOf(sols[static_cast<std::size_t>(k)]), k) << "sample " << n;
    }
  }
  EXPECT_LT(near_singular, 20);
  for (int k = 0; k < 8; ++k) {
    EXPECT_GT(per_branch[static_cast<std::size_t>(k)], kSamples / 16)
        << configName(static_cast<ArmConfig>(k));
  }
}

// Tracking: a seed near q (same configuration) gives back q itself, within the joint limits,
// including joints whose in-limit value lies outside (-pi, pi] (q2 up to 225 deg, q6 to 266 deg).
TEST(Puma560Ik, NearbySeedKeepsConfigurationAndContinuity) {
  const auto arm = model();
  std::mt19937 g(2);
  std::uniform_real_distribution<double> jitter(-2e-3, 2e-3);
  int checked = 0;
  for (int n = 0; n < 5000; ++n) {
    const Q q = inLimitsQ(g, arm);
    if (minSingularDistance(q) < 2e-2) continue;
    Q seed = q;
    for (int i = 0; i < 6; ++i) seed(i) += jitter(g);
    if (configOf(seed) != configOf(q) || !withinJointLimits(arm, seed)) continue;
    const Transform t = forwardKinematics(arm, q);
    Q out = Q::Constant(99.0);
    ASSERT_EQ(ik(arm, t, seed, out), IkStatus::kOk) << "sample " << n;
    ASSERT_LT((out - q).cwiseAbs().maxCoeff(), 1e-8) << "sample " << n;  // not just mod 2 pi
    ASSERT_EQ(configOf(out), configOf(seed));
    ASSERT_TRUE(withinJointLimits(arm, out));
    ++checked;
  }
  EXPECT_GT(checked, 4000);
}

// A seed in another configuration gives that configuration's solution (not the nearest one).
TEST(Puma560Ik, SeedSelectsBranch) {
  const auto arm = model();
  std::mt19937 g(3);
  int checked = 0;
  for (int n = 0; n < 2000; ++n) {
    const Q q = inLimitsQ(g, arm);
    if (minSingularDistance(q) < 1e-3) continue;
    const Transform t = forwardKinematics(arm, q);
    std::array<Q, 8> sols;
    std::array<bool, 8> valid;
    ASSERT_EQ(ikAll(t, sols, valid), 8);
    for (int k = 0; k < 8; ++k) {
      const Q& s = sols[static_cast<std::size_t>(k)];
      Q out = Q::Constant(99.0);
      const IkStatus st = ik(arm, t, s, out);
      // The branch exists; it is either within the limits (some 2 pi representative) or not.
      bool representable = true;
      for (int i = 0; i < 6; ++i) {
        const auto& l = arm.dh[static_cast<std::size_t>(i)];
        const double lo = std::ceil((l.q_min - s(i)) / kTwoPi),
                     hi = std::floor((l.q_max - s(i)) / kTwoPi);
        representable = representable && lo <= hi;
      }
      if (representable) {
        ASSERT_EQ(st, IkStatus::kOk) << "sample " << n << " branch " << k;
        ASSERT_EQ(configOf(out), k);
        ASSERT_LT(angleDiff(out, s), 1e-9);
        ASSERT_TRUE(withinJointLimits(arm, out));
        ++checked;
      } else {
        ASSERT_EQ(st, IkStatus::kJointLimit) << "sample " << n << " branch " << k;
        ASSERT_EQ(out(0), 99.0);  // untouched
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

void expectSolvesNearSingular(const ArmModel<6>& arm, const Q& q, const char* what) {
  const Transform t = forwardKinematics(arm, q);
  std::array<Q, 8> sols;
  std::array<bool, 8> valid;
  const int nvalid = ikAll(t, sols, valid);
  EXPECT_GE(nvalid, 4) << what;
  for (int k = 0; k < 8; ++k) {
    if (!valid[static_cast<std::size_t>(k)]) continue;
    const Q& s = sols[static_cast<std::size_t>(k)];
    ASSERT_TRUE(s.allFinite()) << what << " branch " << k;
    EXPECT_LT(residual(forwardKinematics(arm, s), t), 1e-9) << what << " branch " << k;
  }
  Q out = Q::Constant(99.0);
  ASSERT_EQ(ik(arm, t, q, out), IkStatus::kOk) << what;
  ASSERT_TRUE(out.allFinite()) << what;
  EXPECT_LT(residual(forwardKinematics(arm, out), t), 1e-9) << what;
  EXPECT_TRUE(withinJointLimits(arm, out)) << what;
}

TEST(Puma560Ik, NearWristSingularity) {
  const auto arm = model();
  std::mt19937 g(4);
  const double offsets[] = {0.0, 1e-12, 1e-10, 1e-9, 3e-8, 1e-6, 1e-4, 1e-3};
  for (int n = 0; n < 200; ++n) {
    Q q = inLimitsQ(g, arm);
    for (const double e : offsets) {
      for (const double sgn : {1.0, -1.0}) {
        q(4) = sgn * e;
        expectSolvesNearSingular(arm, q, "wrist");
      }
    }
  }
}

TEST(Puma560Ik, ExactWristSingularityHoldsQ4) {
  const auto arm = model();
  Q q;
  q << 0.2, 0.4, -0.3, 1.0, 0.0, 0.5;
  const Transform t = forwardKinematics(arm, q);
  Q seed = q;
  seed(3) = 0.3;
  Q out;
  ASSERT_EQ(ik(arm, t, seed, out), IkStatus::kOk);
  EXPECT_EQ(out(3), 0.3);                    // q4 held at the seed's value
  EXPECT_NEAR(out(3) + out(5), 1.5, 1e-12);  // the combined rotation went into q6
  EXPECT_NEAR(out(4), 0.0, 1e-12);
  EXPECT_LT(residual(forwardKinematics(arm, out), t), 1e-12);
}

TEST(Puma560Ik, NearElbowStretched) {
  const auto arm = model();
  std::mt19937 g(5);
  const double phi = std::atan2(kD4, kA3);
  const double offsets[] = {0.0, 1e-12, 1e-9, 1e-6, 1e-3};
  for (int n = 0; n < 200; ++n) {
    Q q = inLimitsQ(g, arm);
    for (const double e : offsets) {
      for (const double sgn : {1.0, -1.0}) {
        q(2) = -phi + sgn * e;
        expectSolvesNearSingular(arm, q, "elbow");
      }
    }
  }
}

TEST(Puma560Ik, NearShoulderAxis) {
  const auto arm = model();
  std::mt19937 g(6);
  const double offsets[] = {0.0, 1e-12, 1e-9, 1e-6, 1e-3};
  int checked = 0;
  for (int n = 0; n < 400; ++n) {
    Q q = inLimitsQ(g, arm);
    const double lim =
        singularApproaches(q)[static_cast<std::size_t>(Singularity::kShoulder)].theta_limit;
    const auto& l = arm.dh[1];
    if (lim - 1e-3 < l.q_min || lim + 1e-3 > l.q_max) continue;
    for (const double e : offsets) {
      for (const double sgn : {1.0, -1.0}) {
        q(1) = lim + sgn * e;
        expectSolvesNearSingular(arm, q, "shoulder");
        // The wrist centre is on (or within 1e-3 rad of) the d3 cylinder.
        const Vec3 p = forwardKinematics(arm, q).translation();
        EXPECT_NEAR(std::hypot(p.x(), p.y()), kD3, 1e-3 * (kA2 + kD4) + 1e-12);
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace gcmsc::puma560
