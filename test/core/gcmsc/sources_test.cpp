// Dither, springs, teleoperation (with the hand controller), joint sensor: each alone against
// hand-derived values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/arm/puma560_singularity.hpp"
#include "core/gcmsc/dither.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/gcmsc/joint_sensor.hpp"
#include "core/gcmsc/kinematics_cache.hpp"
#include "core/gcmsc/springs.hpp"
#include "core/gcmsc/teleoperation.hpp"
#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::inputsAt;
using test::kDeg;
using test::kPi;
using test::nominalQ;
using test::quietParams;

TEST(Dither, TriangleShapePeriodAndMagnitudeInTheLoop) {
  for (double dt : {0.01, 0.001}) {
    GcmscParams p = quietParams(3.0, dt);
    p.fusion.dither = true;
    p.dither.ditherMag(0) = 0.002;   // 2 mm along x
    p.dither.ditherPeriod(0) = 0.4;  // 400 ms
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    GcmscInputs in = inputsAt(nominalQ());
    GcmscOutputs out;
    const int n = static_cast<int>(std::lround(1.2 / dt));
    double peak = 0.0;
    for (int k = 1; k <= n; ++k) {
      ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
      in.q = out.q_cmd;
      const double t = k * dt;
      const double ph = std::fmod(t, 0.4) / 0.4;
      const double tri = ph < 0.25 ? 4 * ph : (ph < 0.75 ? 2 - 4 * ph : 4 * ph - 4);
      ASSERT_NEAR(out.trDel.translation().x(), 0.002 * tri, 1e-7) << "t=" << t;
      peak = std::max(peak, std::abs(out.trDel.translation().x()));
    }
    EXPECT_NEAR(peak, 0.002, 1e-9);  // reached at t = 0.1 s, 0.5 s, 0.9 s
  }
}

TEST(Dither, SineAndSquareWaves) {
  EXPECT_NEAR(ditherWaveValue(DitherWave::kSine, 0.25), 1.0, 1e-15);
  EXPECT_NEAR(ditherWaveValue(DitherWave::kSine, 0.75), -1.0, 1e-15);
  EXPECT_EQ(ditherWaveValue(DitherWave::kSquare, 0.1), 1.0);
  EXPECT_EQ(ditherWaveValue(DitherWave::kSquare, 0.6), -1.0);
  EXPECT_EQ(ditherWaveValue(DitherWave::kTriangle, 0.5), 0.0);
  EXPECT_EQ(ditherWaveValue(DitherWave::kTriangle, 1.25), 1.0);  // wraps
  DitherParams d;
  d.ditherWave = DitherWave::kSquare;
  d.ditherMag(1) = 0.001;
  d.ditherPeriod(1) = 0.2;
  EXPECT_NEAR(ditherStep(d, 0.0, 0.01)(1), 0.001, 1e-15);    // first jump +mag
  EXPECT_NEAR(ditherStep(d, 0.09, 0.10)(1), -0.002, 1e-15);  // half period: 2 mag down
  EXPECT_NEAR(ditherStep(d, 0.03, 0.04)(1), 0.0, 1e-15);
}

TEST(Springs, TranslationDecaysGeometricallyAtThePapersPeriod) {
  SpringParams sp;
  sp.selVectSp = {true, true, true, false, false, false};
  sp.springGains = Vec4(0.007, 0.007, 0.007, 0.015);  // paper's door task
  sp.maxSpringVel = Vec4(1.0, 1.0, 1.0, 1.0);
  const Vec4 rate(-std::log(1 - 0.007) / 0.01, -std::log(1 - 0.007) / 0.01,
                  -std::log(1 - 0.007) / 0.01, -std::log(1 - 0.015) / 0.01);
  const Vec4 frac = springFractions(rate, 0.01);
  Transform del = trans(0.01, -0.02, 0.005);
  for (int k = 1; k <= 100; ++k) {
    applySprings(sp, frac, 0.01, del);
    const double f = std::pow(1 - 0.007, k);
    ASSERT_NEAR(del.translation().x(), 0.01 * f, 1e-15);
    ASSERT_NEAR(del.translation().y(), -0.02 * f, 1e-15);
  }
}

