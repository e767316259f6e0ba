#include <gtest/gtest.h>

#include "core/gcmsc/trajectory.hpp"
#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::inputsAt;
using test::kDeg;
using test::nominalQ;

TEST(Trajectory, TrapezoidProfileHandValues) {
  TrajectoryPlan plan;
  plan.duration = 2.0;
  plan.acc = 0.5;  // cruise speed 1 / 1.5 per s
  EXPECT_DOUBLE_EQ(profile(plan, 0.0), 0.0);
  EXPECT_NEAR(profile(plan, 0.5), 0.5 * 0.5 / 1.5, 1e-15);  // end of ramp: v tau / 2
  EXPECT_NEAR(profile(plan, 1.0), 0.75 / 1.5, 1e-15);       // midpoint 0.5
  EXPECT_NEAR(profile(plan, 1.75), 1.0 - 0.5 * (0.25 * 0.25) / (1.5 * 0.5), 1e-15);
  EXPECT_DOUBLE_EQ(profile(plan, 2.0), 1.0);
  plan.acc = 0.0;
  EXPECT_NEAR(profile(plan, 0.5), 0.25, 1e-15);
}

TEST(Trajectory, DriveInterpolatesFromEq2ToIdentity) {
  const Transform init = trans(0.4, 0.1, 0.3) * rotZ(0.3);
  const Transform nom = trans(0.0, 0.0, 0.1) * rotX(0.2);
  const Transform dest = trans(0.5, 0.0, 0.2) * rotZ(0.8) * rotY(0.1);
  const Transform d0 = initialDrive(init, nom, dest);
  // eq. 1 with trDel = I at s = 0 gives trTnInit, at s = 1 trTnDest.
  TrajectoryParams tp;
  tp.timeVelVal = 1.0;
  const TrajectoryPlan plan = planTrajectory(tp, d0);
  const Transform t0 = solveRing(dest, nom, Transform::Identity(), driveTransform(plan, 0.0));
  const Transform t1 = solveRing(dest, nom, Transform::Identity(), driveTransform(plan, 1.0));
  EXPECT_LT((t0.matrix() - init.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t1.matrix() - dest.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  // Halfway: half the translation and half the angle about the fixed axis.
  const Transform half = driveTransform(plan, 0.5);
  EXPECT_LT((half.translation() - 0.5 * d0.translation()).norm(), 1e-12);
  EXPECT_NEAR(equivalentAxisAngle(half.linear()).angle, 0.5 * plan.angle, 1e-12);
}

TEST(Trajectory, VelocityModeDuration) {
  TrajectoryParams tp;
  tp.timeVelSel = TimeVelSel::kVelocity;
  tp.timeVelVal = 0.05;    // 50 mm/s
  tp.timeVelAngVal = 0.1;  // rad/s
  tp.accTime = 0.2;
  const TrajectoryPlan a = planTrajectory(tp, trans(0.1, 0.0, 0.0));  // 2 s + ramp
  EXPECT_NEAR(a.duration, 2.2, 1e-12);
  const TrajectoryPlan b = planTrajectory(tp, Transform(rotZ(0.5)));  // 5 s + ramp
  EXPECT_NEAR(b.duration, 5.2, 1e-12);
}

// Relative destination: rotate NOM 30 deg about its z (the paper's door), NOM offset from TN.
TEST(Trajectory, RelativeMotionOfNomEndsThereAndSegmentsFollow) {
  GcmscParams p;
  p.trajectory.trNom = trans(0.0, 0.0, 0.1);
  p.trajectory.trTnDest = rotZ(30 * kDeg);
  p.trajectory.destIsRelative = true;
  p.trajectory.timeVelVal = 0.5;
  p.trajectory.accTime = 0.1;
  p.monitor.endTime = 0.3;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  const Transform tn0 = forwardKinematics(puma560::model(), nominalQ());
  GcmscInputs in = inputsAt(nominalQ());
  GcmscOutputs out;
  int k = 0;
  GcmscResult r = GcmscResult::kRunning;
  int last_nominal = 0;  // the last cycle reporting the nominal segment
  int first_ending = 0;  // the first cycle reporting the ending segment
  while (r == GcmscResult::kRunning && k < 1000) {
    r = g.step(in, out);
    in.q = out.q_cmd;
    ++k;
    if (out.segment == GcmscSegment::kNominal) last_nominal = k;
    if (out.segment == GcmscSegment::kEnding && first_ending == 0) first_ending = k;
    if (k == 50) {
      // Last nominal cycle: trDrive is the identity, NOM rotated by 30 deg about its z.
      EXPECT_LT((out.trDrive.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
      const Transform expect =
          tn0 * p.trajectory.trNom * rotZ(30 * kDeg) * p.trajectory.trNom.inverse(Eigen::Isometry);
      EXPECT_LT((out.trTn.matrix() - expect.matrix()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_EQ(g.status().segment, GcmscSegment::kEnding);
    }
  }
  // 0.5 s at 10 ms: cycle 50 reaches the destination and is the ending segment's first cycle.
  EXPECT_EQ(last_nominal, 49);
  EXPECT_EQ(first_ending, 50);
  EXPECT_EQ(r, GcmscResult::kEndTime);
  EXPECT_EQ(k, 50 + 30);  // 0.3 s of ending segment at 10 ms
  EXPECT_STREQ(toString(r), "end_time");
}

TEST(Trajectory, UnreachableDestinationIsRejectedAtStart) {
  GcmscParams p;
  p.trajectory.destIsRelative = true;
  p.trajectory.trTnDest = trans(2.0, 0.0, 0.0);
  Gcmsc g{puma560::model()};
  const ValidationError e = g.start(p, nominalQ());
  EXPECT_EQ(e.field, ParamField::kTrTnDest);
  EXPECT_EQ(e.reason, ParamReason::kUnreachable);
  EXPECT_EQ(g.result(), GcmscResult::kIdle);  // nothing changed
}

}  // namespace
}  // namespace gcmsc
