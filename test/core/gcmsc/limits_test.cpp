// The per-sample limits of the sensor-based motion (Sec. IV.B, IV.F): "The maximum magnitudes of
// the d_f perturbations per sample interval are the velocity limits given in the maxForceVel
// input parameter multiplied by the sample interval", and "The four virtual springs perturbation
// magnitudes are then limited to the magnitudes given in the maxSpringVel vector input parameter
// as the force control perturbations were limited by the maxForceVel values." Each limit is
// checked on both sides, for translation and rotation, at the paper's 10 ms and the product's
// 1 ms sample interval, with an input large enough that the limit binds and one small enough that
// it does not.
#include <gtest/gtest.h>

#include <cmath>

#include "core/gcmsc/force_control.hpp"
#include "core/gcmsc/springs.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {
namespace {

class SampleInterval : public ::testing::TestWithParam<double> {};

// One spring DOF selected, trDel displaced by p along x (or rotated by a about z); springs pull
// it back with fraction 1/2 a sample. Returns the change of trDel's x [m] or angle about z [rad].
double springStepTrans(double dt, double p, double max_vel) {
  SpringParams sp;
  sp.selVectSp = {true, false, false, false, false, false};
  sp.maxSpringVel = Vec4(max_vel, 0, 0, 0);
  Transform del = trans(p, 0.0, 0.0);
  applySprings(sp, Vec4(0.5, 0, 0, 0), dt, del);
  return del.translation().x() - p;
}
double springStepRot(double dt, double a, double max_vel) {
  SpringParams sp;
  sp.selVectSp = {false, false, false, true, true, true};
  sp.maxSpringVel = Vec4(0, 0, 0, max_vel);
  Transform del = rotZ(a);
  applySprings(sp, Vec4(0, 0, 0, 0.5), dt, del);
  const AxisAngle aa = equivalentAxisAngle(del.linear());
  return std::copysign(aa.angle, aa.axis.z()) - a;
}

TEST_P(SampleInterval, SpringTranslationCappedAtMaxSpringVelTimesDtBothSides) {
  const double dt = GetParam();
  const double v = 0.01;  // 10 mm/s
  // Displaced far: the spring's half-way pull (5 mm) is capped at v * dt, on either side.
  EXPECT_NEAR(springStepTrans(dt, 0.01, v), -v * dt, 1e-15);
  EXPECT_NEAR(springStepTrans(dt, -0.01, v), v * dt, 1e-15);
  // Displaced by less than 2 v dt: the cap does not bind, the pull is half the displacement.
  const double p = 0.5 * v * dt;
  EXPECT_NEAR(springStepTrans(dt, p, v), -0.5 * p, 1e-15);
  EXPECT_NEAR(springStepTrans(dt, -p, v), 0.5 * p, 1e-15);
}

TEST_P(SampleInterval, SpringRotationCappedAtMaxSpringVelTimesDtBothSides) {
  const double dt = GetParam();
  const double w = 0.1;  // rad/s
  EXPECT_NEAR(springStepRot(dt, 0.3, w), -w * dt, 1e-12);
  EXPECT_NEAR(springStepRot(dt, -0.3, w), w * dt, 1e-12);
  const double a = 0.5 * w * dt;
  EXPECT_NEAR(springStepRot(dt, a, w), -0.5 * a, 1e-12);
  EXPECT_NEAR(springStepRot(dt, -a, w), 0.5 * a, 1e-12);
}

// Force control in one DOF of FORCE = TN = SENSE = SENSOR, no load: d_f = rate dt (setpoint -
// sensed), capped at maxForceVel dt. Returns d_force(i).
double forceStep(double dt, int i, double sensed, double max_vel) {
  ForceParams p;
  p.selVectFc = {};
  p.selVectFc[static_cast<std::size_t>(i)] = true;
  p.maxForceVel = Vec6::Zero();
  p.maxForceVel(i) = max_vel;
  p.massProp.mass = 0.0;
  Vec6 rate = Vec6::Zero();
  rate(i) = 1e-3;  // per N (or N m) per second
  Vec6 w = Vec6::Zero();
  w(i) = sensed;
  ForceControlOut out;
  forceControl(p, Transform::Identity(), Transform::Identity(), Transform::Identity(), rate,
               Mat3::Identity(), w, dt, out);
  return out.d_force(i);
}

TEST_P(SampleInterval, ForceControlCappedAtMaxForceVelTimesDtBothSides) {
  const double dt = GetParam();
  for (int i : {2, 5}) {  // a translation and a rotation
    const double v = 0.03;
    // 1000 N of error commands 1 m/s: capped at v, on either side (setpoint 0, sensed -/+).
    EXPECT_NEAR(forceStep(dt, i, -1000.0, v), v * dt, 1e-15) << i;
    EXPECT_NEAR(forceStep(dt, i, 1000.0, v), -v * dt, 1e-15) << i;
    // 10 N commands 10 mm/s: below the cap, the step is rate * dt * error.
    EXPECT_NEAR(forceStep(dt, i, -10.0, v), 1e-3 * dt * 10.0, 1e-15) << i;
    EXPECT_NEAR(forceStep(dt, i, 10.0, v), -1e-3 * dt * 10.0, 1e-15) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperAndProduct, SampleInterval, ::testing::Values(0.01, 0.001));

}  // namespace
}  // namespace gcmsc