TEST(Springs, MaxSpringVelLimits) {
  SpringParams sp;
  sp.selVectSp = {true, false, false, false, false, false};
  sp.springGains = Vec4(0.5, 0, 0, 0);
  sp.maxSpringVel = Vec4(0.01, 0, 0, 0);  // 10 mm/s -> 0.1 mm per 10 ms
  Transform del = trans(0.01, 0.0, 0.0);
  applySprings(sp, springFractions(Vec4(-std::log(0.5) / 0.01, 0, 0, 0), 0.01), 0.01, del);
  EXPECT_NEAR(del.translation().x(), 0.0099, 1e-15);
}

TEST(Springs, OrientationAxisRules) {
  const Mat3 r = (rotX(0.2) * rotZ(0.5)).linear();
  // all three: equivalent angle
  EXPECT_NEAR(springAngle({0, 0, 0, 1, 1, 1}, r).theta, equivalentAxisAngle(r).angle, 1e-15);
  // none
  EXPECT_EQ(springAngle({1, 1, 1, 0, 0, 0}, r).theta, 0.0);
  // one (z): angle between NOM z and trDel's z = 0.2 (rotZ leaves z, rotX tilts it by 0.2)
  const SpringAngle z = springAngle({0, 0, 0, 0, 0, 1}, r);
  EXPECT_NEAR(z.theta, 0.2, 1e-12);
  EXPECT_LT((Eigen::AngleAxisd(z.theta, z.axis) * Vec3::UnitZ() - r.col(2)).norm(), 1e-12);
  // Applying the one-axis spring re-aligns z geometrically and leaves rotation about z free.
  SpringParams sp;
  sp.selVectSp = {false, false, false, false, false, true};
  sp.springGains = Vec4(0, 0, 0, 0.1);
  sp.maxSpringVel = Vec4(0, 0, 0, 10.0);
  Transform del = Transform::Identity();
  del.linear() = r;
  const Vec4 frac = springFractions(Vec4(0, 0, 0, -std::log(0.9) / 0.01), 0.01);
  for (int k = 1; k <= 20; ++k) {
    applySprings(sp, frac, 0.01, del);
    ASSERT_NEAR(springAngle(sp.selVectSp, del.linear()).theta, 0.2 * std::pow(0.9, k), 1e-12);
  }
  // two (x, y): the rotation vector projected on x and y.
  const Mat3 r2 = rotationFromVector(Vec3(0.1, -0.2, 0.3));
  const SpringAngle two = springAngle({0, 0, 0, 1, 1, 0}, r2);
  EXPECT_NEAR(two.theta, std::hypot(0.1, 0.2), 1e-12);
  EXPECT_NEAR(two.axis.z(), 0.0, 1e-15);
}

TEST(Springs, DecayInTheLoopAfterForceControlPushed) {
  // Force control pushes 30 samples, then contact is lost (reading = setpoint): springs alone.
  GcmscParams p = quietParams(5.0);
  p.fusion.force = true;
  p.fusion.springs = true;
  p.force.selVectFc = {false, false, true, false, false, false};
  p.force.forceSetpoints(2) = 10.0;
  p.force.forceGains << 2e-5, 2e-5, 2e-5, 1e-4, 1e-4, 1e-4;
  p.force.maxForceVel << 0.03, 0.03, 0.03, 0.1, 0.1, 0.1;
  p.springs.selVectSp = {true, true, true, false, false, false};
  p.springs.springGains = Vec4(0.01, 0.01, 0.01, 0.0);
  p.springs.maxSpringVel = Vec4(0.1, 0.1, 0.1, 0.0);
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscInputs in = inputsAt(nominalQ());
  GcmscOutputs out;
  double z = 0.0;
  for (int k = 0; k < 30; ++k) {
    ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
    in.q = out.q_cmd;
    z = (z + 2e-4) * 0.99;  // force step, then the spring (eq. 8 after the sensors)
    ASSERT_NEAR(out.trDel.translation().z(), z, 1e-12);
  }
  in.wrench(2) = 10.0;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
    in.q = out.q_cmd;
    z *= 0.99;
    ASSERT_NEAR(out.trDel.translation().z(), z, 1e-12);
  }
}

