// validate(): the whole parameter set checked before any motion (paper Sec. II, DESIGN.md).
#include <cmath>

#include "core/gcmsc/monitors.hpp"
#include "core/gcmsc/params.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {

namespace {

constexpr double kRigidTol = 1e-9;

using F = ParamField;
using R = ParamReason;

constexpr ValidationError fail(F f, R r, int index = -1) {
  return ValidationError{f, r, index};
}
constexpr ValidationError okResult() {
  return ValidationError{};
}

bool finite(double v) {
  return std::isfinite(v);
}

ValidationError checkTransform(F f, const Transform& t) {
  if (!t.matrix().allFinite()) return fail(f, R::kNotFinite);
  if (!isRigidTransform(t.matrix(), kRigidTol)) return fail(f, R::kNotRigid);
  // Positions beyond 100 m are not a robot-arm frame.
  if (t.translation().cwiseAbs().maxCoeff() > 100.0) return fail(f, R::kOutOfRange);
  return okResult();
}

/// finite, >= lo, <= hi for every element; lo == 0 reports kNegative, lo > 0 kNotPositive.
template <int N>
ValidationError checkVec(F f, const Eigen::Matrix<double, N, 1>& v, double lo, double hi,
                         bool lo_open = false) {
  for (int i = 0; i < N; ++i) {
    const double x = v(i);
    if (!finite(x)) return fail(f, R::kNotFinite, i);
    if (lo_open ? !(x > lo) : !(x >= lo)) {
      return fail(f, lo_open ? R::kNotPositive : (lo == 0.0 ? R::kNegative : R::kOutOfRange), i);
    }
    if (x > hi) return fail(f, R::kOutOfRange, i);
  }
  return okResult();
}

ValidationError checkScalar(F f, double x, double lo, double hi, bool lo_open = false) {
  Eigen::Matrix<double, 1, 1> v;
  v(0) = x;
  ValidationError e = checkVec<1>(f, v, lo, hi, lo_open);
  e.index = -1;
  return e;
}

#define GCMSC_CHECK(expr)              \
  do {                                 \
    const ValidationError e_ = (expr); \
    if (!e_.ok()) return e_;           \
  } while (false)

ValidationError checkSystem(const SystemParams& s) {
  GCMSC_CHECK(checkTransform(F::kTrBase, s.trBase));
  if (!finite(s.cartesianPeriod)) return fail(F::kCartesianPeriod, R::kNotFinite);
  if (!(s.cartesianPeriod > 0.0)) return fail(F::kCartesianPeriod, R::kNotPositive);
  if (s.cartesianPeriod < 0.001 - 1e-12 || s.cartesianPeriod > 0.100 + 1e-12) {
    return fail(F::kCartesianPeriod, R::kOutOfRange);
  }
  const double ms = s.cartesianPeriod * 1000.0;
  if (std::abs(ms - std::round(ms)) > 1e-6) return fail(F::kCartesianPeriod, R::kNotWholeMs);
  GCMSC_CHECK(checkTransform(F::kTrTool, s.trTool));
  GCMSC_CHECK(checkTransform(F::kTrSensor, s.trSensor));
  GCMSC_CHECK(checkScalar(F::kMaxSensorAge, s.maxSensorAge, 0.0, 1.0));
  return okResult();
}

ValidationError checkTrajectory(const TrajectoryParams& t) {
  GCMSC_CHECK(checkTransform(F::kTrNom, t.trNom));
  GCMSC_CHECK(checkTransform(F::kTrTnDest, t.trTnDest));
  if (!enumDeclared(t.timeVelSel)) return fail(F::kTimeVelSel, R::kBadEnum);
  if (t.timeVelSel == TimeVelSel::kTime) {
    GCMSC_CHECK(checkScalar(F::kTimeVelVal, t.timeVelVal, 0.0, 3600.0, true));  // [s]
  } else {
    GCMSC_CHECK(checkScalar(F::kTimeVelVal, t.timeVelVal, 0.0, 1.0, true));  // [m/s]
  }
  GCMSC_CHECK(checkScalar(F::kTimeVelAngVal, t.timeVelAngVal, 0.0, 3.2, true));  // [rad/s]
  GCMSC_CHECK(checkScalar(F::kAccTime, t.accTime, 0.0, 60.0));
  if (t.timeVelSel == TimeVelSel::kTime && 2.0 * t.accTime > t.timeVelVal) {
    return fail(F::kAccTime, R::kProfileTooShort);
  }
  return okResult();
}

bool anySelected(const SelVect& s) {
  for (bool b : s) {
    if (b) return true;
  }
  return false;
}

ValidationError checkForce(const ForceParams& f) {
  GCMSC_CHECK(checkScalar(F::kMassPropMass, f.massProp.mass, 0.0, 1000.0));
  GCMSC_CHECK(checkVec<3>(F::kMassPropCom, f.massProp.com, -10.0, 10.0));
  GCMSC_CHECK(checkTransform(F::kTrSense, f.trSense));
  GCMSC_CHECK(checkTransform(F::kTrForce, f.trForce));
  GCMSC_CHECK(checkVec<6>(F::kDeadZone, f.deadZone, 0.0, 1e4));
  GCMSC_CHECK(checkVec<6>(F::kForceSetpoints, f.forceSetpoints, -1e4, 1e4));
  // Upper bounds: 10 mm/N and ~57 deg/(N m) per paper-sample, 500x the paper's largest.
  Vec6 hi;
  hi << 0.01, 0.01, 0.01, 1.0, 1.0, 1.0;
  for (int i = 0; i < 6; ++i) {
    const double g = f.forceGains(i);
    if (!finite(g)) return fail(F::kForceGains, R::kNotFinite, i);
    if (g < 0.0) return fail(F::kForceGains, R::kNegative, i);
    if (g > hi(i)) return fail(F::kForceGains, R::kOutOfRange, i);
  }
  Vec6 vhi;
  vhi << 1.0, 1.0, 1.0, 3.2, 3.2, 3.2;  // [m/s, rad/s]
  for (int i = 0; i < 6; ++i) {
    const double v = f.maxForceVel(i);
    if (!finite(v)) return fail(F::kMaxForceVel, R::kNotFinite, i);
    if (v < 0.0) return fail(F::kMaxForceVel, R::kNegative, i);
    if (v > vhi(i)) return fail(F::kMaxForceVel, R::kOutOfRange, i);
  }
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (f.selVectFc[k] && f.forceGains(i) == 0.0)
      return fail(F::kForceGains, R::kSelectedZeroGain, i);
    if (f.selVectFc[k] && f.maxForceVel(i) == 0.0) {
      return fail(F::kMaxForceVel, R::kSelectedZeroGain, i);
    }
  }
  return okResult();
}

