// gcmsc kinematics and dynamics against Orocos KDL, built from the same ArmModel, at hundreds of
// random configurations: the PUMA 560 of core/arm/puma560.cpp, the KUKA LBR iiwa 14 of
// core/arm/iiwa14.cpp (inside its joint limits) and random 6- and 7-joint arms that exercise
// every parameter the PUMA leaves at zero (offsets, products of inertia, ...).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "core/arm/dynamics.hpp"
#include "core/arm/iiwa14.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "test/core/oracle/kdl_chain.hpp"

namespace gcmsc {
namespace {

constexpr int kConfigs = 300;  // per arm and per quantity
constexpr double kTol = 1e-9;

/// How a check draws its configurations: anywhere in [-pi, pi]^N, or inside the arm's limits.
enum class Draw { kFullCircle, kWithinLimits };

template <int N>
JointVec<N> drawQ(const ArmModel<N>& arm, std::mt19937& rng, Draw draw) {
  return draw == Draw::kWithinLimits ? oracle::randomWithinLimits<N>(rng, arm)
                                     : oracle::randomJoints<N>(rng, -M_PI, M_PI);
}

/// Largest |a - b| over all entries.
template <typename A, typename B>
double maxAbsDiff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

template <int N>
void checkFk(const ArmModel<N>& arm, std::mt19937& rng, Draw draw = Draw::kFullCircle) {
  const KDL::Chain chain = oracle::kdlChain(arm);
  KDL::ChainFkSolverPos_recursive fk(chain);
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<N> q = drawQ(arm, rng, draw);
    const KDL::JntArray kq = oracle::toKdl<N>(q);
    std::array<Transform, N + 1> frames;
    forwardKinematicsAll(arm, q, frames);
    for (int seg = 1; seg <= N; ++seg) {
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(kq, f, seg), 0);
      ASSERT_LT(maxAbsDiff(frames[static_cast<std::size_t>(seg)].matrix(), oracle::fromKdl(f)),
                kTol)
          << "frame " << seg << " at q = " << q.transpose();
    }
    KDL::Frame tn;
    ASSERT_GE(fk.JntToCart(kq, tn), 0);
    ASSERT_LT(maxAbsDiff(forwardKinematics(arm, q).matrix(), oracle::fromKdl(tn)), kTol);
  }
}

template <int N>
void checkJacobian(const ArmModel<N>& arm, std::mt19937& rng, Draw draw = Draw::kFullCircle) {
  const KDL::Chain chain = oracle::kdlChain(arm);
  KDL::ChainJntToJacSolver jac_solver(chain);
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<N> q = drawQ(arm, rng, draw);
    const KDL::JntArray kq = oracle::toKdl<N>(q);
    // KDL: reference point at the last segment's tip (the TN origin), base-frame axes, rows
    // (vx vy vz wx wy wz): the same convention as gcmsc::jacobian with a zero tool point.
    KDL::Jacobian kj(N);
    ASSERT_GE(jac_solver.JntToJac(kq, kj), 0);
    ASSERT_LT(maxAbsDiff(jacobian(arm, q), oracle::fromKdl<N>(kj)), kTol)
        << "TN origin, q = " << q.transpose();
    // A tool point given in TN: KDL moves the reference point by a base-frame vector.
    const Vec3 tool(u(rng), u(rng), u(rng));
    KDL::Frame tn;
    ASSERT_GE(fk.JntToCart(kq, tn), 0);
    const KDL::Vector shift = tn.M * KDL::Vector(tool.x(), tool.y(), tool.z());
    kj.changeRefPoint(shift);
    ASSERT_LT(maxAbsDiff(jacobian(arm, q, tool), oracle::fromKdl<N>(kj)), kTol)
        << "tool point " << tool.transpose() << ", q = " << q.transpose();
  }
}