TEST(HandController, JacobianMatchesFiniteDifferences) {
  const ArmModel<6> hc = handControllerModel();
  const JointVec<6> h = handControllerHome();
  Transform grip;
  Jacobian<6> j;
  handControllerKinematics(hc, h, grip, j);
  EXPECT_LT((grip.matrix() - forwardKinematics(hc, h).matrix()).cwiseAbs().maxCoeff(), 1e-14);
  for (int i = 0; i < 6; ++i) {
    JointVec<6> hp = h, hm = h;
    hp(i) += 1e-6;
    hm(i) -= 1e-6;
    const Transform a = forwardKinematics(hc, hp), b = forwardKinematics(hc, hm);
    const Vec3 v = (a.translation() - b.translation()) / 2e-6;
    const Vec3 w = rotationVector(a.linear() * b.linear().transpose()) / 2e-6;
    EXPECT_LT((v - j.block<3, 1>(0, i)).norm(), 1e-7) << i;
    EXPECT_LT((w - j.block<3, 1>(3, i)).norm(), 1e-7) << i;
  }
  // Away from singularity at home.
  EXPECT_GT(std::abs(j.determinant()), 1e-4);
}

GcmscParams teleParams(TeleMode mode) {
  GcmscParams p = quietParams(5.0);
  p.fusion.teleop = true;
  p.teleop.teleMode = mode;
  p.teleop.selVectTp = {true, true, true, true, true, true};
  p.teleop.teleGains = Vec6::Ones();
  p.teleop.maxTelVel << 1.0, 1.0, 1.0, 3.0, 3.0, 3.0;
  return p;
}

// The hand controller's end button: a teleoperating primitive stops with its own code in the
// cycle that reads it, holding the last setpoint; without teleoperation the input is ignored.
TEST(Teleoperation, OperatorEndStopsATeleoperatingPrimitiveWithItsOwnCode) {
  const GcmscParams p = teleParams(TeleMode::kTool);
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscInputs in = inputsAt(nominalQ());
  in.hand = handControllerHome();
  GcmscOutputs out;
  JointVec<6> dh;
  dh << 0.0, 0.0, 0.0, 0.0, 0.0, 2e-3;
  for (int k = 1; k <= 4; ++k) {
    ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
    in.q = out.q_cmd;
    in.hand += dh;
  }
  const JointVec<6> held = out.q_cmd;
  in.operator_end = true;
  EXPECT_EQ(g.step(in, out), GcmscResult::kOperatorEnd);
  EXPECT_EQ(g.status().segment, GcmscSegment::kStopped);
  EXPECT_EQ(g.status().cycle, 4u);
  EXPECT_TRUE(out.q_cmd.isApprox(held));
  EXPECT_STREQ(toString(g.result()), "operator_end");

  GcmscParams quiet = quietParams(5.0);
  Gcmsc h{puma560::model()};
  ASSERT_TRUE(h.start(quiet, nominalQ()).ok());
  GcmscInputs qin = inputsAt(nominalQ());
  qin.operator_end = true;
  EXPECT_EQ(h.step(qin, out), GcmscResult::kRunning);
}

// Tool mode: a hand-controller increment moves TN (= NOM = TELEOP here) in its own axes by the
// grip's motion in grip axes.
TEST(Teleoperation, ToolModeMovesTheToolAsTheGripMoves) {
  const GcmscParams p = teleParams(TeleMode::kTool);
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscInputs in = inputsAt(nominalQ());
  in.hand = handControllerHome();
  GcmscOutputs out;
  ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);  // first sample: reference only
  EXPECT_LT(out.trDel.translation().norm(), 1e-15);
  JointVec<6> dh;
  dh << 1e-4, -2e-4, 1.5e-4, 0.0, 1e-4, 2e-4;
  Transform grip;
  Jacobian<6> j;  // the primitive uses the Jacobian at the new sample
  handControllerKinematics(handControllerModel(), in.hand + dh, grip, j);
  Vec6 d_base = j * dh;
  Vec6 d_grip;
  d_grip << grip.linear().transpose() * d_base.head<3>(),
      grip.linear().transpose() * d_base.tail<3>();
  const Transform tn0 = out.trTn;
  in.q = out.q_cmd;
  in.hand += dh;
  ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
  const Vec3 moved = tn0.linear().transpose() * (out.trTn.translation() - tn0.translation());
  // Exact to first order: the merged perturbation is integrated as one differential transform,
  // so the error is of the order |rotation| * |translation| of the increment (~1e-9 here).
  EXPECT_LT((moved - d_grip.head<3>()).norm(), 1e-3 * d_grip.head<3>().norm());
  EXPECT_GT(d_grip.head<3>().norm(), 1e-6);
  const Vec3 turned = rotationVector(tn0.linear().transpose() * out.trTn.linear());
  EXPECT_LT((turned - d_grip.tail<3>()).norm(), 1e-3 * d_grip.tail<3>().norm());
}