ValidationError checkDither(const DitherParams& d) {
  GCMSC_CHECK(checkTransform(F::kTrDither, d.trDither));
  Vec6 hi;
  hi << 0.05, 0.05, 0.05, 0.2, 0.2, 0.2;  // [m, rad]
  for (int i = 0; i < 6; ++i) {
    const double m = d.ditherMag(i);
    if (!finite(m)) return fail(F::kDitherMag, R::kNotFinite, i);
    if (m < 0.0) return fail(F::kDitherMag, R::kNegative, i);
    if (m > hi(i)) return fail(F::kDitherMag, R::kOutOfRange, i);
  }
  GCMSC_CHECK(checkVec<6>(F::kDitherPeriod, d.ditherPeriod, 0.0, 600.0, true));
  if (!enumDeclared(d.ditherWave)) return fail(F::kDitherWave, R::kBadEnum);
  return okResult();
}

ValidationError checkTeleop(const TeleopParams& t) {
  if (!enumDeclared(t.teleMode)) return fail(F::kTeleMode, R::kBadEnum);
  GCMSC_CHECK(checkTransform(F::kTrTeleop, t.trTeleop));
  GCMSC_CHECK(checkTransform(F::kTrCamera, t.trCamera));
  GCMSC_CHECK(checkVec<6>(F::kTeleGains, t.teleGains, 0.0, 100.0));
  Vec6 vhi;
  vhi << 1.0, 1.0, 1.0, 3.2, 3.2, 3.2;
  for (int i = 0; i < 6; ++i) {
    const double v = t.maxTelVel(i);
    if (!finite(v)) return fail(F::kMaxTelVel, R::kNotFinite, i);
    if (v < 0.0) return fail(F::kMaxTelVel, R::kNegative, i);
    if (v > vhi(i)) return fail(F::kMaxTelVel, R::kOutOfRange, i);
  }
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (t.selVectTp[k] && t.teleGains(i) == 0.0)
      return fail(F::kTeleGains, R::kSelectedZeroGain, i);
    if (t.selVectTp[k] && t.maxTelVel(i) == 0.0)
      return fail(F::kMaxTelVel, R::kSelectedZeroGain, i);
  }
  GCMSC_CHECK(checkVec<6>(F::kReflectGains, t.reflectGains, 0.0, 10.0));
  GCMSC_CHECK(checkVec<6>(F::kMaxReflectTorque, t.maxReflectTorque, 0.0, 50.0));
  return okResult();
}

template <int N>
ValidationError checkJointSensor(const JointSensorParamsT<N>& j) {
  GCMSC_CHECK(checkVec<N>(F::kJointSensorGain, j.jointSensorGain, 0.0, 0.01));
  GCMSC_CHECK(checkVec<N>(F::kJointSensorZone, j.jointSensorZone, 0.0, 1.0));
  GCMSC_CHECK(checkVec<N>(F::kMaxJointSensorVel, j.maxJointSensorVel, 0.0, 3.2));
  return okResult();
}

