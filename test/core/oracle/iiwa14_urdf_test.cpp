// The iiwa 14's standard-DH model (core/arm/iiwa14.cpp) against its source read independently:
// a KDL chain built directly from the joint origins (xyz, rpy) and link inertials of Drake's
// iiwa14_no_collision.urdf, the way a URDF parser builds it (each joint a rotation about the
// origin frame's z, each inertial in its link frame). Agreement proves the DH conversion (axis
// placement, joint signs, zero offsets, the flange) and the carrying of the inertials into DH
// frames, rather than assuming them. The joint origins below are transcribed from
//   RobotLocomotion/drake manipulation/models/iiwa_description/urdf/iiwa14_no_collision.urdf,
//   commit 966464ebfb524ca78d7b360bb7ef50cc3c47b818
// and deliberately not taken from core (which holds only the DH sums of them).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "core/arm/dynamics.hpp"
#include "core/arm/iiwa14.hpp"
#include "core/arm/kinematics.hpp"
#include "test/core/oracle/kdl_chain.hpp"

namespace gcmsc {
namespace {

constexpr int kConfigs = 200;
constexpr double kTol = 1e-9;
constexpr double kHalfPi = 1.570796326794897;  // as written in the URDF
constexpr double kUrdfPi = 3.141592653589793;

struct UrdfOrigin {
  double x, y, z, roll, pitch, yaw;
};

// <joint name="iiwa_joint_1..7"><origin xyz rpy>, then iiwa_joint_ee (link 7 to the flange,
// rpy (pi, pi, pi), which is the identity rotation).
constexpr UrdfOrigin kJointOrigins[8] = {
    {0, 0, 0.1575, 0, 0, 0},
    {0, 0, 0.2025, kHalfPi, 0, kUrdfPi},
    {0, 0.2045, 0, kHalfPi, 0, kUrdfPi},
    {0, 0, 0.2155, kHalfPi, 0, 0},
    {0, 0.1845, 0, -kHalfPi, kUrdfPi, 0},
    {0, 0, 0.2155, kHalfPi, 0, 0},
    {0, 0.081, 0, -kHalfPi, kUrdfPi, 0},
    {0, 0, 0.045, kUrdfPi, kUrdfPi, kUrdfPi},
};

KDL::Frame originFrame(const UrdfOrigin& o) {
  // URDF rpy: fixed axes X, Y, Z (R = Rz(yaw) Ry(pitch) Rx(roll)), KDL's RPY convention too.
  return KDL::Frame(KDL::Rotation::RPY(o.roll, o.pitch, o.yaw), KDL::Vector(o.x, o.y, o.z));
}

/// Segment i: the joint turns about z of its origin frame (URDF <axis xyz="0 0 1">), through
/// the origin's position; its tip is link i's frame, in which link i's inertial is given.
/// `inertials` is a parameter so that a test can hand in a wrong one.
KDL::Chain urdfChain(const std::array<iiwa14::UrdfInertial, 7>& inertials) {
  KDL::Chain chain;
  for (int i = 0; i < 7; ++i) {
    const KDL::Frame o = originFrame(kJointOrigins[i]);
    const auto& u = inertials[static_cast<std::size_t>(i)];
    const KDL::RigidBodyInertia inertia(
        u.mass, KDL::Vector(u.com[0], u.com[1], u.com[2]),
        KDL::RotationalInertia(u.diag[0], u.diag[1], u.diag[2], 0.0, 0.0, 0.0));
    chain.addSegment(
        KDL::Segment(KDL::Joint(o.p, o.M * KDL::Vector(0, 0, 1), KDL::Joint::RotAxis), o, inertia));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), originFrame(kJointOrigins[7])));
  return chain;
}

Transform linkFrameMap(const iiwa14::LinkFrameMap& m) {
  Transform t = Transform::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      t.linear()(r, c) = m.rot[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    }
  }
  t.translation() = Vec3(m.t[0], m.t[1], m.t[2]);
  return t;
}

template <typename A, typename B>
double maxAbsDiff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

class Iiwa14Urdf : public ::testing::Test {
 protected:
  ArmModel<7> arm_ = iiwa14::model();
  KDL::Chain chain_ = urdfChain(iiwa14::kUrdfInertials);
  std::mt19937 rng_{820};
};

TEST_F(Iiwa14Urdf, ChainHasSevenJointsAndTheFlange) {
  ASSERT_EQ(chain_.getNrOfJoints(), 7u);
  ASSERT_EQ(chain_.getNrOfSegments(), 8u);
}

