// Virtual force field (paper Sec. I: "A virtual force field sensor can aid the operator during
// teleoperation to keep the robot away from joint limits and objects"): distances and gradients
// of each shape, the repulsion law, its rate limit, the safetyDistance monitor, the field in the
// loop at 10 ms and 1 ms, and the validation of obstacle sets.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/gcmsc/force_field.hpp"
#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::inputsAt;
using test::nominalQ;
using test::quietParams;

Obstacle sphere(const Vec3& c, double r) {
  Obstacle o;
  o.shape = ObstacleShape::kSphere;
  o.center = c;
  o.radius = r;
  return o;
}

Obstacle box(const Vec3& c, const Vec3& h) {
  Obstacle o;
  o.shape = ObstacleShape::kBox;
  o.center = c;
  o.halfSize = h;
  return o;
}

Obstacle plane(const Vec3& point, const Vec3& normal) {
  Obstacle o;
  o.shape = ObstacleShape::kPlane;
  o.center = point;
  o.normal = normal;
  return o;
}

TEST(FieldGeometry, SphereDistanceAndGradient) {
  const Obstacle o = sphere(Vec3(0.1, 0.0, 0.0), 0.05);
  ObstacleDistance d = obstacleDistance(o, Vec3(0.1, 0.3, 0.0));
  EXPECT_NEAR(d.distance, 0.25, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(Vec3::UnitY()));
  d = obstacleDistance(o, Vec3(0.08, 0.0, 0.0));  // inside, 2 cm from the centre
  EXPECT_NEAR(d.distance, -0.03, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(-Vec3::UnitX()));
  d = obstacleDistance(o, Vec3(0.1, 0.0, 0.0));  // at the centre: the convention +z
  EXPECT_NEAR(d.distance, -0.05, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(Vec3::UnitZ()));
}

TEST(FieldGeometry, BoxDistanceToFaceEdgeCornerAndInside) {
  const Obstacle o = box(Vec3(1.0, 0.0, 0.0), Vec3(0.1, 0.2, 0.3));
  ObstacleDistance d = obstacleDistance(o, Vec3(0.8, 0.05, -0.1));  // in front of the -x face
  EXPECT_NEAR(d.distance, 0.1, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(-Vec3::UnitX()));
  d = obstacleDistance(o, Vec3(1.4, 0.6, 0.0));  // beyond the (+x, +y) edge: 0.3, 0.4 -> 0.5
  EXPECT_NEAR(d.distance, 0.5, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(Vec3(0.6, 0.8, 0.0)));
  d = obstacleDistance(o, Vec3(0.8, -0.4, 0.5));  // beyond a corner: 0.1, 0.2, 0.2 -> 0.3
  EXPECT_NEAR(d.distance, 0.3, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(Vec3(-1.0, -2.0, 2.0) / 3.0));
  d = obstacleDistance(o, Vec3(1.0, 0.15, 0.0));  // inside, 5 cm from the +y face
  EXPECT_NEAR(d.distance, -0.05, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(Vec3::UnitY()));
}

TEST(FieldGeometry, PlaneUsesTheUnitNormalWhateverItsLength) {
  const Obstacle o = plane(Vec3(0.0, 0.0, 0.2), Vec3(0.0, 0.0, -4.0));  // free side below z 0.2
  ObstacleDistance d = obstacleDistance(o, Vec3(0.3, -1.0, 0.15));
  EXPECT_NEAR(d.distance, 0.05, 1e-15);
  EXPECT_TRUE(d.gradient.isApprox(-Vec3::UnitZ()));
  d = obstacleDistance(o, Vec3(0.0, 0.0, 0.26));  // behind the plane
  EXPECT_NEAR(d.distance, -0.06, 1e-15);
}

