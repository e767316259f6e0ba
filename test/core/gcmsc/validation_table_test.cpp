// Every validation failure: one case per field and reason; and a rejected start changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::nominalQ;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Transform notRigid() {
  Transform t = Transform::Identity();
  t.linear()(0, 0) = 1.01;
  return t;
}
Transform nanT() {
  Transform t = Transform::Identity();
  t.translation().x() = kNaN;
  return t;
}

struct Case {
  const char* name;
  std::function<void(GcmscParams&)> mutate;
  ParamField field;
  ParamReason reason;
  int index;
};

using F = ParamField;
using R = ParamReason;

const Case kCases[] = {
    {"trBase_nan", [](GcmscParams& p) { p.system.trBase = nanT(); }, F::kTrBase, R::kNotFinite, -1},
    {"trBase_rigid", [](GcmscParams& p) { p.system.trBase = notRigid(); }, F::kTrBase, R::kNotRigid,
     -1},
    {"trBase_far", [](GcmscParams& p) { p.system.trBase = trans(500, 0, 0); }, F::kTrBase,
     R::kOutOfRange, -1},
    {"period_nan", [](GcmscParams& p) { p.system.cartesianPeriod = kNaN; }, F::kCartesianPeriod,
     R::kNotFinite, -1},
    {"period_zero", [](GcmscParams& p) { p.system.cartesianPeriod = 0.0; }, F::kCartesianPeriod,
     R::kNotPositive, -1},
    {"period_long", [](GcmscParams& p) { p.system.cartesianPeriod = 0.2; }, F::kCartesianPeriod,
     R::kOutOfRange, -1},
    {"period_short", [](GcmscParams& p) { p.system.cartesianPeriod = 0.0005; }, F::kCartesianPeriod,
     R::kOutOfRange, -1},
    {"period_ms", [](GcmscParams& p) { p.system.cartesianPeriod = 0.0025; }, F::kCartesianPeriod,
     R::kNotWholeMs, -1},
    {"trTool", [](GcmscParams& p) { p.system.trTool = notRigid(); }, F::kTrTool, R::kNotRigid, -1},
    {"trSensor", [](GcmscParams& p) { p.system.trSensor = nanT(); }, F::kTrSensor, R::kNotFinite,
     -1},
    {"maxSensorAge_neg", [](GcmscParams& p) { p.system.maxSensorAge = -1; }, F::kMaxSensorAge,
     R::kNegative, -1},
    {"maxSensorAge_big", [](GcmscParams& p) { p.system.maxSensorAge = 2; }, F::kMaxSensorAge,
     R::kOutOfRange, -1},
    {"trNom", [](GcmscParams& p) { p.trajectory.trNom = notRigid(); }, F::kTrNom, R::kNotRigid, -1},
    {"trTnDest", [](GcmscParams& p) { p.trajectory.trTnDest = nanT(); }, F::kTrTnDest,
     R::kNotFinite, -1},
    {"timeVelSel", [](GcmscParams& p) { p.trajectory.timeVelSel = static_cast<TimeVelSel>(7); },
     F::kTimeVelSel, R::kBadEnum, -1},
    {"timeVelVal_zero", [](GcmscParams& p) { p.trajectory.timeVelVal = 0; }, F::kTimeVelVal,
     R::kNotPositive, -1},
    {"timeVelVal_vel",
     [](GcmscParams& p) {
       p.trajectory.timeVelSel = TimeVelSel::kVelocity;
       p.trajectory.timeVelVal = 2.0;
     },
     F::kTimeVelVal, R::kOutOfRange, -1},
    {"timeVelAngVal", [](GcmscParams& p) { p.trajectory.timeVelAngVal = 0; }, F::kTimeVelAngVal,
     R::kNotPositive, -1},
    {"accTime_neg", [](GcmscParams& p) { p.trajectory.accTime = -1; }, F::kAccTime, R::kNegative,
     -1},
    {"accTime_profile", [](GcmscParams& p) { p.trajectory.accTime = 0.6; }, F::kAccTime,
     R::kProfileTooShort, -1},
    {"mass_neg", [](GcmscParams& p) { p.force.massProp.mass = -1; }, F::kMassPropMass, R::kNegative,
     -1},
    {"mass_nan", [](GcmscParams& p) { p.force.massProp.mass = kNaN; }, F::kMassPropMass,
     R::kNotFinite, -1},
    {"com_far", [](GcmscParams& p) { p.force.massProp.com.y() = 20; }, F::kMassPropCom,
     R::kOutOfRange, 1},
    {"trSense", [](GcmscParams& p) { p.force.trSense = notRigid(); }, F::kTrSense, R::kNotRigid,
     -1},
    {"trForce", [](GcmscParams& p) { p.force.trForce = notRigid(); }, F::kTrForce, R::kNotRigid,
     -1},
    {"deadZone", [](GcmscParams& p) { p.force.deadZone(4) = -1; }, F::kDeadZone, R::kNegative, 4},
    {"forceSetpoints", [](GcmscParams& p) { p.force.forceSetpoints(0) = kInf; }, F::kForceSetpoints,
     R::kNotFinite, 0},
    {"forceGains_neg", [](GcmscParams& p) { p.force.forceGains(1) = -1e-5; }, F::kForceGains,
     R::kNegative, 1},
    {"forceGains_big", [](GcmscParams& p) { p.force.forceGains(0) = 1.0; }, F::kForceGains,
     R::kOutOfRange, 0},
    {"maxForceVel_neg", [](GcmscParams& p) { p.force.maxForceVel(3) = -1; }, F::kMaxForceVel,
     R::kNegative, 3},
    {"maxForceVel_big", [](GcmscParams& p) { p.force.maxForceVel(2) = 5; }, F::kMaxForceVel,
     R::kOutOfRange, 2},
    {"forceGains_selected_zero",
     [](GcmscParams& p) {
       p.force.selVectFc[2] = true;
       p.force.maxForceVel(2) = 0.03;
     },
     F::kForceGains, R::kSelectedZeroGain, 2},
    {"maxForceVel_selected_zero",
     [](GcmscParams& p) {
       p.force.selVectFc[2] = true;
       p.force.forceGains(2) = 2e-5;
     },
     F::kMaxForceVel, R::kSelectedZeroGain, 2},
    {"selVectFc_empty", [](GcmscParams& p) { p.fusion.force = true; }, F::kSelVectFc,
     R::kNothingSelected, -1},
    {"trDither", [](GcmscParams& p) { p.dither.trDither = notRigid(); }, F::kTrDither, R::kNotRigid,
     -1},
    {"ditherMag_neg", [](GcmscParams& p) { p.dither.ditherMag(0) = -1e-3; }, F::kDitherMag,
     R::kNegative, 0},
    {"ditherMag_big", [](GcmscParams& p) { p.dither.ditherMag(1) = 1.0; }, F::kDitherMag,
     R::kOutOfRange, 1},
    {"ditherPeriod", [](GcmscParams& p) { p.dither.ditherPeriod(5) = 0.0; }, F::kDitherPeriod,
     R::kNotPositive, 5},
    {"ditherWave", [](GcmscParams& p) { p.dither.ditherWave = static_cast<DitherWave>(9); },
     F::kDitherWave, R::kBadEnum, -1},
    {"teleMode", [](GcmscParams& p) { p.teleop.teleMode = static_cast<TeleMode>(9); }, F::kTeleMode,
     R::kBadEnum, -1},
    {"trTeleop", [](GcmscParams& p) { p.teleop.trTeleop = notRigid(); }, F::kTrTeleop, R::kNotRigid,
     -1},
    {"trCamera", [](GcmscParams& p) { p.teleop.trCamera = nanT(); }, F::kTrCamera, R::kNotFinite,
     -1},
    {"teleGains", [](GcmscParams& p) { p.teleop.teleGains(2) = -1; }, F::kTeleGains, R::kNegative,
     2},
    {"maxTelVel_neg", [](GcmscParams& p) { p.teleop.maxTelVel(0) = -1; }, F::kMaxTelVel,
     R::kNegative, 0},
    {"maxTelVel_big", [](GcmscParams& p) { p.teleop.maxTelVel(4) = 10; }, F::kMaxTelVel,
     R::kOutOfRange, 4},
    {"teleGains_selected_zero",
     [](GcmscParams& p) {
       p.teleop.selVectTp[1] = true;
       p.teleop.teleGains(1) = 0;
       p.teleop.maxTelVel(1) = 0.1;
     },
     F::kTeleGains, R::kSelectedZeroGain, 1},
    {"maxTelVel_selected_zero", [](GcmscParams& p) { p.teleop.selVectTp[1] = true; }, F::kMaxTelVel,
     R::kSelectedZeroGain, 1},
    {"selVectTp_empty", [](GcmscParams& p) { p.fusion.teleop = true; }, F::kSelVectTp,
     R::kNothingSelected, -1},
    {"reflectGains", [](GcmscParams& p) { p.teleop.reflectGains(0) = -1; }, F::kReflectGains,
     R::kNegative, 0},
    {"maxReflectTorque", [](GcmscParams& p) { p.teleop.maxReflectTorque(3) = kNaN; },
     F::kMaxReflectTorque, R::kNotFinite, 3},
    {"jointSensorGain_neg", [](GcmscParams& p) { p.jointSensor.jointSensorGain(0) = -1; },
     F::kJointSensorGain, R::kNegative, 0},
    {"jointSensorGain_big", [](GcmscParams& p) { p.jointSensor.jointSensorGain(0) = 1; },
     F::kJointSensorGain, R::kOutOfRange, 0},
    {"jointSensorZone", [](GcmscParams& p) { p.jointSensor.jointSensorZone(5) = -0.1; },
     F::kJointSensorZone, R::kNegative, 5},
    {"maxJointSensorVel", [](GcmscParams& p) { p.jointSensor.maxJointSensorVel(2) = 10; },
     F::kMaxJointSensorVel, R::kOutOfRange, 2},
    {"springGains_one", [](GcmscParams& p) { p.springs.springGains(3) = 1.0; }, F::kSpringGains,
     R::kOutOfRange, 3},
    {"springGains_neg", [](GcmscParams& p) { p.springs.springGains(0) = -0.1; }, F::kSpringGains,
     R::kNegative, 0},
    {"springGains_nan", [](GcmscParams& p) { p.springs.springGains(1) = kNaN; }, F::kSpringGains,
     R::kNotFinite, 1},
    {"maxSpringVel_neg", [](GcmscParams& p) { p.springs.maxSpringVel(2) = -1; }, F::kMaxSpringVel,
     R::kNegative, 2},
    {"maxSpringVel_big", [](GcmscParams& p) { p.springs.maxSpringVel(3) = 10; }, F::kMaxSpringVel,
     R::kOutOfRange, 3},
    {"posThreshold", [](GcmscParams& p) { p.monitor.posThreshold = 0; }, F::kPosThreshold,
     R::kNotPositive, -1},
    {"orientThreshold", [](GcmscParams& p) { p.monitor.orientThreshold = kNaN; },
     F::kOrientThreshold, R::kNotFinite, -1},
    {"forceThreshold", [](GcmscParams& p) { p.monitor.forceThreshold = -1; }, F::kForceThreshold,
     R::kNotPositive, -1},
    {"torqueThreshold", [](GcmscParams& p) { p.monitor.torqueThreshold = 1e9; },
     F::kTorqueThreshold, R::kOutOfRange, -1},
    {"jSafetyLimit", [](GcmscParams& p) { p.monitor.jSafetyLimit(1) = -0.1; }, F::kJSafetyLimit,
     R::kNegative, 1},
    {"endTime", [](GcmscParams& p) { p.monitor.endTime = -1; }, F::kEndTime, R::kNegative, -1},
    {"testTime_short", [](GcmscParams& p) { p.monitor.testTime = 0.15; }, F::kTestTime,
     R::kEmptyWindow, -1},
    {"testTime_zero", [](GcmscParams& p) { p.monitor.testTime = 0.0; }, F::kTestTime,
     R::kEmptyWindow, -1},
    {"testTime_long", [](GcmscParams& p) { p.monitor.testTime = 13.0; }, F::kTestTime,
     R::kWindowTooLong, -1},
    {"testTime_nan", [](GcmscParams& p) { p.monitor.testTime = kNaN; }, F::kTestTime, R::kNotFinite,
     -1},
    {"endTransErr", [](GcmscParams& p) { p.monitor.endTransErr = 0; }, F::kEndTransErr,
     R::kNotPositive, -1},
    {"endAngErr", [](GcmscParams& p) { p.monitor.endAngErr = 0; }, F::kEndAngErr, R::kNotPositive,
     -1},
    {"endTransVel", [](GcmscParams& p) { p.monitor.endTransVel = 0; }, F::kEndTransVel,
     R::kNotPositive, -1},
    {"endAngVel", [](GcmscParams& p) { p.monitor.endAngVel = 0; }, F::kEndAngVel, R::kNotPositive,
     -1},
    {"endForceErr", [](GcmscParams& p) { p.monitor.endForceErr = 0; }, F::kEndForceErr,
     R::kNotPositive, -1},
    {"endTorqueErr", [](GcmscParams& p) { p.monitor.endTorqueErr = 0; }, F::kEndTorqueErr,
     R::kNotPositive, -1},
    {"endForceVel", [](GcmscParams& p) { p.monitor.endForceVel = 0; }, F::kEndForceVel,
     R::kNotPositive, -1},
    {"endTorqueVel", [](GcmscParams& p) { p.monitor.endTorqueVel = 0; }, F::kEndTorqueVel,
     R::kNotPositive, -1},
    {"no_trajectory_velocity",
     [](GcmscParams& p) {
       p.fusion.trajectory = false;
       p.trajectory.timeVelSel = TimeVelSel::kVelocity;
       p.trajectory.timeVelVal = 0.1;
     },
     F::kTimeVelSel, R::kOutOfRange, -1},
};