// The null space exists only beyond six joints; the arm-angle joint is one of the arm's (its
// setpoint's place within that joint's limits is checked by start(), which knows the limits).
template <int N>
ValidationError checkRedundancy(const RedundancyParams& r) {
  if (r.nullSpace && N <= 6) return fail(F::kNullSpace, R::kNotRedundant);
  if (r.armAngleJoint < -1 || r.armAngleJoint >= N) return fail(F::kArmAngleJoint, R::kOutOfRange);
  GCMSC_CHECK(checkScalar(F::kArmAngleSetpoint, r.armAngleSetpoint, -7.0, 7.0));
  GCMSC_CHECK(checkScalar(F::kArmAngleGain, r.armAngleGain, 0.0, 100.0));
  GCMSC_CHECK(checkScalar(F::kMaxNullSpaceVel, r.maxNullSpaceVel, 0.0, 3.2));
  if (r.nullSpace && r.armAngleJoint >= 0 && r.armAngleGain == 0.0) {
    return fail(F::kArmAngleGain, R::kSelectedZeroGain);
  }
  if (r.nullSpace && r.maxNullSpaceVel == 0.0) {
    return fail(F::kMaxNullSpaceVel, R::kSelectedZeroGain);
  }
  return okResult();
}

ValidationError checkSprings(const SpringParams& s) {
  for (int i = 0; i < 4; ++i) {
    const double k = s.springGains(i);
    if (!finite(k)) return fail(F::kSpringGains, R::kNotFinite, i);
    if (k < 0.0) return fail(F::kSpringGains, R::kNegative, i);
    if (!(k < 1.0)) return fail(F::kSpringGains, R::kOutOfRange, i);  // (1-k) must be > 0
  }
  Vec4 vhi(1.0, 1.0, 1.0, 3.2);
  for (int i = 0; i < 4; ++i) {
    const double v = s.maxSpringVel(i);
    if (!finite(v)) return fail(F::kMaxSpringVel, R::kNotFinite, i);
    if (v < 0.0) return fail(F::kMaxSpringVel, R::kNegative, i);
    if (v > vhi(i)) return fail(F::kMaxSpringVel, R::kOutOfRange, i);
  }
  return okResult();
}

template <int N>
ValidationError checkMonitor(const MonitorParamsT<N>& m) {
  GCMSC_CHECK(checkScalar(F::kPosThreshold, m.posThreshold, 0.0, 10.0, true));
  GCMSC_CHECK(checkScalar(F::kOrientThreshold, m.orientThreshold, 0.0, 100.0, true));
  GCMSC_CHECK(checkScalar(F::kForceThreshold, m.forceThreshold, 0.0, 1e5, true));
  GCMSC_CHECK(checkScalar(F::kTorqueThreshold, m.torqueThreshold, 0.0, 1e4, true));
  GCMSC_CHECK(checkVec<N>(F::kJSafetyLimit, m.jSafetyLimit, 0.0, 1.0));
  GCMSC_CHECK(checkScalar(F::kEndTime, m.endTime, 0.0, 3600.0));
  if (!finite(m.testTime)) return fail(F::kTestTime, R::kNotFinite);
  const std::size_t n = monitorWindowSamples(m.testTime);
  if (n < 1) return fail(F::kTestTime, R::kEmptyWindow);
  if (n > config::kMaxMonitorWindowSamples) return fail(F::kTestTime, R::kWindowTooLong);
  GCMSC_CHECK(checkScalar(F::kEndTransErr, m.endTransErr, 0.0, 10.0, true));
  GCMSC_CHECK(checkScalar(F::kEndAngErr, m.endAngErr, 0.0, 10.0, true));
  GCMSC_CHECK(checkScalar(F::kEndTransVel, m.endTransVel, 0.0, 10.0, true));
  GCMSC_CHECK(checkScalar(F::kEndAngVel, m.endAngVel, 0.0, 10.0, true));
  GCMSC_CHECK(checkScalar(F::kEndForceErr, m.endForceErr, 0.0, 1e5, true));
  GCMSC_CHECK(checkScalar(F::kEndTorqueErr, m.endTorqueErr, 0.0, 1e4, true));
  GCMSC_CHECK(checkScalar(F::kEndForceVel, m.endForceVel, 0.0, 1e5, true));
  GCMSC_CHECK(checkScalar(F::kEndTorqueVel, m.endTorqueVel, 0.0, 1e4, true));
  return okResult();
}

