// The MuJoCo PUMA 560 generated from core's model agrees with core: body poses against
// forwardKinematics at random q, drive-train reflection, and the compiled model loads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "host_sim/plant/arm_mjcf.hpp"
#include "host_sim/plant/mujoco_sim.hpp"

namespace gcmsc::sim {
namespace {

std::unique_ptr<MujocoSim> load(const SceneSpec& s) {
  std::string err;
  auto sim = MujocoSim::fromXml(armMjcf(puma560::model(), s), &err);
  EXPECT_NE(sim, nullptr) << err;
  return sim;
}

TEST(ArmMjcf, FramesMatchCoreForwardKinematicsAtRandomQ) {
  SceneSpec scene;
  auto sim = load(scene);
  ASSERT_NE(sim, nullptr);
  const auto arm = puma560::model();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    JointVec<6> q;
    for (int i = 0; i < 6; ++i) {
      std::uniform_real_distribution<double> u(arm.dh[i].q_min, arm.dh[i].q_max);
      q(i) = u(rng);
      sim->qpos()[sim->jointQposAdr(sim->jointId(("j" + std::to_string(i + 1)).c_str()))] = q(i);
    }
    sim->forward();
    std::array<Transform, 7> f;
    forwardKinematicsAll(arm, q, f);
    for (int i = 1; i <= 6; ++i) {
      const Transform m = sim->sitePose(sim->siteId(("T" + std::to_string(i)).c_str()));
      EXPECT_LT((m.matrix() - f[i].matrix()).cwiseAbs().maxCoeff(), 1e-9) << "frame " << i;
    }
    const Transform tn = sim->sitePose(sim->siteId("TN"));
    EXPECT_LT((tn.matrix() - forwardKinematics(arm, q).matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// Every joint of the compiled model: its range is core's joint limits, and the drive train is
// reflected to the joint side (armature G^2 Jm, damping G^2 B, friction loss |G| times the mean
// Coulomb level); every motor's control range is the drive's torque limit.
TEST(ArmMjcf, EveryJointCarriesCoresLimitsAndReflectedDriveTrain) {
  SceneSpec scene;
  auto sim = load(scene);
  ASSERT_NE(sim, nullptr);
  const auto arm = puma560::model();
  ASSERT_EQ(sim->nu(), 6);
  for (int i = 0; i < 6; ++i) {
    const auto& dy = arm.dyn[static_cast<std::size_t>(i)];
    const int j = sim->jointId(("j" + std::to_string(i + 1)).c_str());
    ASSERT_GE(j, 0) << i;
    const int d = sim->jointDofAdr(j);
    const double g2 = dy.gear * dy.gear;
    EXPECT_GT(g2 * dy.jm, 0.0) << i;
    EXPECT_NEAR(sim->dofArmature(d), g2 * dy.jm, 1e-12 * g2 * dy.jm)
        << "armature of joint " << i + 1;
    EXPECT_NEAR(sim->dofDamping(d), g2 * dy.viscous, 1e-12 * g2 * dy.viscous + 1e-15) << i;
    const double fl = std::abs(dy.gear) * (dy.coulomb_pos - dy.coulomb_neg) / 2.0;
    EXPECT_NEAR(sim->dofFrictionLoss(d), fl, 1e-12 * fl + 1e-15) << i;
    double r[2];
    sim->jointRange(j, r);
    EXPECT_DOUBLE_EQ(r[0], arm.dh[i].q_min) << "range of joint " << i + 1;
    EXPECT_DOUBLE_EQ(r[1], arm.dh[i].q_max) << "range of joint " << i + 1;
    sim->actuatorCtrlRange(i, r);
    EXPECT_DOUBLE_EQ(r[0], -dy.torque_limit) << "motor " << i + 1;
    EXPECT_DOUBLE_EQ(r[1], dy.torque_limit) << "motor " << i + 1;
  }
  // Joint 1's armature against the published numbers: G = -62.6111, Jm = 200e-6 kg m^2
  // (core/arm/puma560.cpp's sources).
  EXPECT_NEAR(sim->dofArmature(sim->jointDofAdr(sim->jointId("j1"))), 62.6111 * 62.6111 * 200e-6,
              1e-9);
}

TEST(ArmMjcf, ReportsTheInertiaCorrectionsItMade) {
  const auto adj = inertiaAdjustments(puma560::model());
  ASSERT_EQ(adj.size(), 2u);  // link 1 (zero mass, degenerate inertia) and link 3
  EXPECT_NE(adj[0].find("link1"), std::string::npos);
  EXPECT_NE(adj[1].find("link3"), std::string::npos);
}

TEST(ArmMjcf, BadXmlIsRejectedWithAMessage) {
  std::string err;
  auto sim = MujocoSim::fromXml(
      "<mujoco><worldbody><body><joint type=\"nope\"/></body>"
      "</worldbody></mujoco>",
      &err);
  EXPECT_EQ(sim, nullptr);
  EXPECT_NE(err.find("MJCF rejected"), std::string::npos);
}

}  // namespace
}  // namespace gcmsc::sim