// The gradient is the derivative of the distance: central differences at points around each
// shape, outside and inside (away from the box's medial planes, where it is not differentiable).
TEST(FieldGeometry, GradientMatchesFiniteDifferences) {
  const Obstacle shapes[] = {sphere(Vec3(0.1, -0.2, 0.3), 0.07),
                             box(Vec3(-0.1, 0.05, 0.2), Vec3(0.05, 0.1, 0.02)),
                             plane(Vec3(0.0, 0.1, 0.0), Vec3(1.0, 2.0, -0.5))};
  const Vec3 points[] = {Vec3(0.31, -0.05, 0.42), Vec3(-0.3, 0.3, 0.35), Vec3(-0.09, 0.12, 0.205),
                         Vec3(0.15, -0.22, 0.31), Vec3(0.02, 0.5, -0.3)};
  constexpr double h = 1e-7;
  for (const Obstacle& o : shapes) {
    for (const Vec3& p : points) {
      const ObstacleDistance d = obstacleDistance(o, p);
      EXPECT_NEAR(d.gradient.norm(), 1.0, 1e-12);
      for (int k = 0; k < 3; ++k) {
        Vec3 e = Vec3::Zero();
        e(k) = h;
        const double fd =
            (obstacleDistance(o, p + e).distance - obstacleDistance(o, p - e).distance) / (2 * h);
        EXPECT_NEAR(fd, d.gradient(k), 1e-6) << toString(o.shape) << " point " << p.transpose();
      }
    }
  }
}

TEST(FieldLaw, RepulsionIsZeroAtTheInfluenceDistanceAndGrowsAsTheInverse) {
  const double rate = 1e-6 / 0.01;  // 1 mm^2 per paper-sample
  const double rho0 = 0.05;
  EXPECT_EQ(fieldSpeed(rate, 0.05, rho0), 0.0);
  EXPECT_EQ(fieldSpeed(rate, 0.2, rho0), 0.0);
  EXPECT_NEAR(fieldSpeed(rate, 0.01, rho0), 1e-4 * (100.0 - 20.0), 1e-15);  // 8 mm/s
  EXPECT_NEAR(fieldSpeed(rate, 0.005, rho0), 1e-4 * (200.0 - 20.0), 1e-15);
  EXPECT_LT(fieldSpeed(rate, 0.0499, rho0), 1e-5);  // continuous at rho0
  // Touching or inside: finite and larger than anywhere outside.
  const double inside = fieldSpeed(rate, -0.01, rho0);
  EXPECT_TRUE(std::isfinite(inside));
  EXPECT_GT(inside, fieldSpeed(rate, 1e-5, rho0));
}

// One plane 20 mm in front of the tool along BASE +x.
struct PlaneAhead {
  GcmscParams p = quietParams(5.0);
  Transform tn0 = forwardKinematics(puma560::model(), nominalQ());
  PlaneAhead() {
    p.field.count = 1;
    p.field.obstacles[0] = plane(tn0.translation() + Vec3(0.02, 0.0, 0.0), -Vec3::UnitX());
    p.field.fieldGain = 1e-6;  // 1 mm^2 per paper-sample
    p.field.maxFieldVel = 0.05;
    p.field.influenceDistance = 0.05;
  }
};

TEST(FieldLaw, PushAlongTheGradientLimitedToMaxFieldVel) {
  PlaneAhead s;
  FieldFrames frames;
  FieldOut out;
  const double rate = s.p.field.fieldGain / 0.01;
  forceField(s.p.field, frames, s.tn0, Transform::Identity(), rate, 0.01, true, out);
  EXPECT_NEAR(out.nearest, 0.02, 1e-12);
  EXPECT_EQ(out.nearest_index, 0);
  const double v = rate * (1.0 / 0.02 - 1.0 / 0.05);  // 3 mm/s, below the limit
  EXPECT_TRUE(out.dx_base.isApprox(Vec3(-v * 0.01, 0.0, 0.0), 1e-12));
  // In NOM (= TN here): the same translation in TN axes, no rotation.
  EXPECT_TRUE(out.d_nom.head<3>().isApprox(s.tn0.linear().transpose() * out.dx_base, 1e-12));
  EXPECT_TRUE(out.d_nom.tail<3>().isZero(0.0));
  // A tool sphere of 15 mm: rho 5 mm, 18 mm/s, capped at 10 mm/s.
  s.p.field.toolRadius = 0.015;
  s.p.field.maxFieldVel = 0.010;
  forceField(s.p.field, frames, s.tn0, Transform::Identity(), rate, 0.01, true, out);
  EXPECT_NEAR(out.nearest, 0.005, 1e-12);
  EXPECT_NEAR(out.dx_base.norm(), 0.010 * 0.01, 1e-15);
  EXPECT_LT(out.dx_base.x(), 0.0);
  // Distances only: no motion.
  forceField(s.p.field, frames, s.tn0, Transform::Identity(), rate, 0.01, false, out);
  EXPECT_NEAR(out.nearest, 0.005, 1e-12);
  EXPECT_TRUE(out.dx_base.isZero(0.0));
  EXPECT_TRUE(out.d_nom.isZero(0.0));
}