ValidationError checkObstacle(const Obstacle& o, int i) {
  if (!enumDeclared(o.shape)) return fail(F::kObstacleShape, R::kBadEnum, i);
  if (!enumDeclared(o.frame)) return fail(F::kObstacleFrame, R::kBadEnum, i);
  for (int k = 0; k < 3; ++k) {
    if (!finite(o.center(k))) return fail(F::kObstacleCenter, R::kNotFinite, i);
    if (std::abs(o.center(k)) > 100.0) return fail(F::kObstacleCenter, R::kOutOfRange, i);
  }
  if (!finite(o.radius)) return fail(F::kObstacleRadius, R::kNotFinite, i);
  if (o.radius < 0.0) return fail(F::kObstacleRadius, R::kNegative, i);
  if (o.radius > 100.0) return fail(F::kObstacleRadius, R::kOutOfRange, i);
  for (int k = 0; k < 3; ++k) {
    if (!finite(o.halfSize(k))) return fail(F::kObstacleHalfSize, R::kNotFinite, i);
    if (o.halfSize(k) < 0.0) return fail(F::kObstacleHalfSize, R::kNegative, i);
    if (o.halfSize(k) > 100.0) return fail(F::kObstacleHalfSize, R::kOutOfRange, i);
  }
  if (!o.normal.allFinite()) return fail(F::kObstacleNormal, R::kNotFinite, i);
  if (!(o.normal.norm() > 1e-9)) return fail(F::kObstacleNormal, R::kNotPositive, i);
  return okResult();
}

// The field's sizes, then the obstacles in use; an enabled field needs an obstacle, a gain and a
// rate, and the monitor's safety distance must lie inside the field.
ValidationError checkField(const FieldParams& f, bool on) {
  if (f.count > config::kMaxFieldObstacles) return fail(F::kFieldCount, R::kOutOfRange);
  GCMSC_CHECK(checkVec<3>(F::kToolPoint, f.toolPoint, -10.0, 10.0));
  GCMSC_CHECK(checkScalar(F::kToolRadius, f.toolRadius, 0.0, 10.0));
  GCMSC_CHECK(checkScalar(F::kFieldGain, f.fieldGain, 0.0, 1e-4));  // 100 mm^2 per sample
  GCMSC_CHECK(checkScalar(F::kMaxFieldVel, f.maxFieldVel, 0.0, 1.0));
  GCMSC_CHECK(checkScalar(F::kInfluenceDistance, f.influenceDistance, 0.0, 10.0, true));
  GCMSC_CHECK(checkScalar(F::kSafetyDistance, f.safetyDistance, 0.0, 10.0));
  if (!(f.safetyDistance < f.influenceDistance)) return fail(F::kSafetyDistance, R::kOutOfRange);
  for (std::size_t i = 0; i < f.count; ++i) {
    GCMSC_CHECK(checkObstacle(f.obstacles[i], static_cast<int>(i)));
  }
  if ((on || f.fieldMonitor) && f.count == 0) return fail(F::kFieldCount, R::kNothingSelected);
  if (on && f.fieldGain == 0.0) return fail(F::kFieldGain, R::kSelectedZeroGain);
  if (on && f.maxFieldVel == 0.0) return fail(F::kMaxFieldVel, R::kSelectedZeroGain);
  return okResult();
}

#undef GCMSC_CHECK

}  // namespace

template <int N>
ValidationError validate(const GcmscParamsT<N>& p) {
  const ValidationError checks[] = {checkSystem(p.system),
                                    checkTrajectory(p.trajectory),
                                    checkForce(p.force),
                                    checkDither(p.dither),
                                    checkTeleop(p.teleop),
                                    checkJointSensor(p.jointSensor),
                                    checkSprings(p.springs),
                                    checkMonitor(p.monitor),
                                    checkField(p.field, p.fusion.field),
                                    checkRedundancy<N>(p.redundancy)};
  for (const ValidationError& e : checks) {
    if (!e.ok()) return e;
  }
  // Selections: a motion source enabled with nothing selected is a task-file mistake only for
  // teleoperation and force control (springs with no DOF selected do nothing, harmlessly).
  if (p.fusion.force && !anySelected(p.force.selVectFc)) {
    return fail(F::kSelVectFc, R::kNothingSelected);
  }
  if (p.fusion.teleop && !anySelected(p.teleop.selVectTp)) {
    return fail(F::kSelVectTp, R::kNothingSelected);
  }
  if (!p.fusion.trajectory && p.trajectory.timeVelSel != TimeVelSel::kTime) {
    return fail(F::kTimeVelSel, R::kOutOfRange);  // without a trajectory only a time is meaningful
  }
  return okResult();
}

template ValidationError validate<6>(const GcmscParamsT<6>& p);
template ValidationError validate<7>(const GcmscParamsT<7>& p);

}  // namespace gcmsc
