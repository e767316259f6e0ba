// The damped least-squares IK of a general arm (core/arm/dls_ik.hpp): on the PUMA 560 it finds
// the closed-form solution of the seed's branch; it reports the iteration bound and the joint
// limits; at a singular pose the damping keeps the step finite; on the 7-DOF iiwa it converges.
#include <gtest/gtest.h>

#include <random>

#include "core/arm/arm_interface.hpp"
#include "core/arm/dls_ik.hpp"
#include "core/arm/iiwa14.hpp"
#include "ik_test_util.hpp"

namespace gcmsc {
namespace {

using puma560::ik_test::angleDiff;
using puma560::ik_test::residual;
using puma560::ik_test::uniformQ;

// Random PUMA postures away from the singularities; the DLS from a seed 0.1 rad away reaches
// the closed-form solution of the seed's branch (the nearest one) to 1e-8 rad (the pose to
// 1e-10 m and rad; the joints within the Jacobian's condition number of that).
TEST(DlsIk, PumaMatchesClosedFormFromANearbySeed) {
  const ArmModel<6> arm = puma560::model();
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> off(-0.1, 0.1);
  int tested = 0;
  int max_iter = 0;
  for (int n = 0; n < 200 && tested < 50; ++n) {
    JointVec<6> q = uniformQ(rng, -1.5, 1.5);
    q(2) = -2.5 + q(2) * 0.5;  // elbow bent (away from the stretched-arm singularity)
    if (std::abs(std::sin(q(4))) < 0.3 || !withinJointLimits(arm, q)) continue;
    const auto sing = puma560::singularApproaches(q);
    if (sing[2].distance < 0.3) continue;  // shoulder
    // Outside the damping zone (sigma_min >= 2 epsilon): there the step is Gauss-Newton's.
    if (jacobian(arm, q).jacobiSvd().singularValues()(5) < 2.0 * DlsParams{}.epsilon) continue;
    const Transform t = forwardKinematics(arm, q);
    JointVec<6> seed = q;
    for (int i = 0; i < 6; ++i) seed(i) += off(rng);
    JointVec<6> q_cf;
    ASSERT_EQ(puma560::ik(arm, t, seed, q_cf), puma560::IkStatus::kOk);
    JointVec<6> q_dls;
    const DlsResult r = dlsIk(arm, t, seed, DlsParams{}, q_dls);
    ASSERT_EQ(r.status, DlsStatus::kConverged) << toString(r.status) << " n=" << n;
    EXPECT_LT(residual(forwardKinematics(arm, q_dls), t), 1e-9);
    EXPECT_LT(angleDiff(q_dls, q_cf), 1e-8);
    EXPECT_LE(r.pos_err, 1e-10);
    EXPECT_LE(r.rot_err, 1e-10);
    EXPECT_DOUBLE_EQ(r.lambda, 0.0);  // well-conditioned: no damping
    max_iter = std::max(max_iter, r.iterations);
    ++tested;
  }
  EXPECT_EQ(tested, 50);
  EXPECT_GE(max_iter, 2);  // it iterated
  EXPECT_LE(max_iter, 10);
}

TEST(DlsIk, ReportsTheIterationLimit) {
  const ArmModel<6> arm = puma560::model();
  const JointVec<6> q0 = puma560::homeQ();
  JointVec<6> q1 = q0;
  q1(0) += 0.8;
  q1(3) += 0.5;
  DlsParams p;
  p.maxIterations = 2;
  JointVec<6> out;
  const DlsResult r = dlsIk(arm, forwardKinematics(arm, q1), q0, p, out);
  EXPECT_EQ(r.status, DlsStatus::kIterationLimit);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_GT(r.pos_err + r.rot_err, 1e-6);
  EXPECT_TRUE(out.allFinite());
  // The same target with the default bound converges.
  const DlsResult r2 = dlsIk(arm, forwardKinematics(arm, q1), q0, DlsParams{}, out);
  EXPECT_EQ(r2.status, DlsStatus::kConverged);
}

TEST(DlsIk, ReportsAJointLimit) {
  ArmModel<6> arm = puma560::model();
  const JointVec<6> q0 = puma560::homeQ();
  JointVec<6> q1 = q0;
  q1(0) += 0.3;
  const Transform t = forwardKinematics(arm, q1);
  arm.dh[0].q_max = q0(0) + 0.1;  // the target needs joint 1 beyond its (narrowed) limit
  JointVec<6> out;
  const DlsResult r = dlsIk(arm, t, q0, DlsParams{}, out);
  EXPECT_EQ(r.status, DlsStatus::kJointLimit);
  EXPECT_DOUBLE_EQ(out(0), arm.dh[0].q_max);
  EXPECT_TRUE(withinJointLimits(arm, out));
}

TEST(DlsIk, RejectsNonFiniteInput) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> out = JointVec<6>::Constant(7.0);
  Transform t = forwardKinematics(arm, puma560::homeQ());
  t.matrix()(0, 3) = std::nan("");
  EXPECT_EQ(dlsIk(arm, t, puma560::homeQ(), DlsParams{}, out).status, DlsStatus::kInvalidInput);
  JointVec<6> seed = puma560::homeQ();
  seed(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(dlsIk(arm, forwardKinematics(arm, puma560::homeQ()), seed, DlsParams{}, out).status,
            DlsStatus::kInvalidInput);
  EXPECT_EQ(out, JointVec<6>::Constant(7.0));  // untouched
}

// The damping law: zero at and above epsilon, lambdaMax^2 at sigma = 0, continuous in between.
TEST(DlsIk, DampingLaw) {
  const DlsParams p;
  EXPECT_DOUBLE_EQ(dlsLambdaSquared(p.epsilon, p), 0.0);
  EXPECT_DOUBLE_EQ(dlsLambdaSquared(1.0, p), 0.0);
  EXPECT_DOUBLE_EQ(dlsLambdaSquared(0.0, p), p.lambdaMax * p.lambdaMax);
  EXPECT_NEAR(dlsLambdaSquared(0.5 * p.epsilon, p), 0.75 * p.lambdaMax * p.lambdaMax, 1e-18);
  EXPECT_NEAR(dlsLambdaSquared(p.epsilon * (1 - 1e-9), p), 0.0, 1e-11);
}

// Exactly at the wrist singularity (q5 = 0) a target that turns the wrist: the undamped step
// along the lost direction would be unbounded; the damped one is finite, the damping is at its
// largest, and every iterate stays finite and within the limits. Started just off the
// singularity the damped solver reaches a target that needs q5 = 0.05.
TEST(DlsIk, SingularPoseIsDampedAndFinite) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> q0 = puma560::homeQ();
  q0(4) = 0.0;  // wrist singular
  JointVec<6> q1 = q0;
  q1(4) = 0.05;
  const Transform t = forwardKinematics(arm, q1);
  DlsParams p;
  p.maxIterations = 1;
  JointVec<6> out;
  DlsResult r = dlsIk(arm, t, q0, p, out);
  EXPECT_EQ(r.status, DlsStatus::kIterationLimit);
  EXPECT_LT(r.sigma_min, 1e-12);
  EXPECT_NEAR(r.lambda, p.lambdaMax, 1e-9);
  EXPECT_TRUE(out.allFinite());
  EXPECT_LT((out - q0).cwiseAbs().maxCoeff(), p.maxStep + 1e-12);
  // Undamped (lambdaMax = 0), the lost direction gets no motion rather than a NaN.
  p.lambdaMax = 0.0;
  r = dlsIk(arm, t, q0, p, out);
  EXPECT_TRUE(out.allFinite());
  // Near the singularity: the first step is damped, the solve converges.
  JointVec<6> seed = q0;
  seed(4) = 1e-3;
  p = DlsParams{};
  p.maxIterations = 1;
  r = dlsIk(arm, t, seed, p, out);
  EXPECT_LT(r.sigma_min, p.epsilon);
  EXPECT_GT(r.lambda, 0.0);
  r = dlsIk(arm, t, seed, kDlsReach, out);
  EXPECT_EQ(r.status, DlsStatus::kConverged) << toString(r.status);
  EXPECT_TRUE(out.allFinite());
  EXPECT_LT(residual(forwardKinematics(arm, out), t), 1e-9);
  EXPECT_NEAR(out(4), 0.05, 1e-9);
}

// The iiwa (7 joints): random reachable poses from a seed 0.2 rad away converge; each step is
// the minimum-norm one, so the solution stays near the seed.
TEST(DlsIk, IiwaConvergesOnReachablePoses) {
  const ArmModel<7> arm = iiwa14::model();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2), off(-0.2, 0.2);
  int tested = 0;
  for (int n = 0; n < 100 && tested < 30; ++n) {
    JointVec<7> q;
    for (int i = 0; i < 7; ++i) q(i) = u(rng);
    if (std::abs(q(3)) < 0.3 || std::abs(q(5)) < 0.3 || std::abs(q(1)) < 0.3) continue;
    JointVec<7> seed = q;
    for (int i = 0; i < 7; ++i) seed(i) += off(rng);
    const Transform t = forwardKinematics(arm, q);
    JointVec<7> out;
    const DlsResult r = dlsIk(arm, t, seed, DlsParams{}, out);
    ASSERT_EQ(r.status, DlsStatus::kConverged) << toString(r.status);
    EXPECT_LT(residual(forwardKinematics(arm, out), t), 1e-9);
    EXPECT_TRUE(withinJointLimits(arm, out));
    EXPECT_LT((out - seed).norm(), 1.1 * (q - seed).norm());  // near the seed, no branch jump
    ++tested;
  }
  EXPECT_EQ(tested, 30);
}

}  // namespace
}  // namespace gcmsc