TEST(FieldLaw, ToolPointIsTakenInTn) {
  PlaneAhead s;
  // A point 10 mm along BASE +x from TN, written in TN axes: rho 10 mm.
  s.p.field.toolPoint = s.tn0.linear().transpose() * Vec3(0.01, 0.0, 0.0);
  FieldOut out;
  forceField(s.p.field, FieldFrames{}, s.tn0, Transform::Identity(), 0.0, 0.01, false, out);
  EXPECT_NEAR(out.nearest, 0.01, 1e-12);
}

TEST(FieldLaw, NomObstaclesAreFixedAtTheStartPoseOfNom) {
  GcmscParams p = quietParams(1.0);
  p.trajectory.trNom.translation() = Vec3(0.0, 0.0, 0.1);  // NOM 100 mm along TN z
  p.field.count = 1;
  p.field.obstacles[0] = sphere(Vec3(0.0, 0.0, 0.03), 0.01);  // 30 mm along NOM z
  p.field.obstacles[0].frame = ObstacleFrame::kNom;
  p.field.fieldMonitor = true;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  GcmscOutputs out;
  ASSERT_EQ(g.step(inputsAt(nominalQ()), out), GcmscResult::kRunning);
  // The TN origin is 130 mm from the sphere's centre, along NOM z.
  EXPECT_NEAR(g.status().obstacle_distance, 0.13 - 0.01, 1e-9);
}

// The trajectory drives TN 50 mm along BASE +x into the plane 20 mm ahead at 10 mm/s. The field
// takes back what comes nearer than rho0, and the tool comes to rest where the push equals the
// drive: rate (1/rho - 1/rho0) = 10 mm/s, rho = 1 / (0.01/rate + 1/rho0) = 8.33 mm (rate 1e-4).
struct DriveIntoPlane {
  GcmscParams p;
  Transform tn0;
  explicit DriveIntoPlane(double dt) {
    PlaneAhead s;
    p = s.p;
    tn0 = s.tn0;
    p.system.cartesianPeriod = dt;
    p.fusion.trajectory = true;
    p.trajectory.destIsRelative = false;
    p.trajectory.trTnDest = tn0;
    p.trajectory.trTnDest.translation() += Vec3(0.05, 0.0, 0.0);
    p.trajectory.timeVelVal = 5.0;
    p.monitor.endTime = 3.0;
  }
  /// Runs to the stop; returns the smallest distance seen and the last result.
  double run(GcmscResult& r, double& final_rho) const {
    Gcmsc g{puma560::model()};
    EXPECT_TRUE(g.start(p, nominalQ()).ok());
    GcmscInputs in = inputsAt(nominalQ());
    GcmscOutputs out;
    double min_rho = 1e6;
    final_rho = 1e6;
    const int n = static_cast<int>(std::lround(10.0 / p.system.cartesianPeriod));
    for (int k = 0; k < n; ++k) {
      r = g.step(in, out);
      if (r != GcmscResult::kRunning) break;
      in.q = out.q_cmd;
      const double rho =
          0.02 - (forwardKinematics(g.arm(), in.q).translation() - tn0.translation()).x();
      min_rho = std::min(min_rho, rho);
      final_rho = rho;
    }
    return min_rho;
  }
};