TEST(Teleoperation, WorldAndCameraModesAndSelection) {
  for (TeleMode mode : {TeleMode::kWorld, TeleMode::kCamera}) {
    GcmscParams p = teleParams(mode);
    p.teleop.selVectTp = {true, true, true, false, false, false};  // translations only
    p.teleop.teleGains << 0.5, 0.5, 0.5, 1, 1, 1;
    p.teleop.trCamera = rotZ(kPi / 2);                     // operator looks with view x = world y
    p.teleop.trTeleop = trans(0.0, 0.0, 0.1) * rotX(0.3);  // TELEOP offset and tilted
    Gcmsc g{puma560::model()};
    ASSERT_TRUE(g.start(p, nominalQ()).ok());
    GcmscInputs in = inputsAt(nominalQ());
    in.hand = handControllerHome();
    GcmscOutputs out;
    ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
    JointVec<6> dh;
    dh << 2e-3, 1e-3, -1e-3, 0.0, 0.0, 0.0;
    Transform grip;
    Jacobian<6> j;
    handControllerKinematics(handControllerModel(), in.hand + dh, grip, j);
    Vec3 v = (j * dh).head<3>();  // grip translation in HC-BASE axes
    if (mode == TeleMode::kCamera) v = p.teleop.trCamera.linear() * v;
    const Transform teleop0 = out.trTn * p.teleop.trTeleop;
    in.q = out.q_cmd;
    in.hand += dh;
    ASSERT_EQ(g.step(in, out), GcmscResult::kRunning);
    const Transform teleop1 = out.trTn * p.teleop.trTeleop;
    // TELEOP origin moves by 0.5 v in WORLD (trBase = I), without turning.
    EXPECT_LT((teleop1.translation() - teleop0.translation() - 0.5 * v).norm(), 1e-9);
    EXPECT_LT(rotationVector(teleop0.linear().transpose() * teleop1.linear()).norm(), 1e-9);
  }
}

TEST(Teleoperation, MaxTelVelLimits) {
  GcmscParams p = teleParams(TeleMode::kWorld);
  p.teleop.maxTelVel << 0.01, 0.01, 0.01, 0.1, 0.1, 0.1;  // 0.1 mm per sample
  Transform grip;
  Jacobian<6> j;
  handControllerKinematics(handControllerModel(), handControllerHome(), grip, j);
  JointVec<6> dh = JointVec<6>::Zero();
  dh(0) = 0.05;  // large yaw step
  const Vec6 d = teleopStep(p.teleop, j, grip.linear(), Mat3::Identity(), dh, 0.01);
  EXPECT_LE(d.head<3>().cwiseAbs().maxCoeff(), 1e-4 + 1e-15);
  EXPECT_NEAR(d.head<3>().cwiseAbs().maxCoeff(), 1e-4, 1e-15);
}

TEST(ForceReflection, JacobianTransposeScaledAndLimited) {
  TeleopParams tp;
  tp.teleMode = TeleMode::kWorld;
  tp.reflectGains = Vec6::Constant(0.1);
  tp.maxReflectTorque = Vec6::Constant(100.0);
  Transform grip;
  Jacobian<6> j;
  handControllerKinematics(handControllerModel(), handControllerHome(), grip, j);
  Vec6 w = Vec6::Zero();
  w(2) = -20.0;  // environment pushes the tool down 20 N
  const JointVec<6> tau =
      forceReflection(tp, j, grip.linear(), Mat3::Identity(), Transform::Identity(), w);
  Vec6 w_hc = Vec6::Zero();
  w_hc(2) = -2.0;
  EXPECT_LT((tau - j.transpose() * w_hc).norm(), 1e-12);
  tp.maxReflectTorque = Vec6::Constant(0.05);
  const JointVec<6> lim =
      forceReflection(tp, j, grip.linear(), Mat3::Identity(), Transform::Identity(), w);
  EXPECT_LE(lim.cwiseAbs().maxCoeff(), 0.05);
  EXPECT_GT(tau.cwiseAbs().maxCoeff(), 0.05);  // so the limit did act
}