template <int N>
void checkGravity(const ArmModel<N>& arm, std::mt19937& rng, Draw draw = Draw::kFullCircle) {
  const KDL::Chain chain = oracle::kdlChain(arm);
  const Vec3 g(0.0, 0.0, -9.81);
  KDL::ChainDynParam dyn(chain, KDL::Vector(g.x(), g.y(), g.z()));
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<N> q = drawQ(arm, rng, draw);
    KDL::JntArray kg(N);
    ASSERT_GE(dyn.JntToGravity(oracle::toKdl<N>(q), kg), 0);
    ASSERT_LT(maxAbsDiff(gravityTorques(arm, q), oracle::fromKdl<N>(kg)), kTol)
        << "q = " << q.transpose();
  }
  // A gravity vector that is not along z (a tilted base) enters the same way in both.
  const Vec3 tilted(1.5, -2.0, -9.0);
  KDL::ChainDynParam dyn_tilted(chain, KDL::Vector(tilted.x(), tilted.y(), tilted.z()));
  for (int n = 0; n < kConfigs / 10; ++n) {
    const JointVec<N> q = drawQ(arm, rng, draw);
    KDL::JntArray kg(N);
    ASSERT_GE(dyn_tilted.JntToGravity(oracle::toKdl<N>(q), kg), 0);
    ASSERT_LT(maxAbsDiff(gravityTorques(arm, q, tilted), oracle::fromKdl<N>(kg)), kTol);
  }
}

template <int N>
void checkInverseDynamics(const ArmModel<N>& arm, std::mt19937& rng,
                          Draw draw = Draw::kFullCircle) {
  const KDL::Chain chain = oracle::kdlChain(arm);
  const Vec3 g(0.3, 0.2, -9.81);
  KDL::ChainIdSolver_RNE id(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<N> q = drawQ(arm, rng, draw);
    const JointVec<N> qd = oracle::randomJoints<N>(rng, -3.0, 3.0);
    const JointVec<N> qdd = oracle::randomJoints<N>(rng, -10.0, 10.0);
    const KDL::JntArray kq = oracle::toKdl<N>(q);
    KDL::Wrenches none(N, KDL::Wrench::Zero());
    KDL::JntArray kt(N);
    ASSERT_GE(id.CartToJnt(kq, oracle::toKdl<N>(qd), oracle::toKdl<N>(qdd), none, kt), 0);
    ASSERT_LT(maxAbsDiff(inverseDynamics(arm, q, qd, qdd, g), oracle::fromKdl<N>(kt)), kTol)
        << "q = " << q.transpose() << " qd = " << qd.transpose();

    // External wrench on the last link at the TN origin: KDL takes it in the segment's tip
    // frame, gcmsc in the base frame.
    Vec6 w;
    w << u(rng), u(rng), u(rng), u(rng), u(rng), u(rng);
    KDL::Frame tn;
    ASSERT_GE(fk.JntToCart(kq, tn), 0);
    const KDL::Rotation rt = tn.M.Inverse();
    KDL::Wrenches ext(N, KDL::Wrench::Zero());
    ext[N - 1] =
        KDL::Wrench(rt * KDL::Vector(w(0), w(1), w(2)), rt * KDL::Vector(w(3), w(4), w(5)));
    ASSERT_GE(id.CartToJnt(kq, oracle::toKdl<N>(qd), oracle::toKdl<N>(qdd), ext, kt), 0);
    ASSERT_LT(maxAbsDiff(inverseDynamics(arm, q, qd, qdd, g, w), oracle::fromKdl<N>(kt)), kTol)
        << "wrench " << w.transpose();
  }
}

template <int N>
void checkInertia(const ArmModel<N>& arm, std::mt19937& rng, Draw draw = Draw::kFullCircle) {
  const KDL::Chain chain = oracle::kdlChain(arm);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0.0, 0.0, -9.81));
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<N> q = drawQ(arm, rng, draw);
    KDL::JntSpaceInertiaMatrix km(N);
    ASSERT_GE(dyn.JntToMass(oracle::toKdl<N>(q), km), 0);
    const Eigen::Matrix<double, N, N> m = inertiaMatrix(arm, q);
    ASSERT_LT(maxAbsDiff(m, oracle::fromKdl<N>(km)), kTol) << "q = " << q.transpose();
    ASSERT_EQ(m, m.transpose());
  }
}