TEST(FieldInTheLoop, HoldsTheToolWhereThePushEqualsTheDriveAtBothPeriods) {
  const double rho_eq = 1.0 / (0.01 / 1e-4 + 1.0 / 0.05);
  double min10 = 0.0;
  for (double dt : {0.01, 0.001}) {
    DriveIntoPlane s(dt);
    s.p.fusion.field = true;
    GcmscResult r;
    double final_rho;
    const double min_rho = s.run(r, final_rho);
    EXPECT_EQ(r, GcmscResult::kEndTime) << dt;
    EXPECT_NEAR(min_rho, rho_eq, 0.0002) << dt;  // within 0.2 mm of the equilibrium
    // After the drive stops the field pushes the tool back out towards rho0 (ever slower: at
    // 3 s of ending 13 mm further out), never beyond it.
    EXPECT_GT(final_rho, min_rho + 0.01) << dt;
    EXPECT_LT(final_rho, 0.05) << dt;
    if (dt == 0.01) min10 = min_rho;
    if (dt == 0.001) {
      EXPECT_NEAR(min_rho, min10, 0.01 * rho_eq);
    }
  }
  // Without the field the trajectory takes the tool 30 mm through the plane.
  DriveIntoPlane off(0.01);
  GcmscResult r;
  double final_rho;
  EXPECT_NEAR(off.run(r, final_rho), -0.03, 1e-6);
}

TEST(FieldMonitor, StopsWithObstacleDistanceBelowTheSafetyDistance) {
  DriveIntoPlane s(0.01);
  s.p.field.fieldMonitor = true;
  s.p.field.safetyDistance = 0.012;
  Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(s.p, nominalQ()).ok());
  GcmscInputs in = inputsAt(nominalQ());
  GcmscOutputs out;
  GcmscResult r = GcmscResult::kRunning;
  double last_rho = 1e6;
  for (int k = 0; k < 1000 && r == GcmscResult::kRunning; ++k) {
    r = g.step(in, out);
    if (r == GcmscResult::kRunning) {
      in.q = out.q_cmd;
      last_rho = g.status().obstacle_distance;
      EXPECT_GE(last_rho, 0.012);
      EXPECT_EQ(g.status().nearest_monitor, GcmscMonitor::kObstacleDistance);
    }
  }
  EXPECT_EQ(r, GcmscResult::kObstacleDistance);
  EXPECT_STREQ(toString(r), "obstacle_distance");
  EXPECT_LT(g.status().obstacle_distance, 0.012);
  EXPECT_GT(g.status().nearest_ratio, 1.0);
  // It fired on the first cycle below (10 mm/s x 10 ms = 0.1 mm per cycle).
  EXPECT_LT(last_rho - g.status().obstacle_distance, 0.00011);
  // The crossing setpoint is not sent.
  EXPECT_TRUE(out.q_cmd.isApprox(in.q));
}

TEST(FieldMonitor, ASafetyDistanceOfZeroFiresOnlyOnContact) {
  PlaneAhead s;
  s.p.field.fieldMonitor = true;
  s.p.field.safetyDistance = 0.0;
  FieldOut f;
  f.nearest = 1e-4;
  f.nearest_index = 0;
  MonitorVerdict v;
  fieldMonitor(s.p.field, f, v);
  EXPECT_EQ(v.fired, GcmscResult::kRunning);
  f.nearest = -1e-4;
  fieldMonitor(s.p.field, f, v);
  EXPECT_EQ(v.fired, GcmscResult::kObstacleDistance);
  // An earlier monitor that fired is kept.
  MonitorVerdict earlier;
  earlier.fired = GcmscResult::kForceThreshold;
  fieldMonitor(s.p.field, f, earlier);
  EXPECT_EQ(earlier.fired, GcmscResult::kForceThreshold);
}