class ValidationTable : public ::testing::TestWithParam<Case> {};

TEST_P(ValidationTable, NamesTheFieldAndReason) {
  const Case& c = GetParam();
  GcmscParams p;
  ASSERT_TRUE(validate(p).ok());
  c.mutate(p);
  const ValidationError e = validate(p);
  EXPECT_EQ(e.field, c.field) << toString(e.field);
  EXPECT_EQ(e.reason, c.reason) << toString(e.reason);
  EXPECT_EQ(e.index, c.index);
  // start() rejects it too and changes nothing.
  Gcmsc g{puma560::model()};
  const ValidationError s = g.start(p, nominalQ());
  EXPECT_EQ(s.field, c.field);
  EXPECT_EQ(g.result(), GcmscResult::kIdle);
}

INSTANTIATE_TEST_SUITE_P(AllFields, ValidationTable, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.name);
                         });

TEST(Validation, EveryFieldAndReasonHasADistinctName) {
  for (int a = 0; a <= static_cast<int>(F::kSafetyDistance); ++a) {
    for (int b = a + 1; b <= static_cast<int>(F::kSafetyDistance); ++b) {
      EXPECT_STRNE(toString(static_cast<F>(a)), toString(static_cast<F>(b)));
    }
  }
  for (int a = 0; a <= static_cast<int>(R::kNothingSelected); ++a) {
    EXPECT_STRNE(toString(static_cast<R>(a)), "unknown");
  }
}

TEST(Validation, StartRejectsBadJointsAndARejectedStartLeavesTheMotionRunning) {
  Gcmsc g{puma560::model()};
  JointVec<6> q = nominalQ();
  q(2) = kNaN;
  ValidationError e = g.start(GcmscParams{}, q);
  EXPECT_EQ(e.field, F::kInitialJoints);
  EXPECT_EQ(e.reason, R::kNotFinite);
  EXPECT_EQ(e.index, 2);
  q = nominalQ();
  q(4) = 3.0;  // beyond +-100 deg
  e = g.start(GcmscParams{}, q);
  EXPECT_EQ(e.reason, R::kOutsideJointLimits);

  GcmscParams ok = test::quietParams(5.0);
  ASSERT_TRUE(g.start(ok, nominalQ()).ok());
  GcmscParams bad = ok;
  bad.system.cartesianPeriod = 0.0;
  EXPECT_FALSE(g.start(bad, nominalQ()).ok());
  EXPECT_TRUE(g.running());
  EXPECT_EQ(g.params().system.cartesianPeriod, ok.system.cartesianPeriod);
}

}  // namespace
}  // namespace gcmsc
