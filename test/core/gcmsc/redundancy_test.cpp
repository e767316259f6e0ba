// The primitive over a general arm (GcmscT<GeneralArm<N>>) and the null-space motion of a
// redundant one (RedundancyParams): the PUMA through the general interface follows the
// closed-form primitive; on the 7-DOF iiwa the null-space motion leaves the commanded and the
// reached TN pose as they are (per step, to 1e-9 m and 1e-9 rad) while the joint margins grow;
// the arm-angle joint goes to its setpoint; bad redundancy parameters are rejected before
// motion; a step allocates nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/arm/iiwa14.hpp"
#include "core/geometry/geometry.hpp"
#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using Iiwa = GcmscT<GeneralArm<7>>;
using P7 = GcmscParamsT<7>;

/// The iiwa's home with the wrist bent (q6 = 60 deg): at home itself joints 5 and 7 are
/// collinear and the null space is only their counter-rotation.
JointVec<7> bentQ() {
  JointVec<7> q = iiwa14::homeQ();
  q(5) = 60.0 * iiwa14::kDeg;
  return q;
}

/// bentQ with joint 1 (index 0) 15 deg from its limit: the elbow's self-motion turns it.
JointVec<7> nearLimitsQ() {
  JointVec<7> q = bentQ();
  q(0) = 155.0 * iiwa14::kDeg;
  return q;
}

/// Smallest distance of any joint to its nearer limit [rad].
double margin(const ArmModel<7>& arm, const JointVec<7>& q) {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 7; ++i) {
    const DhLink& l = arm.dh[static_cast<std::size_t>(i)];
    m = std::min({m, q(i) - l.q_min, l.q_max - q(i)});
  }
  return m;
}

/// A relative straight-line move of NOM (= TN) by d [m] in `time` s at 10 ms.
P7 moveParams(const Vec3& d, double time) {
  P7 p;
  p.system.cartesianPeriod = 0.01;
  p.fusion.trajectory = true;
  p.trajectory.destIsRelative = true;
  p.trajectory.trTnDest = trans(d.x(), d.y(), d.z());
  p.trajectory.timeVelSel = TimeVelSel::kTime;
  p.trajectory.timeVelVal = time;
  p.trajectory.accTime = 0.2 * time;
  p.monitor.endTime = 0.1;
  return p;
}

/// Null-space joint-limit avoidance with the joint sensor's eq. 7 law (its Cartesian motion off).
P7 withNullSpace(P7 p) {
  p.redundancy.nullSpace = true;
  p.jointSensor.jointSensorGain = JointVec<7>::Constant(3e-3);
  p.jointSensor.singularities = false;
  p.redundancy.maxNullSpaceVel = 0.5;
  return p;
}

struct RunLog {
  std::vector<Transform> tn_cmd;      // commanded TN per step
  std::vector<Transform> tn_reached;  // FK of the setpoint per step
  std::vector<JointVec<7>> q;
  GcmscResult result = GcmscResult::kIdle;
};

/// Perfect servo: the measured joints are the last setpoint.
RunLog run(const P7& p, const JointVec<7>& q0, int max_steps = 400) {
  const ArmModel<7> arm = iiwa14::model();
  Iiwa g(arm);
  RunLog r;
  const ValidationError e = g.start(p, q0);
  EXPECT_TRUE(e.ok()) << toString(e.field) << " " << toString(e.reason);
  Iiwa::Inputs in;
  in.q = q0;
  Iiwa::Outputs out;
  for (int k = 0; k < max_steps; ++k) {
    r.result = g.step(in, out);
    if (r.result != GcmscResult::kRunning) break;
    r.tn_cmd.push_back(out.trTn);
    r.tn_reached.push_back(forwardKinematics(arm, out.q_cmd) * p.system.trTool);
    r.q.push_back(out.q_cmd);
    in.q = out.q_cmd;
  }
  return r;
}

double posDiff(const Transform& a, const Transform& b) {
  return (a.translation() - b.translation()).norm();
}
double rotDiff(const Transform& a, const Transform& b) {
  return rotationVector(a.linear() * b.linear().transpose()).norm();
}

