// Plant against core: MuJoCo's gravity forces equal core's gravityTorques; device models; the
// joint servo on the MuJoCo arm (step response, torque limits); the door scene holds still; the
// arm beyond its models (ArmVariation: a payload's weight on the sensor, a joint's friction
// factor).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/arm/dynamics.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/servo/joint_servo.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/plant/arm_mjcf.hpp"
#include "host_sim/plant/arm_plant.hpp"
#include "host_sim/plant/devices.hpp"
#include "host_sim/plant/mujoco_sim.hpp"

namespace gcmsc::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(Plant, MujocoGravityAtRestEqualsCoreGravityTorques) {
  SceneSpec bare;
  bare.tool.present = false;
  std::string err;
  const auto arm = puma560::model();
  auto sim = MujocoSim::fromXml(armMjcf(arm, bare), &err);
  ASSERT_NE(sim, nullptr) << err;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    JointVec<6> q;
    for (int i = 0; i < 6; ++i) {
      std::uniform_real_distribution<double> u(arm.dh[i].q_min, arm.dh[i].q_max);
      q(i) = u(rng);
      sim->qpos()[i] = q(i);
      sim->qvel()[i] = 0.0;
    }
    sim->forward();
    const JointVec<6> g = gravityTorques(arm, q);
    for (int i = 0; i < 6; ++i) {
      // Link 1's stand-in mass sits on the joint-1 axis: it moves no gravity torque.
      EXPECT_NEAR(sim->qfrcBias()[i], g(i), 1e-9) << "joint " << i + 1;
    }
  }
}

TEST(Devices, EncoderTruncatesToWholeCountsOfTheMotorShaft) {
  EncoderModel e({1000.0, 62.6111});
  const double res = 2.0 * 3.14159265358979323846 / (1000.0 * 62.6111);
  EXPECT_NEAR(e.resolution(), res, 1e-15);
  EXPECT_EQ(e.counts(0.0), 0);
  EXPECT_EQ(e.counts(0.99 * res), 0);
  EXPECT_EQ(e.counts(1.01 * res), 1);
  EXPECT_EQ(e.counts(-0.5 * res), -1);
  EXPECT_NEAR(e.measure(0.3), 0.3, res);
  EXPECT_LE(e.measure(0.3), 0.3);
}

TEST(Devices, FtSensorSamplesAtItsRateWithBiasAndSaturates) {
  FtSensorSpec s;
  s.bias << 1, 0, 0, 0, 0, 0;
  s.range << 10, 10, 10, 1, 1, 1;
  s.sample_period_s = 0.002;
  FtSensorModel ft(s);
  Vec6 w;
  w << 2, 20, -3, 0.5, -5, 0;
  EXPECT_TRUE(ft.update(0.0, w));
  EXPECT_DOUBLE_EQ(ft.reading()(0), 3.0);
  EXPECT_DOUBLE_EQ(ft.reading()(1), 10.0);  // clipped
  EXPECT_DOUBLE_EQ(ft.reading()(4), -1.0);  // clipped
  EXPECT_TRUE(ft.saturated());
  w.setZero();
  EXPECT_FALSE(ft.update(0.001, w));  // between samples: held
  EXPECT_DOUBLE_EQ(ft.reading()(0), 3.0);
  EXPECT_TRUE(ft.update(0.002, w));
  EXPECT_DOUBLE_EQ(ft.reading()(0), 1.0);  // bias only
  EXPECT_FALSE(ft.saturated());
}

TEST(Devices, FtSensorNoiseHasTheGivenSpread) {
  FtSensorSpec s;
  s.noise_std = Vec6::Constant(0.5);
  FtSensorModel ft(s);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(ft.update(0.001 * k, Vec6::Zero()));
    sum += ft.reading()(2);
    sum2 += ft.reading()(2) * ft.reading()(2);
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(sd, 0.5, 0.03);
}

TEST(Devices, AmplifierIsFirstOrderAtItsBandwidthAndSaturates) {
  AmplifierModel a({100.0, 5.0});
  const double tau = 1.0 / (2.0 * 3.14159265358979323846 * 100.0);
  double y = 0;
  for (int k = 0; k < 100; ++k) y = a.step(1.0, tau / 100.0);  // one time constant
  EXPECT_NEAR(y, 1.0 - std::exp(-1.0), 1e-9);
  for (int k = 0; k < 1000; ++k) y = a.step(50.0, 1e-4);
  EXPECT_NEAR(y, 5.0, 1e-6);
  EXPECT_TRUE(a.saturated());
}