class Puma : public ::testing::Test {
 protected:
  ArmModel<6> arm_ = puma560::model();
  std::mt19937 rng_{560};
};

TEST_F(Puma, ForwardKinematicsMatchesKdl) {
  checkFk(arm_, rng_);
}
TEST_F(Puma, JacobianMatchesKdlAtTnAndToolPoint) {
  checkJacobian(arm_, rng_);
}
TEST_F(Puma, GravityTorquesMatchKdl) {
  checkGravity(arm_, rng_);
}
TEST_F(Puma, InverseDynamicsMatchesKdl) {
  checkInverseDynamics(arm_, rng_);
}
TEST_F(Puma, InertiaMatrixMatchesKdl) {
  checkInertia(arm_, rng_);
}

class Iiwa14 : public ::testing::Test {
 protected:
  ArmModel<7> arm_ = iiwa14::model();
  std::mt19937 rng_{14};
};

TEST_F(Iiwa14, ForwardKinematicsMatchesKdl) {
  checkFk(arm_, rng_, Draw::kWithinLimits);
}
TEST_F(Iiwa14, JacobianMatchesKdlAtTnAndToolPoint) {
  checkJacobian(arm_, rng_, Draw::kWithinLimits);
}
TEST_F(Iiwa14, GravityTorquesMatchKdl) {
  checkGravity(arm_, rng_, Draw::kWithinLimits);
}
TEST_F(Iiwa14, InverseDynamicsMatchesKdl) {
  checkInverseDynamics(arm_, rng_, Draw::kWithinLimits);
}
TEST_F(Iiwa14, InertiaMatrixMatchesKdl) {
  checkInertia(arm_, rng_, Draw::kWithinLimits);
}

TEST(RandomArm6, AllQuantitiesMatchKdl) {
  std::mt19937 rng(6);
  for (int a = 0; a < 5; ++a) {
    const ArmModel<6> arm = oracle::randomArm<6>(rng);
    checkFk(arm, rng);
    checkJacobian(arm, rng);
    checkGravity(arm, rng);
    checkInverseDynamics(arm, rng);
    checkInertia(arm, rng);
  }
}

TEST(RandomArm7, AllQuantitiesMatchKdl) {
  std::mt19937 rng(7);
  for (int a = 0; a < 3; ++a) {
    const ArmModel<7> arm = oracle::randomArm<7>(rng);
    checkFk(arm, rng);
    checkJacobian(arm, rng);
    checkGravity(arm, rng);
    checkInverseDynamics(arm, rng);
    checkInertia(arm, rng);
  }
}

// The oracle itself must be able to disagree: a one-number change to the model (link 3's COM
// x by 1 mm; its y is along joints 2 and 3 and would not change a gravity torque) must show up
// in the comparison, so agreement above is not vacuous.
TEST(OracleSensitivity, DetectsAOneMillimetreComChange) {
  const ArmModel<6> arm = puma560::model();
  ArmModel<6> wrong = arm;
  wrong.dyn[2].r[0] += 1e-3;
  const KDL::Chain chain = oracle::kdlChain(arm);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0.0, 0.0, -9.81));
  const JointVec<6> q = (JointVec<6>() << 0.1, 0.7, -2.5, 0.3, 0.6, 0.2).finished();
  KDL::JntArray kg(6);
  ASSERT_GE(dyn.JntToGravity(oracle::toKdl<6>(q), kg), 0);
  EXPECT_LT(maxAbsDiff(gravityTorques(arm, q), oracle::fromKdl<6>(kg)), kTol);
  EXPECT_GT(maxAbsDiff(gravityTorques(wrong, q), oracle::fromKdl<6>(kg)), 1e-3);
}

}  // namespace
}  // namespace gcmsc
