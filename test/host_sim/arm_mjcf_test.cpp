// The MuJoCo arms generated from core's models (the PUMA 560 and the KUKA LBR iiwa 14) agree
// with core: body and site poses against forwardKinematics at random q within the limits,
// drive-train reflection and limits; for the iiwa also MuJoCo's gravity, Coriolis and inertia
// against core's dynamics, and the wrist F/T sensor and gripper on its flange.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/arm/dynamics.hpp"
#include "core/arm/iiwa14.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "host_sim/plant/arm_mjcf.hpp"
#include "host_sim/plant/mujoco_sim.hpp"
#include "test/core/arm/arm_test_support.hpp"

namespace gcmsc::sim {
namespace {

template <int N>
std::unique_ptr<MujocoSim> load(const ArmModel<N>& arm, const SceneSpec& s) {
  std::string err;
  auto sim = MujocoSim::fromXml(armMjcf(arm, s), &err);
  EXPECT_NE(sim, nullptr) << err;
  return sim;
}

/// The arm without the tool (no F/T sensor, no gripper): MuJoCo's dynamics are the arm's alone.
template <int N>
std::unique_ptr<MujocoSim> loadBare(const ArmModel<N>& arm) {
  SceneSpec bare;
  bare.tool.present = false;
  return load(arm, bare);
}

std::string jointName(int i) {
  return "j" + std::to_string(i + 1);
}

template <int N>
void setJoints(MujocoSim& sim, const JointVec<N>& q, const JointVec<N>& qd) {
  for (int i = 0; i < N; ++i) {
    const int j = sim.jointId(jointName(i).c_str());
    sim.qpos()[sim.jointQposAdr(j)] = q(i);
    sim.qvel()[sim.jointDofAdr(j)] = qd(i);
  }
}

/// MuJoCo's kinematics (mj_forward) against core's FK: site T<i> is DH frame i, TN frame N, and
/// body link<i> is DH frame i-1 turned by q_i + offset_i about its z.
template <int N>
void checkFramesAtRandomQ(const ArmModel<N>& arm, int trials, std::uint32_t seed) {
  SceneSpec scene;
  auto sim = load(arm, scene);
  ASSERT_NE(sim, nullptr);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const JointVec<N> q = testing_support::randomWithinLimits(rng, arm);
    setJoints<N>(*sim, q, JointVec<N>::Zero());
    sim->forward();
    std::array<Transform, N + 1> f;
    forwardKinematicsAll(arm, q, f);
    for (int i = 1; i <= N; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Transform m = sim->sitePose(sim->siteId(("T" + std::to_string(i)).c_str()));
      EXPECT_LT((m.matrix() - f[k].matrix()).cwiseAbs().maxCoeff(), 1e-9) << "frame " << i;
      const Transform body = sim->bodyPose(sim->bodyId(("link" + std::to_string(i)).c_str()));
      const Transform expect =
          f[k - 1] * Eigen::AngleAxisd(q(i - 1) + arm.dh[k - 1].offset, Vec3::UnitZ());
      EXPECT_LT((body.matrix() - expect.matrix()).cwiseAbs().maxCoeff(), 1e-9) << "body " << i;
    }
    const Transform tn = sim->sitePose(sim->siteId("TN"));
    EXPECT_LT((tn.matrix() - forwardKinematics(arm, q).matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// Every joint of the compiled model: its range is core's joint limits, and the drive train is
// reflected to the joint side (armature G^2 Jm, damping G^2 B, friction loss |G| times the mean
// Coulomb level); every motor's control range is the drive's torque limit.
template <int N>
void checkDriveTrain(const ArmModel<N>& arm) {
  SceneSpec scene;
  auto sim = load(arm, scene);
  ASSERT_NE(sim, nullptr);
  ASSERT_EQ(sim->nu(), N);
  for (int i = 0; i < N; ++i) {
    const auto& dy = arm.dyn[static_cast<std::size_t>(i)];
    const int j = sim->jointId(jointName(i).c_str());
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
    EXPECT_DOUBLE_EQ(r[0], arm.dh[static_cast<std::size_t>(i)].q_min) << "joint " << i + 1;
    EXPECT_DOUBLE_EQ(r[1], arm.dh[static_cast<std::size_t>(i)].q_max) << "joint " << i + 1;
    sim->actuatorCtrlRange(i, r);
    EXPECT_DOUBLE_EQ(r[0], -dy.torque_limit) << "motor " << i + 1;
    EXPECT_DOUBLE_EQ(r[1], dy.torque_limit) << "motor " << i + 1;
  }
}

TEST(ArmMjcf, FramesMatchCoreForwardKinematicsAtRandomQ) {
  checkFramesAtRandomQ(puma560::model(), 50, 7);
}

TEST(ArmMjcf, EveryJointCarriesCoresLimitsAndReflectedDriveTrain) {
  const auto arm = puma560::model();
  checkDriveTrain(arm);
  // Joint 1's armature against the published numbers: G = -62.6111, Jm = 200e-6 kg m^2
  // (core/arm/puma560.cpp's sources).
  auto sim = load(arm, SceneSpec{});
  ASSERT_NE(sim, nullptr);
  EXPECT_NEAR(sim->dofArmature(sim->jointDofAdr(sim->jointId("j1"))), 62.6111 * 62.6111 * 200e-6,
              1e-9);
}

TEST(ArmMjcf, ReportsTheInertiaCorrectionsItMade) {
  const auto adj = inertiaAdjustments(puma560::model());
  ASSERT_EQ(adj.size(), 2u);  // link 1 (zero mass, degenerate inertia) and link 3
  EXPECT_NE(adj[0].find("link1"), std::string::npos);
  EXPECT_NE(adj[1].find("link3"), std::string::npos);
}

TEST(Iiwa14Mjcf, FramesMatchCoreForwardKinematicsAtRandomQ) {
  checkFramesAtRandomQ(iiwa14::model(), 50, 14);
}

TEST(Iiwa14Mjcf, EveryJointCarriesCoresLimitsAndReflectedDriveTrain) {
  checkDriveTrain(iiwa14::model());
}

// The iiwa's published inertias are physical as they stand: MuJoCo gets them unchanged.
TEST(Iiwa14Mjcf, NeedsNoInertiaCorrection) {
  EXPECT_TRUE(inertiaAdjustments(iiwa14::model()).empty());
}

// Without the tool, MuJoCo's bias forces at rest are core's gravity torques, at a joint rate
// they are core's RNE with zero acceleration (gravity + Coriolis and centrifugal), and its
// inertia matrix is core's M(q) plus the reflected armatures on the diagonal. (MuJoCo's
// qfrc_bias has no drive-train friction or damping: those are in qfrc_passive.)
TEST(Iiwa14Mjcf, MujocoDynamicsEqualCoreDynamics) {
  const auto arm = iiwa14::model();
  auto sim = loadBare(arm);
  ASSERT_NE(sim, nullptr);
  ASSERT_EQ(sim->nv(), 7);
  std::mt19937 rng(820);
  for (int trial = 0; trial < 30; ++trial) {
    const JointVec<7> q = testing_support::randomWithinLimits(rng, arm);
    setJoints<7>(*sim, q, JointVec<7>::Zero());
    sim->forward();
    const JointVec<7> g = gravityTorques(arm, q);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(sim->qfrcBias()[i], g(i), 1e-9) << "gravity, joint " << i + 1;
    }
    JointVec<7> qd;
    for (int i = 0; i < 7; ++i) {
      qd(i) = std::uniform_real_distribution<double>(-1.0, 1.0)(rng) *
              iiwa14::kMaxJointRate[static_cast<std::size_t>(i)];
    }
    setJoints<7>(*sim, q, qd);
    sim->forward();
    const JointVec<7> c = inverseDynamics(arm, q, qd, JointVec<7>::Zero());
    Eigen::Matrix<double, 7, 7, Eigen::RowMajor> m;
    sim->fullMassMatrix(m.data());
    Eigen::Matrix<double, 7, 7> expect = inertiaMatrix(arm, q);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(sim->qfrcBias()[i], c(i), 1e-9) << "bias at a rate, joint " << i + 1;
      const auto& dy = arm.dyn[static_cast<std::size_t>(i)];
      expect(i, i) += dy.gear * dy.gear * dy.jm;
    }
    EXPECT_LT((m - expect).cwiseAbs().maxCoeff(), 1e-9) << "q = " << q.transpose();
  }
}

// The wrist F/T sensor and the gripper hang on the iiwa's flange: SENSOR is TN moved along its
// z by the sensor offset, the F/T sensors exist, and MuJoCo's gravity torques at rest are core's
// for the arm with the tool's two masses (sensor body, gripper) lumped into link 7.
TEST(Iiwa14Mjcf, WristSensorAndGripperSitOnTheFlange) {
  const auto arm = iiwa14::model();
  SceneSpec scene;
  scene.tool.sensor_offset_m = 0.035;
  auto sim = load(arm, scene);
  ASSERT_NE(sim, nullptr);
  EXPECT_GE(sim->bodyId("ft_sensor"), 0);
  EXPECT_GE(sim->bodyId("gripper"), 0);
  EXPECT_GE(sim->sensorId("ft_force"), 0);
  EXPECT_GE(sim->sensorId("ft_torque"), 0);
  const ToolSpec& t = scene.tool;
  ArmModel<7> with_tool = arm;
  LinkDynamics& l7 = with_tool.dyn[6];
  const Vec3 sensor_com(0.0, 0.0, t.sensor_offset_m - 0.01);  // arm_mjcf.cpp's sensor inertial
  const Vec3 gripper_com = Vec3(0.0, 0.0, t.sensor_offset_m) + t.gripper_com_m;
  const double mass = l7.mass + t.sensor_mass_kg + t.gripper_mass_kg;
  const Vec3 com = (l7.mass * Vec3(l7.r[0], l7.r[1], l7.r[2]) + t.sensor_mass_kg * sensor_com +
                    t.gripper_mass_kg * gripper_com) /
                   mass;
  l7.mass = mass;
  l7.r = {com.x(), com.y(), com.z()};
  std::mt19937 rng(35);
  for (int trial = 0; trial < 10; ++trial) {
    const JointVec<7> q =
        trial == 0 ? iiwa14::homeQ() : testing_support::randomWithinLimits(rng, arm);
    setJoints<7>(*sim, q, JointVec<7>::Zero());
    sim->forward();
    const Transform expect = forwardKinematics(arm, q) * Eigen::Translation3d(0.0, 0.0, 0.035);
    const Transform sensor = sim->sitePose(sim->siteId("SENSOR"));
    EXPECT_LT((sensor.matrix() - expect.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    const JointVec<7> g = gravityTorques(with_tool, q);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(sim->qfrcBias()[i], g(i), 1e-9) << "joint " << i + 1;
    }
  }
}

// The motors drive the simulated arm: core's gravity torques as the motor commands hold the bare
// iiwa at the home posture for 1 s of 1 ms steps (a wrong sign, gear or joint order would let
// it fall: uncompensated, gravity moves joint 2 by far more in that time).
TEST(Iiwa14Mjcf, MotorsHoldTheArmWithCoresGravityTorques) {
  const auto arm = iiwa14::model();
  auto sim = loadBare(arm);
  ASSERT_NE(sim, nullptr);
  const JointVec<7> q0 = iiwa14::homeQ();
  for (const bool compensate : {true, false}) {
    setJoints<7>(*sim, q0, JointVec<7>::Zero());
    const JointVec<7> g = gravityTorques(arm, q0);
    for (int i = 0; i < 7; ++i) {
      sim->ctrl()[i] = compensate ? g(i) : 0.0;
    }
    for (int step = 0; step < 1000; ++step) {
      ASSERT_EQ(sim->step(), SimFault::kNone) << sim->lastMessage();
    }
    double drift = 0.0;
    for (int i = 0; i < 7; ++i) {
      drift = std::max(drift, std::abs(sim->qpos()[i] - q0(i)));
    }
    if (compensate) {
      EXPECT_LT(drift, 1e-3) << "held by the motors";
    } else {
      EXPECT_GT(drift, 0.1) << "falls without them";
    }
  }
}

// A second, independent reading of the iiwa: MuJoCo Menagerie's kuka_iiwa_14/iiwa14.xml
// (google-deepmind/mujoco_menagerie, commit c71a0fa7ee4ebd1c7bc957418eb0f82c7bc1e035), its
// bodies' pos and quat, joint axes and inertials transcribed below without meshes, geoms or
// actuators. Its bodies are the URDF's link frames: core's DH frames times urdfInDh() must land
// on them, its attachment_site on TN, and its gravity forces at rest must be core's. (Its
// inertia tensors are not compared: Menagerie swaps link 1's Ixx and Iyy, see iiwa14.hpp.)
constexpr const char* kMenagerieIiwa14 = R"(<mujoco model="iiwa14_menagerie_kinematics">
  <compiler angle="radian" autolimits="true"/>
  <default><joint axis="0 0 1"/><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <body name="base">
      <body name="link1" pos="0 0 0.1575">
        <inertial mass="5.76" pos="0 -0.03 0.12" diaginertia="0.0333 0.033 0.0123"/>
        <joint name="joint1" range="-2.96706 2.96706"/>
        <body name="link2" pos="0 0 0.2025" quat="0 0 1 1">
          <inertial mass="6.35" pos="0.0003 0.059 0.042" diaginertia="0.0305 0.0304 0.011" quat="0 0 1 1"/>
          <joint name="joint2" range="-2.0944 2.0944"/>
          <body name="link3" pos="0 0.2045 0" quat="0 0 1 1">
            <inertial mass="3.5" pos="0 0.03 0.13" diaginertia="0.025 0.0238 0.0076"/>
            <joint name="joint3" range="-2.96706 2.96706"/>
            <body name="link4" pos="0 0 0.2155" quat="1 1 0 0">
              <inertial mass="3.5" pos="0 0.067 0.034" diaginertia="0.017 0.0164 0.006" quat="1 1 0 0"/>
              <joint name="joint4" range="-2.0944 2.0944"/>
              <body name="link5" pos="0 0.1845 0" quat="0 0 1 1">
                <inertial mass="3.5" pos="0.0001 0.021 0.076" diaginertia="0.01 0.0087 0.00449"/>
                <joint name="joint5" range="-2.96706 2.96706"/>
                <body name="link6" pos="0 0 0.2155" quat="1 1 0 0">
                  <inertial mass="1.8" pos="0 0.0006 0.0004" diaginertia="0.0049 0.0047 0.0036" quat="1 1 0 0"/>
                  <joint name="joint6" range="-2.0944 2.0944"/>
                  <body name="link7" pos="0 0.081 0" quat="0 0 1 1">
                    <inertial mass="1.2" pos="0 0 0.02" diaginertia="0.001 0.001 0.001"/>
                    <joint name="joint7" range="-3.05433 3.05433"/>
                    <site pos="0 0 0.045" name="attachment_site"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
)";

TEST(Iiwa14Mjcf, MenageriesModelAgreesWithCoresFramesAndGravity) {
  std::string err;
  auto sim = MujocoSim::fromXml(kMenagerieIiwa14, &err);
  ASSERT_NE(sim, nullptr) << err;
  const auto arm = iiwa14::model();
  std::mt19937 rng(1414);
  for (int trial = 0; trial < 30; ++trial) {
    const JointVec<7> q = testing_support::randomWithinLimits(rng, arm);
    for (int i = 0; i < 7; ++i) {
      const int j = sim->jointId(("joint" + std::to_string(i + 1)).c_str());
      sim->qpos()[sim->jointQposAdr(j)] = q(i);
      sim->qvel()[sim->jointDofAdr(j)] = 0.0;
    }
    sim->forward();
    std::array<Transform, 8> f;
    forwardKinematicsAll(arm, q, f);
    for (int i = 1; i <= 7; ++i) {
      const Transform link = testing_support::urdfLinkInDh(static_cast<std::size_t>(i - 1));
      const Transform body = sim->bodyPose(sim->bodyId(("link" + std::to_string(i)).c_str()));
      EXPECT_LT(
          (body.matrix() - (f[static_cast<std::size_t>(i)] * link).matrix()).cwiseAbs().maxCoeff(),
          1e-9)
          << "link " << i << " at q = " << q.transpose();
    }
    const Transform site = sim->sitePose(sim->siteId("attachment_site"));
    EXPECT_LT((site.matrix() - f[7].matrix()).cwiseAbs().maxCoeff(), 1e-9);
    const JointVec<7> g = gravityTorques(arm, q);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(sim->qfrcBias()[i], g(i), 1e-9) << "joint " << i + 1;
    }
  }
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