/// Runs the servo on the door scene's plant (gripper welded to the door) for `seconds`.
struct ServoRig {
  std::unique_ptr<TaskEnv> env = makeDoorEnv();
  std::unique_ptr<ArmPlant> plant;
  std::unique_ptr<JointServo<6>> servo;
  explicit ServoRig(const PlantSpec& spec = defaultPlantSpec()) {
    std::string err;
    const auto arm = puma560::model();
    plant = ArmPlant::create(arm, *env, spec, &err);
    EXPECT_NE(plant, nullptr) << err;
    auto gains = servoGainsForBandwidth(arm, env->startJoints(), 10.0, 0.8);
    const auto loaded = withPayload(arm, env->loadMass(arm) + 0.3, env->loadCom(arm));
    servo = std::make_unique<JointServo<6>>(loaded, gains, 0.001);
    servo->reset(plant->measuredJoints());
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / 0.001));
    for (int k = 0; k < n; ++k) {
      JointVec<6> tau;
      (void)servo->step(plant->measuredJoints(), tau);
      ASSERT_EQ(plant->tick(tau), SimFault::kNone) << plant->lastMessage();
    }
  }
};

TEST(ServoOnPlant, HoldsTheDoorSceneAtTheStartPosture) {
  ServoRig rig;
  ASSERT_NE(rig.plant, nullptr);
  const JointVec<6> q0 = rig.env->startJoints();
  rig.run(1.0);
  EXPECT_LT((rig.plant->trueJoints() - q0).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_NEAR(rig.plant->env(), 0.0, 0.5);  // door stays on its closed stop
}

TEST(ServoOnPlant, StepResponseOfTheWristSettlesWithoutLargeOvershoot) {
  ServoRig rig;
  ASSERT_NE(rig.plant, nullptr);
  // Free space: release the grasp so the joints do not fight the door's constraint.
  MujocoSim& s = rig.plant->sim();
  s.setEqualityActive(s.equalityId("grasp"), false);
  rig.run(0.3);
  JointVec<6> q = rig.servo->reference();
  // A 1 deg step on joint 4 and a 0.5 deg step on joint 2, given as one setpoint.
  q(3) += 1.0 * kDeg;
  q(1) += 0.5 * kDeg;
  const JointVec<6> target = q;
  rig.servo->setTarget(target, 0.010);
  double peak4 = 0;
  for (int k = 0; k < 600; ++k) {
    rig.run(0.001);
    peak4 = std::max(peak4, rig.plant->trueJoints()(3) - (target(3) - 1.0 * kDeg));
  }
  const JointVec<6> err = rig.plant->trueJoints() - target;
  EXPECT_LT(std::abs(err(3)), 0.05 * kDeg);
  EXPECT_LT(std::abs(err(1)), 0.05 * kDeg);
  EXPECT_LT(peak4, 1.35 * kDeg);  // < 35 % overshoot
  EXPECT_GT(peak4, 0.9 * kDeg);
}

TEST(ArmVariation, APayloadWeighsOnTheSensorAtItsCentre) {
  // Held by the servo at the door's start posture with the grasp released: the payload that no
  // model knows adds its weight, at its centre, to the wrench the sensor measures.
  PlantSpec heavy = defaultPlantSpec();
  heavy.arm.payload_mass_kg = 2.0;
  heavy.arm.payload_com_m = Vec3(0.05, 0.0, 0.02);
  ServoRig nominal, loaded(heavy);
  ASSERT_NE(nominal.plant, nullptr);
  ASSERT_NE(loaded.plant, nullptr);
  for (ServoRig* r : {&nominal, &loaded}) {
    MujocoSim& s = r->plant->sim();
    s.setEqualityActive(s.equalityId("grasp"), false);
    r->run(0.5);
  }
  const Vec6 dw = loaded.plant->ftTruth() - nominal.plant->ftTruth();
  const Vec3 f = loaded.plant->sensorPose().linear().transpose() * Vec3(0, 0, -9.81 * 2.0);
  const auto arm = puma560::model();
  const Vec3 c = loaded.env->scene(arm).tool.gripper_com_m + heavy.arm.payload_com_m;
  const Vec3 t = c.cross(f);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dw(i), f(i), 0.02 * f.norm()) << "force axis " << i;
    EXPECT_NEAR(dw(3 + i), t(i), 0.02 * t.norm()) << "torque axis " << i;
  }
}