// Joint sensor, eq. 7: a joint inside its zone near q_max is pushed by K/(q - q_max) per 10 ms.
TEST(JointSensor, JointLimitPushAndMonitorDistance) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> q = nominalQ();
  q(4) = arm.dh[4].q_max - 0.05;  // 50 mm-rad from wrist-pitch limit
  JointSensorParams jp;
  jp.jointSensorGain = Vec6::Constant(1e-5);
  jp.jointSensorZone = Vec6::Constant(0.1);
  jp.maxJointSensorVel = Vec6::Constant(1.0);
  jp.singularities = false;
  const Jacobian<6> jac = jacobian(arm, q);
  const Transform tn = forwardKinematics(arm, q);
  JointSensorOut out;
  Vec6 jsl = Vec6::Constant(0.06);
  jointSensor(jp, jp.jointSensorGain / 0.01, jsl, arm, q, jac, tn.linear(), Transform::Identity(),
              0.01, true, out);
  EXPECT_NEAR(out.dtheta(4), 1e-5 / (-0.05), 1e-15);
  EXPECT_EQ(out.dtheta(0), 0.0);
  EXPECT_EQ(out.nearest.joint, 4);
  EXPECT_NEAR(out.nearest.distance, 0.05, 1e-12);
  EXPECT_NEAR(out.nearest.ratio, 0.06 / 0.05, 1e-12);
  // In the loop the commanded joint moves away from the limit by about that much.
  GcmscParams p = quietParams(1.0);
  p.fusion.jointSensor = true;
  p.jointSensor = jp;
  Gcmsc g{arm};
  ASSERT_TRUE(g.start(p, q).ok());
  GcmscInputs in = inputsAt(q);
  GcmscOutputs o;
  ASSERT_EQ(g.step(in, o), GcmscResult::kRunning);
  EXPECT_NEAR(o.q_cmd(4) - q(4), -2e-4, 1e-8);
  EXPECT_LT((o.q_cmd - q).cwiseAbs().head<4>().maxCoeff(), 1e-8);
}

// Paper IV.E: "Joint angle perturbations for all the joints are computed" with eq. 7, "where
// ... theta_limit is the limit that the joint is approaching, either as a joint limit or
// singularity". With no zone and no rate limit (the defaults) every joint is pushed away from
// its nearest limit by K / (theta_actual - theta_limit).
TEST(JointSensor, PaperLawActsOnEveryJointFromItsNearestLimit) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> q = nominalQ();
  q(4) = 0.3;            // wrist pitch: the singularity q5 = 0 is nearer than either joint limit
  JointSensorParams jp;  // jointSensorZone, maxJointSensorVel: 0 (extensions off)
  jp.jointSensorGain = Vec6::Constant(1e-6);
  jp.singularities = true;
  JointSensorOut out;
  jointSensor(jp, jp.jointSensorGain / 0.01, Vec6::Zero(), arm, q, jacobian(arm, q),
              forwardKinematics(arm, q).linear(), Transform::Identity(), 0.01, true, out);
  double wrist_limit = 0.0;
  bool wrist_found = false;
  const auto approaches = puma560::singularApproaches(q);
  for (int i = 0; i < 6; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    double limit = q(i) - l.q_min <= l.q_max - q(i) ? l.q_min : l.q_max;
    for (const auto& a : approaches) {
      if (a.joint == i && a.distance < std::abs(q(i) - limit)) limit = a.theta_limit;
    }
    if (i == 4) {
      wrist_limit = limit;
      wrist_found = true;
    }
    EXPECT_NE(out.dtheta(i), 0.0) << i;  // all the joints
    EXPECT_NEAR(out.dtheta(i), 1e-6 / (q(i) - limit), 1e-15) << i;
  }
  ASSERT_TRUE(wrist_found);
  EXPECT_NEAR(wrist_limit, 0.0, 1e-12);  // the singularity, not a joint limit
  EXPECT_GT(out.dtheta(4), 0.0);         // away from it
  // Without singularities the wrist's nearest limit is a joint limit.
  jp.singularities = false;
  jointSensor(jp, jp.jointSensorGain / 0.01, Vec6::Zero(), arm, q, jacobian(arm, q),
              forwardKinematics(arm, q).linear(), Transform::Identity(), 0.01, true, out);
  const DhLink& w = arm.dh[4];
  const double lim4 = q(4) - w.q_min <= w.q_max - q(4) ? w.q_min : w.q_max;
  EXPECT_NEAR(out.dtheta(4), 1e-6 / (q(4) - lim4), 1e-15);
}