TEST(Redundancy, NullSpaceKeepsTheTnPoseAndGrowsTheMargins) {
  const ArmModel<7> arm = iiwa14::model();
  const JointVec<7> q0 = nearLimitsQ();
  const P7 plain = moveParams(Vec3(0.05, -0.03, 0.02), 2.0);
  const RunLog a = run(plain, q0);
  const RunLog b = run(withNullSpace(plain), q0);
  EXPECT_EQ(a.result, GcmscResult::kEndTime);
  EXPECT_EQ(b.result, GcmscResult::kEndTime);
  ASSERT_EQ(a.q.size(), b.q.size());
  ASSERT_GT(a.q.size(), 150u);
  double worst_p = 0.0, worst_r = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < a.q.size(); ++k) {
    // The ring equation does not see the joints: the commanded TN is the same bit for bit.
    EXPECT_EQ(a.tn_cmd[k].matrix(), b.tn_cmd[k].matrix()) << k;
    // Each reaches it to the IK tolerance, so the two reached poses agree.
    worst_p = std::max(worst_p, posDiff(a.tn_reached[k], b.tn_reached[k]));
    worst_r = std::max(worst_r, rotDiff(a.tn_reached[k], b.tn_reached[k]));
    EXPECT_LT(posDiff(b.tn_reached[k], b.tn_cmd[k]), 1e-9) << k;
    moved = std::max(moved, (a.q[k] - b.q[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  // The joints did move differently: the joint that starts nearest its limit (joint 1, 15 deg
  // from it) gains margin, and the smallest margin of all joints is no smaller.
  EXPECT_GT(moved, 0.05);
  const auto near0 = [&](const JointVec<7>& q) { return arm.dh[0].q_max - q(0); };
  EXPECT_GT(near0(b.q.back()), near0(a.q.back()) + 0.1);
  EXPECT_GT(near0(b.q.back()), near0(q0) + 0.1);
  const double m0 = margin(arm, q0);
  const double ma = margin(arm, a.q.back());
  const double mb = margin(arm, b.q.back());
  EXPECT_GE(mb, ma);
  std::printf(
      "joint 1 margin [deg]: start %.2f, end without null space %.2f, with %.2f; "
      "smallest margin: start %.2f, without %.2f, with %.2f\n",
      near0(q0) / iiwa14::kDeg, near0(a.q.back()) / iiwa14::kDeg, near0(b.q.back()) / iiwa14::kDeg,
      m0 / iiwa14::kDeg, ma / iiwa14::kDeg, mb / iiwa14::kDeg);
}

TEST(Redundancy, ArmAngleJointGoesToItsSetpoint) {
  const JointVec<7> q0 = bentQ();
  P7 p = moveParams(Vec3(0.0, 0.0, 0.0), 3.0);
  p.redundancy.nullSpace = true;
  p.redundancy.armAngleJoint = 2;
  p.redundancy.armAngleSetpoint = 0.4;
  p.redundancy.armAngleGain = 5.0;
  const RunLog r = run(p, q0);
  ASSERT_FALSE(r.q.empty());
  EXPECT_NEAR(r.q.back()(2), 0.4, 0.01);
  for (std::size_t k = 0; k < r.q.size(); ++k) {
    EXPECT_LT(posDiff(r.tn_reached[k], r.tn_cmd[k]), 1e-9);
    EXPECT_LT(rotDiff(r.tn_reached[k], r.tn_cmd[k]), 1e-9);
  }
  // The start pose is held: the whole motion was self-motion.
  EXPECT_LT(posDiff(r.tn_reached.back(), forwardKinematics(iiwa14::model(), q0)), 1e-9);
  // maxNullSpaceVel bounds every joint's step.
  JointVec<7> prev = q0;
  for (const JointVec<7>& q : r.q) {
    EXPECT_LE((q - prev).cwiseAbs().maxCoeff(), p.redundancy.maxNullSpaceVel * 0.01 + 1e-9);
    prev = q;
  }
}

TEST(Redundancy, InvalidParametersAreRejectedBeforeMotion) {
  // A 6-joint arm has no null space.
  GcmscParams p6 = test::quietParams();
  p6.redundancy.nullSpace = true;
  ValidationError e = validate(p6);
  EXPECT_EQ(e.field, ParamField::kNullSpace);
  EXPECT_EQ(e.reason, ParamReason::kNotRedundant);
  Gcmsc puma(puma560::model());
  EXPECT_FALSE(puma.start(p6, test::nominalQ()).ok());
  EXPECT_FALSE(puma.running());

  struct Case {
    void (*edit)(P7&);
    ParamField field;
    ParamReason reason;
  };
  const Case cases[] = {
      {[](P7& p) { p.redundancy.armAngleJoint = 7; }, ParamField::kArmAngleJoint,
       ParamReason::kOutOfRange},
      {[](P7& p) { p.redundancy.armAngleJoint = -2; }, ParamField::kArmAngleJoint,
       ParamReason::kOutOfRange},
      {[](P7& p) { p.redundancy.armAngleSetpoint = std::nan(""); }, ParamField::kArmAngleSetpoint,
       ParamReason::kNotFinite},
      {[](P7& p) { p.redundancy.armAngleGain = -1.0; }, ParamField::kArmAngleGain,
       ParamReason::kNegative},
      {[](P7& p) { p.redundancy.armAngleJoint = 2; }, ParamField::kArmAngleGain,
       ParamReason::kSelectedZeroGain},
      {[](P7& p) { p.redundancy.maxNullSpaceVel = 0.0; }, ParamField::kMaxNullSpaceVel,
       ParamReason::kSelectedZeroGain},
      {[](P7& p) { p.redundancy.maxNullSpaceVel = 4.0; }, ParamField::kMaxNullSpaceVel,
       ParamReason::kOutOfRange},
      {[](P7& p) { p.jointSensor.jointSensorGain(6) = -1.0; }, ParamField::kJointSensorGain,
       ParamReason::kNegative},
      {[](P7& p) { p.monitor.jSafetyLimit(6) = 2.0; }, ParamField::kJSafetyLimit,
       ParamReason::kOutOfRange},
  };
  for (const Case& c : cases) {
    P7 p = moveParams(Vec3(0.01, 0.0, 0.0), 1.0);
    p.redundancy.nullSpace = true;
    c.edit(p);
    e = validate(p);
    EXPECT_EQ(e.field, c.field) << toString(e.field);
    EXPECT_EQ(e.reason, c.reason) << toString(e.reason);
    Iiwa g(iiwa14::model());
    EXPECT_FALSE(g.start(p, iiwa14::homeQ()).ok());
    EXPECT_FALSE(g.running());
  }
  // The setpoint outside the joint's limits: start() names it, with the joint.
  P7 p = moveParams(Vec3(0.01, 0.0, 0.0), 1.0);
  p.redundancy.nullSpace = true;
  p.redundancy.armAngleJoint = 3;
  p.redundancy.armAngleGain = 1.0;
  p.redundancy.armAngleSetpoint = 2.5;  // joint 4: +-120 deg
  EXPECT_TRUE(validate(p).ok());
  Iiwa g(iiwa14::model());
  e = g.start(p, iiwa14::homeQ());
  EXPECT_EQ(e.field, ParamField::kArmAngleSetpoint);
  EXPECT_EQ(e.reason, ParamReason::kOutsideJointLimits);
  EXPECT_EQ(e.index, 3);
  EXPECT_FALSE(g.running());
}

// The PUMA through GeneralArm<6> (DLS IK, manipulability) follows the closed-form primitive
// to the DLS tolerance on a trajectory with the joint sensor's Cartesian motion off.
TEST(GeneralArm, PumaThroughTheGeneralInterfaceFollowsTheClosedForm) {
  GcmscParams p = test::quietParams(1.5);
  p.fusion.trajectory = true;
  p.trajectory.trTnDest = trans(0.04, 0.03, -0.05) * rotX(0.2);
  p.monitor.endTime = 0.1;
  Gcmsc a(puma560::model());
  GcmscT<GeneralArm<6>> b(puma560::model());
  ASSERT_TRUE(a.start(p, test::nominalQ()).ok());
  ASSERT_TRUE(b.start(p, test::nominalQ()).ok());
  GcmscInputs ia = test::inputsAt(test::nominalQ());
  GcmscInputs ib = ia;
  GcmscOutputs oa, ob;
  int steps = 0;
  double worst = 0.0;
  while (a.step(ia, oa) == GcmscResult::kRunning) {
    ASSERT_EQ(b.step(ib, ob), GcmscResult::kRunning) << steps;
    worst = std::max(worst, (oa.q_cmd - ob.q_cmd).cwiseAbs().maxCoeff());
    ia.q = oa.q_cmd;
    ib.q = ob.q_cmd;
    ++steps;
  }
  EXPECT_EQ(b.step(ib, ob), a.result());
  EXPECT_GT(steps, 100);
  EXPECT_LT(worst, 1e-9);
}

// One step of the 7-DOF primitive with the null space, the joint sensor (singularities from
// the manipulability) and its monitor on allocates nothing (Eigen's runtime check).
TEST(Redundancy, StepAllocatesNothing) {
  P7 p = withNullSpace(moveParams(Vec3(0.02, 0.0, 0.0), 1.0));
  p.jointSensor.singularities = true;
  p.fusion.jointSensor = true;
  p.monitor.jSafetyMonitor = true;
  p.monitor.jSafetyLimit = JointVec<7>::Constant(0.01);
  p.redundancy.armAngleJoint = 2;
  p.redundancy.armAngleGain = 1.0;
  Iiwa g(iiwa14::model());
  ASSERT_TRUE(g.start(p, nearLimitsQ()).ok());
  Iiwa::Inputs in;
  in.q = nearLimitsQ();
  Iiwa::Outputs out;
  Eigen::internal::set_is_malloc_allowed(false);
  int ran = 0;
  for (int k = 0; k < 20; ++k) {
    if (g.step(in, out) != GcmscResult::kRunning) break;
    in.q = out.q_cmd;
    ++ran;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(ran, 20);
  EXPECT_TRUE(out.q_cmd.allFinite());
}

}  // namespace
}  // namespace gcmsc