// Flange = TN, and every URDF link frame = DH frame i * urdfInDh()[i], at random q within the
// limits: the DH geometry, the joint signs and the seven frame maps.
TEST_F(Iiwa14Urdf, FlangeAndLinkFramesMatchTheUrdfChain) {
  KDL::ChainFkSolverPos_recursive fk(chain_);
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<7> q = oracle::randomWithinLimits<7>(rng_, arm_);
    const KDL::JntArray kq = oracle::toKdl<7>(q);
    KDL::Frame flange;
    ASSERT_GE(fk.JntToCart(kq, flange), 0);
    ASSERT_LT(maxAbsDiff(forwardKinematics(arm_, q).matrix(), oracle::fromKdl(flange)), kTol)
        << "q = " << q.transpose();
    std::array<Transform, 8> frames;
    forwardKinematicsAll(arm_, q, frames);
    for (int i = 1; i <= 7; ++i) {
      KDL::Frame link;
      ASSERT_GE(fk.JntToCart(kq, link, i), 0);
      const Transform expect =
          frames[static_cast<std::size_t>(i)] * linkFrameMap(iiwa14::urdfInDh()[i - 1]);
      ASSERT_LT(maxAbsDiff(expect.matrix(), oracle::fromKdl(link)), kTol)
          << "link " << i << " at q = " << q.transpose();
    }
  }
}

TEST_F(Iiwa14Urdf, JacobianMatchesTheUrdfChain) {
  KDL::ChainJntToJacSolver jac(chain_);
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<7> q = oracle::randomWithinLimits<7>(rng_, arm_);
    KDL::Jacobian kj(7);
    ASSERT_GE(jac.JntToJac(oracle::toKdl<7>(q), kj), 0);
    ASSERT_LT(maxAbsDiff(jacobian(arm_, q), oracle::fromKdl<7>(kj)), kTol);
  }
}

// The inertials carried into DH frames give the URDF chain's gravity, M(q) and full RNE.
TEST_F(Iiwa14Urdf, DynamicsMatchTheUrdfChain) {
  const Vec3 g(0.0, 0.0, -9.81);
  KDL::ChainDynParam dyn(chain_, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::ChainIdSolver_RNE id(chain_, KDL::Vector(g.x(), g.y(), g.z()));
  for (int n = 0; n < kConfigs; ++n) {
    const JointVec<7> q = oracle::randomWithinLimits<7>(rng_, arm_);
    const JointVec<7> qd = oracle::randomJoints<7>(rng_, -1.5, 1.5);
    const JointVec<7> qdd = oracle::randomJoints<7>(rng_, -5.0, 5.0);
    const KDL::JntArray kq = oracle::toKdl<7>(q);
    KDL::JntArray kg(7);
    ASSERT_GE(dyn.JntToGravity(kq, kg), 0);
    ASSERT_LT(maxAbsDiff(gravityTorques(arm_, q), oracle::fromKdl<7>(kg)), kTol);
    KDL::JntSpaceInertiaMatrix km(7);
    ASSERT_GE(dyn.JntToMass(kq, km), 0);
    ASSERT_LT(maxAbsDiff(inertiaMatrix(arm_, q), oracle::fromKdl<7>(km)), kTol);
    KDL::Wrenches none(8, KDL::Wrench::Zero());
    KDL::JntArray kt(7);
    ASSERT_GE(id.CartToJnt(kq, oracle::toKdl<7>(qd), oracle::toKdl<7>(qdd), none, kt), 0);
    ASSERT_LT(maxAbsDiff(inverseDynamics(arm_, q, qd, qdd, g), oracle::fromKdl<7>(kt)), kTol);
  }
}

// The comparison can fail: one centre-of-mass coordinate moved by 1 cm in the URDF data is
// seen by the gravity torques (0.24 N m on joint 2 at the home posture).
TEST_F(Iiwa14Urdf, OracleDetectsAOneCentimetreComChange) {
  auto wrong = iiwa14::kUrdfInertials;
  wrong[2].com[2] += 0.01;  // link 3's COM along its URDF z (the upper arm's length)
  const KDL::Chain bad = urdfChain(wrong);
  KDL::ChainDynParam good_dyn(chain_, KDL::Vector(0.0, 0.0, -9.81));
  KDL::ChainDynParam bad_dyn(bad, KDL::Vector(0.0, 0.0, -9.81));
  const JointVec<7> q = iiwa14::homeQ();
  KDL::JntArray kg(7), kb(7);
  ASSERT_GE(good_dyn.JntToGravity(oracle::toKdl<7>(q), kg), 0);
  ASSERT_GE(bad_dyn.JntToGravity(oracle::toKdl<7>(q), kb), 0);
  EXPECT_LT(maxAbsDiff(gravityTorques(arm_, q), oracle::fromKdl<7>(kg)), kTol);
  EXPECT_GT(maxAbsDiff(gravityTorques(arm_, q), oracle::fromKdl<7>(kb)), 0.1);
}

}  // namespace
}  // namespace gcmsc
