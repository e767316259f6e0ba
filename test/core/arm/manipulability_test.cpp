// The manipulability measure and its gradient (core/arm/manipulability.hpp): dJ/dq and dw/dq
// against central finite differences on the PUMA 560 and the iiwa, w = |det J| for the PUMA,
// the singularity distances against the PUMA's closed-form ones near its wrist singularity, and
// the null-space projection of arm_interface.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/arm/arm_interface.hpp"
#include "core/arm/iiwa14.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/manipulability.hpp"
#include "core/arm/puma560.hpp"
#include "core/arm/puma560_singularity.hpp"

namespace gcmsc {
namespace {

template <int N>
std::array<Transform, N + 1> framesAt(const ArmModel<N>& arm, const JointVec<N>& q) {
  std::array<Transform, N + 1> f;
  forwardKinematicsAll(arm, q, f);
  return f;
}

template <int N>
JointVec<N> randomQ(const ArmModel<N>& arm, std::mt19937& rng) {
  JointVec<N> q;
  for (int i = 0; i < N; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    std::uniform_real_distribution<double> d(std::max(l.q_min, -2.5), std::min(l.q_max, 2.5));
    q(i) = d(rng);
  }
  return q;
}

// dJ/dq_i and dw/dq_i against central differences (h = 1e-6) at random postures.
template <int N>
void checkGradient(const ArmModel<N>& arm, int seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  constexpr double h = 1e-6;
  for (int n = 0; n < 20; ++n) {
    const JointVec<N> q = randomQ(arm, rng);
    const auto f = framesAt(arm, q);
    const Manipulability<N> m = manipulability<N>(f);
    ASSERT_GT(m.w, 1e-6);  // random postures are not singular
    for (int i = 0; i < N; ++i) {
      JointVec<N> qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      const auto fp = framesAt(arm, qp);
      const auto fm = framesAt(arm, qm);
      const Jacobian<N> dj_fd =
          (jacobianAtLastFrame<N>(fp) - jacobianAtLastFrame<N>(fm)) / (2.0 * h);
      EXPECT_LT((jacobianDerivative<N>(f, i) - dj_fd).cwiseAbs().maxCoeff(), 1e-7)
          << "N=" << N << " joint " << i;
      const double dw_fd = (manipulability<N>(fp).w - manipulability<N>(fm).w) / (2.0 * h);
      EXPECT_NEAR(m.grad(i), dw_fd, 1e-7 * std::max(1.0, std::abs(dw_fd)))
          << "N=" << N << " joint " << i;
    }
    // The base joint turns the whole arm: it does not change w.
    EXPECT_NEAR(m.grad(0), 0.0, 1e-12);
  }
}

TEST(Manipulability, GradientMatchesFiniteDifferencesPuma) {
  checkGradient<6>(puma560::model(), 1);
}

TEST(Manipulability, GradientMatchesFiniteDifferencesIiwa) {
  checkGradient<7>(iiwa14::model(), 2);
}

// For a square Jacobian w = |det J|, and the PUMA's det J = +-a2 L3 u sin(beta) sin(q5).
TEST(Manipulability, PumaMeasureIsTheJacobianDeterminant) {
  const ArmModel<6> arm = puma560::model();
  std::mt19937 rng(3);
  for (int n = 0; n < 20; ++n) {
    const JointVec<6> q = randomQ(arm, rng);
    const Manipulability<6> m = manipulability<6>(framesAt(arm, q));
    EXPECT_NEAR(m.w, std::abs(jacobian(arm, q).determinant()), 1e-12);
  }
}

// Near the wrist singularity the estimated distance of joint 5 (index 4) is |tan q5| against
// the closed-form |q5|; at a singularity w = 0 and the distance is 0.
TEST(Manipulability, DistanceAgreesWithThePumaWristToFirstOrder) {
  const ArmModel<6> arm = puma560::model();
  const GeneralArm<6> general(arm);
  for (double q5 : {0.2, 0.05, 0.01, -0.03}) {
    JointVec<6> q = puma560::homeQ();
    q(4) = q5;
    const auto est = general.singularApproaches(q, framesAt(arm, q));
    const auto exact = puma560::singularApproaches(q);
    const SingularApproach& e = exact[static_cast<std::size_t>(puma560::Singularity::kWrist)];
    EXPECT_EQ(est[4].joint, 4);
    EXPECT_NEAR(est[4].distance, std::abs(std::tan(q5)), 1e-9 + 1e-6 * std::abs(q5));
    EXPECT_NEAR(est[4].distance, e.distance, std::abs(q5) * q5 * q5);  // tan x - x ~ x^3 / 3
    EXPECT_NEAR(est[4].theta_limit, e.theta_limit, std::abs(q5) * q5 * q5);
    EXPECT_EQ(est[0].distance, kNoSingularityDistance);  // the base joint
  }
  JointVec<6> q = puma560::homeQ();
  q(4) = 0.0;
  const auto est = general.singularApproaches(q, framesAt(arm, q));
  EXPECT_LT(est[4].distance, 1e-12);
}

// A random vector projected into the null space of the iiwa's Jacobian moves no Cartesian DOF,
// is unchanged by a second projection, and is not zero (the arm is redundant).
TEST(NullSpace, ProjectionIsInTheNullSpace) {
  const ArmModel<7> arm = iiwa14::model();
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n = 0; n < 20; ++n) {
    const JointVec<7> q = randomQ(arm, rng);
    const Jacobian<7> j = jacobian(arm, q);
    JointVec<7> v;
    for (int i = 0; i < 7; ++i) v(i) = g(rng);
    const JointVec<7> pv = nullSpaceProjection<7>(j, v);
    EXPECT_LT((j * pv).cwiseAbs().maxCoeff(), 1e-12 * v.norm());
    EXPECT_LT((nullSpaceProjection<7>(j, pv) - pv).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(pv.norm(), 1e-6);
    EXPECT_LE(pv.norm(), v.norm() + 1e-12);
  }
  // A 6-joint arm away from singularities has no null space.
  const ArmModel<6> puma = puma560::model();
  const JointVec<6> v = JointVec<6>::Ones();
  EXPECT_LT(nullSpaceProjection<6>(jacobian(puma, puma560::homeQ()), v).norm(), 1e-12);
}

}  // namespace
}  // namespace gcmsc