TEST(ArmVariation, AFrictionFactorScalesOneJointsDriveTrainAndSlowsItsFall) {
  // Unpowered and released, the shoulder falls under gravity; three times its friction
  // (dry and viscous) makes it fall slower, and the other joints keep the model's terms.
  PlantSpec sticky = defaultPlantSpec();
  sticky.arm.friction_scale[1] = 3.0;
  const auto arm = puma560::model();
  double fall[2] = {0, 0};
  std::unique_ptr<ArmPlant> plants[2];
  for (int v = 0; v < 2; ++v) {
    auto env = makeDoorEnv();
    std::string err;
    plants[v] = ArmPlant::create(arm, *env, v ? sticky : defaultPlantSpec(), &err);
    ASSERT_NE(plants[v], nullptr) << err;
    MujocoSim& s = plants[v]->sim();
    s.setEqualityActive(s.equalityId("grasp"), false);
    const double q0 = plants[v]->trueJoints()(1);
    for (int k = 0; k < 100; ++k) ASSERT_EQ(plants[v]->tick(JointVec<6>::Zero()), SimFault::kNone);
    fall[v] = std::abs(plants[v]->trueJoints()(1) - q0);
  }
  const MujocoSim &a = plants[0]->sim(), &b = plants[1]->sim();
  for (int d = 0; d < 6; ++d) {
    const double k = d == 1 ? 3.0 : 1.0;
    EXPECT_DOUBLE_EQ(b.dofFrictionLoss(d), k * a.dofFrictionLoss(d)) << "joint " << d + 1;
    EXPECT_DOUBLE_EQ(b.dofDamping(d), k * a.dofDamping(d)) << "joint " << d + 1;
  }
  EXPECT_GT(a.dofFrictionLoss(1), 0.0);
  EXPECT_GT(fall[0], 0.5 * kDeg);
  EXPECT_LT(fall[1], 0.8 * fall[0]) << fall[1] / kDeg << " deg of " << fall[0] / kDeg;
}

TEST(ServoOnPlant, TorquesNeverExceedTheLimitsOnAHugeStep) {
  const auto arm = puma560::model();
  auto env = makeDoorEnv();
  JointServoGains<6> g = servoGainsForBandwidth(arm, env->startJoints(), 10.0, 0.8);
  JointServo<6> servo(arm, g, 0.001);
  JointVec<6> q = env->startJoints();
  servo.reset(q);
  JointVec<6> far = q;
  far(1) += 30.0 * kDeg;
  servo.setTarget(far, 0.001);
  JointVec<6> tau;
  EXPECT_EQ(servo.step(q, tau), ServoStatus::kSaturated);
  EXPECT_DOUBLE_EQ(tau(1), arm.dyn[1].torque_limit);
  EXPECT_NE(servo.saturatedMask() & 2u, 0u);
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(tau(i)), arm.dyn[i].torque_limit);
  JointVec<6> bad = q;
  bad(2) = std::nan("");
  EXPECT_EQ(servo.step(bad, tau), ServoStatus::kBadMeasurement);
  EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ServoOnPlant, StepWithoutResetGivesNoTorque) {
  const auto arm = puma560::model();
  JointServo<6> servo(arm, servoGainsForBandwidth(arm, JointVec<6>::Zero(), 10.0, 0.8), 0.001);
  JointVec<6> tau = JointVec<6>::Ones();
  EXPECT_EQ(servo.step(JointVec<6>::Zero(), tau), ServoStatus::kNotStarted);
  EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 0.0);
}

TEST(DoorScene, WeightClosesTheDoorWhenReleased) {
  // Drop the grasp: the door, opened to 20 deg by hand, falls back onto its closed stop. Its
  // damped hinge sets the speed: (weight moment m g r sin(tilt) cos(angle) - dry friction) /
  // damping, about 0.36 deg/s at 20 deg, so it takes about a minute.
  const DoorSpec d;
  const double weight_nm = d.mass_kg * 9.81 * d.com_radius_m * std::sin(d.tilt_deg * kDeg);
  const double rate_deg_s =
      (weight_nm * std::cos(20.0 * kDeg) - d.friction_nm) / d.damping_nms / kDeg;
  auto env = makeDoorEnv(d);
  std::string err;
  auto plant = ArmPlant::create(puma560::model(), *env, defaultPlantSpec(), &err);
  ASSERT_NE(plant, nullptr) << err;
  MujocoSim& s = plant->sim();
  s.setEqualityActive(s.equalityId("grasp"), false);
  s.qpos()[s.jointQposAdr(s.jointId("door_hinge"))] = 20.0 * kDeg;
  auto servo =
      JointServo<6>(puma560::model(),
                    servoGainsForBandwidth(puma560::model(), env->startJoints(), 10, 0.8), 0.001);
  servo.reset(plant->measuredJoints());
  double min_env = 1e9;
  for (int k = 0; k < 80000; ++k) {
    JointVec<6> tau;
    (void)servo.step(plant->measuredJoints(), tau);
    ASSERT_EQ(plant->tick(tau), SimFault::kNone);
    min_env = std::min(min_env, plant->env());
    if (k == 5000) {  // closing at the damped hinge's rate after 5 s
      EXPECT_NEAR(plant->env(), 20.0 - 5.0 * rate_deg_s, 0.3);
    }
  }
  EXPECT_NEAR(plant->env(), 0.0, 1.0);  // resting on the seal of the closed stop
  EXPECT_GT(min_env, -4.0);             // the seal's hard backstop holds
}

}  // namespace
}  // namespace gcmsc::sim