// The extensions: a zone confines the law to the neighbourhood of a limit; a rate limit caps it.
TEST(JointSensor, ZoneAndRateLimitAreExtensions) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> q = nominalQ();
  q(4) = arm.dh[4].q_max - 0.05;
  JointSensorParams jp;
  jp.jointSensorGain = Vec6::Constant(1e-5);
  jp.singularities = false;
  jp.maxJointSensorVel = Vec6::Constant(0.01);  // 1e-4 rad per 10 ms
  JointSensorOut out;
  jointSensor(jp, jp.jointSensorGain / 0.01, Vec6::Zero(), arm, q, jacobian(arm, q),
              forwardKinematics(arm, q).linear(), Transform::Identity(), 0.01, true, out);
  EXPECT_NEAR(out.dtheta(4), -1e-4, 1e-15);  // 2e-4 uncapped
  EXPECT_NE(out.dtheta(0), 0.0);             // no zone: every joint
  jp.jointSensorZone = Vec6::Constant(0.1);
  jointSensor(jp, jp.jointSensorGain / 0.01, Vec6::Zero(), arm, q, jacobian(arm, q),
              forwardKinematics(arm, q).linear(), Transform::Identity(), 0.01, true, out);
  EXPECT_NEAR(out.dtheta(4), -1e-4, 1e-15);
  EXPECT_EQ(out.dtheta(0), 0.0);  // joint 1 is not within 0.1 rad of a limit
}

TEST(JointSensor, SingularityPush) {
  const ArmModel<6> arm = puma560::model();
  JointVec<6> q = nominalQ();
  q(4) = 0.02;  // wrist near q5 = 0
  JointSensorParams jp;
  jp.jointSensorGain = Vec6::Constant(1e-6);
  jp.jointSensorZone = Vec6::Constant(0.05);
  jp.maxJointSensorVel = Vec6::Constant(1.0);
  jp.singularities = true;
  JointSensorOut out;
  jointSensor(jp, jp.jointSensorGain / 0.01, Vec6::Zero(), arm, q, jacobian(arm, q),
              forwardKinematics(arm, q).linear(), Transform::Identity(), 0.01, true, out);
  const auto a = puma560::singularApproaches(q)[0];
  EXPECT_NEAR(out.dtheta(a.joint), 1e-6 / (q(a.joint) - a.theta_limit), 1e-15);
  EXPECT_GT(out.dtheta(4), 0.0);  // away from q5 = 0
}

}  // namespace
}  // namespace gcmsc

namespace gcmsc {
namespace {

TEST(KinematicsCache, MatchesForwardKinematicsAllAndJacobian) {
  const ArmModel<6> arm = puma560::model();
  const DhCache c(arm);
  JointVec<6> q;
  q << 0.3, -0.2, 0.5, 1.1, -0.7, 2.0;
  std::array<Transform, 7> a;
  std::array<Transform, 7> b;
  c.forwardAll(q, a);
  forwardKinematicsAll(arm, q, b);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_LT((a[i].matrix() - b[i].matrix()).cwiseAbs().maxCoeff(), 1e-14) << i;
  }
  Jacobian<6> j;
  const Vec3 tool(0.01, 0.02, 0.1);
  jacobianFromFrames(a, tool, j);
  EXPECT_LT((j - jacobian(arm, q, tool)).cwiseAbs().maxCoeff(), 1e-14);
}

}  // namespace
}  // namespace gcmsc