TEST(FieldValidation, BadObstacleSetsAreRejectedWithTheFieldNamed) {
  using F = ParamField;
  using R = ParamReason;
  const PlaneAhead good;
  ASSERT_TRUE(validate(good.p).ok());
  struct Case {
    const char* what;
    void (*edit)(GcmscParams&);
    F field;
    R reason;
    int index;
  };
  const Case cases[] = {
      {"too many", [](GcmscParams& p) { p.field.count = 7; }, F::kFieldCount, R::kOutOfRange, -1},
      {"negative radius",
       [](GcmscParams& p) {
         p.field.count = 2;
         p.field.obstacles[1] = sphere(Vec3::Zero(), -0.01);
       },
       F::kObstacleRadius, R::kNegative, 1},
      {"negative box size",
       [](GcmscParams& p) { p.field.obstacles[0] = box(Vec3::Zero(), Vec3(0.1, -0.1, 0.1)); },
       F::kObstacleHalfSize, R::kNegative, 0},
      {"zero normal", [](GcmscParams& p) { p.field.obstacles[0].normal.setZero(); },
       F::kObstacleNormal, R::kNotPositive, 0},
      {"NaN centre", [](GcmscParams& p) { p.field.obstacles[0].center.y() = std::nan(""); },
       F::kObstacleCenter, R::kNotFinite, 0},
      {"bad shape",
       [](GcmscParams& p) { p.field.obstacles[0].shape = static_cast<ObstacleShape>(9); },
       F::kObstacleShape, R::kBadEnum, 0},
      {"bad frame",
       [](GcmscParams& p) { p.field.obstacles[0].frame = static_cast<ObstacleFrame>(2); },
       F::kObstacleFrame, R::kBadEnum, 0},
      {"safety at influence", [](GcmscParams& p) { p.field.safetyDistance = 0.05; },
       F::kSafetyDistance, R::kOutOfRange, -1},
      {"negative safety", [](GcmscParams& p) { p.field.safetyDistance = -0.001; },
       F::kSafetyDistance, R::kNegative, -1},
      {"zero influence", [](GcmscParams& p) { p.field.influenceDistance = 0.0; },
       F::kInfluenceDistance, R::kNotPositive, -1},
      {"negative tool radius", [](GcmscParams& p) { p.field.toolRadius = -0.001; }, F::kToolRadius,
       R::kNegative, -1},
      {"field on, no obstacle",
       [](GcmscParams& p) {
         p.fusion.field = true;
         p.field.count = 0;
       },
       F::kFieldCount, R::kNothingSelected, -1},
      {"monitor on, no obstacle",
       [](GcmscParams& p) {
         p.field.fieldMonitor = true;
         p.field.count = 0;
       },
       F::kFieldCount, R::kNothingSelected, -1},
      {"field on, zero gain",
       [](GcmscParams& p) {
         p.fusion.field = true;
         p.field.fieldGain = 0.0;
       },
       F::kFieldGain, R::kSelectedZeroGain, -1},
      {"field on, zero rate",
       [](GcmscParams& p) {
         p.fusion.field = true;
         p.field.maxFieldVel = 0.0;
       },
       F::kMaxFieldVel, R::kSelectedZeroGain, -1},
  };
  for (const Case& c : cases) {
    GcmscParams p = good.p;
    c.edit(p);
    const ValidationError e = validate(p);
    EXPECT_EQ(e.field, c.field) << c.what << ": " << toString(e.field);
    EXPECT_EQ(e.reason, c.reason) << c.what << ": " << toString(e.reason);
    EXPECT_EQ(e.index, c.index) << c.what;
    // Rejected before motion: start() refuses and nothing runs.
    Gcmsc g{puma560::model()};
    EXPECT_FALSE(g.start(p, nominalQ()).ok()) << c.what;
    EXPECT_EQ(g.result(), GcmscResult::kIdle) << c.what;
  }
  // Unused slots beyond count are not judged.
  GcmscParams p = good.p;
  p.field.obstacles[4] = sphere(Vec3::Zero(), -1.0);
  EXPECT_TRUE(validate(p).ok());
}

TEST(FieldValidation, DefaultsAreValidAndLeaveTheFieldOff) {
  const GcmscParams p;
  EXPECT_TRUE(validate(p).ok());
  EXPECT_FALSE(p.fusion.field);
  EXPECT_FALSE(p.field.fieldMonitor);
  EXPECT_EQ(p.field.count, 0);
}

}  // namespace
}  // namespace gcmsc
