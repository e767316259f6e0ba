// Task files in the paper's units: each unit converted once, at the boundary, to SI (one test
// each), through the loader and the conversion functions of host_sim/taskfile/units.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test/host_sim/taskfile/taskfile_fixture.hpp"

namespace {

using namespace taskfile_test;  // NOLINT(google-build-using-namespace): the fixture's helpers

TEST(TaskFileUnits, Millimetre) {
  EXPECT_DOUBLE_EQ(units::mmToM(400.0), 0.4);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.monitor.posThreshold, 0.160);
  EXPECT_DOUBLE_EQ(p.monitor.endTransErr, 0.002);
  EXPECT_DOUBLE_EQ(p.force.trForce.translation().z(), 0.4);
  EXPECT_DOUBLE_EQ(p.force.massProp.com.x(), -0.0903);
  EXPECT_DOUBLE_EQ(p.force.massProp.com.z(), 0.3366);
  EXPECT_DOUBLE_EQ(p.dither.ditherMag(0), 0.001);
  EXPECT_DOUBLE_EQ(p.trajectory.trNom.translation().y(), 0.020);
}

TEST(TaskFileUnits, Degree) {
  EXPECT_DOUBLE_EQ(units::degToRad(180.0), kPi);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.monitor.orientThreshold, kPi / 2);
  EXPECT_DOUBLE_EQ(p.monitor.endAngErr, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(p.monitor.jSafetyLimit(4), 2 * kDeg);
  EXPECT_DOUBLE_EQ(p.dither.ditherMag(3), 2 * kDeg);
  EXPECT_DOUBLE_EQ(p.jointSensor.jointSensorZone(0), 10 * kDeg);
  // trNom: rpy (0, 0, 90) deg is Rot(z, 90 deg): x -> y.
  gcmsc::Vec3 x = p.trajectory.trNom.linear() * gcmsc::Vec3::UnitX();
  EXPECT_NEAR(x.y(), 1.0, 1e-15);
  EXPECT_NEAR(x.x(), 0.0, 1e-15);
}

TEST(TaskFileUnits, Newton) {
  EXPECT_DOUBLE_EQ(units::newtonToNewton(15.0), 15.0);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.force.forceSetpoints(2), 15.0);
  EXPECT_DOUBLE_EQ(p.force.deadZone(2), 3.0);
  EXPECT_DOUBLE_EQ(p.monitor.forceThreshold, 100.0);
  EXPECT_DOUBLE_EQ(p.monitor.endForceErr, 2.0);
}

TEST(TaskFileUnits, NewtonMillimetre) {
  EXPECT_DOUBLE_EQ(units::nmmToNm(6000.0), 6.0);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.force.forceSetpoints(5), 6.0);
  EXPECT_DOUBLE_EQ(p.force.deadZone(3), 0.1);
  EXPECT_DOUBLE_EQ(p.monitor.torqueThreshold, 10.0);
  EXPECT_DOUBLE_EQ(p.monitor.endTorqueErr, 0.5);
  EXPECT_DOUBLE_EQ(p.teleop.maxReflectTorque(0), 0.5);
}

TEST(TaskFileUnits, MillimetrePerNewton) {
  // The paper's ORU gain 0.02 mm/N per sample = 2e-5 m/N per (paper) sample.
  EXPECT_DOUBLE_EQ(units::mmPerNToMPerN(0.02), 2e-5);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.force.forceGains(0), 2e-5);
  EXPECT_DOUBLE_EQ(p.force.forceGains(2), 2e-5);
}

TEST(TaskFileUnits, DegreePerNewtonMillimetre) {
  // 0.00001 deg/(N mm) = 0.00001 * pi/180 rad per 0.001 N m = 1.745e-4 rad/(N m), the value
  // params.hpp quotes.
  EXPECT_NEAR(units::degPerNmmToRadPerNm(0.00001), 1.7453292519943e-4, 1e-16);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_NEAR(p.force.forceGains(3), 1.7453292519943e-4, 1e-16);
  EXPECT_NEAR(p.force.forceGains(5), 3 * 1.7453292519943e-4, 1e-16);
}

TEST(TaskFileUnits, MillimetrePerSecond) {
  EXPECT_DOUBLE_EQ(units::mmPerSToMPerS(30.0), 0.03);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.force.maxForceVel(0), 0.03);
  EXPECT_DOUBLE_EQ(p.teleop.maxTelVel(1), 0.03);
  EXPECT_DOUBLE_EQ(p.springs.maxSpringVel(2), 0.01);
  EXPECT_DOUBLE_EQ(p.monitor.endTransVel, 0.001);
}

TEST(TaskFileUnits, DegreePerSecond) {
  EXPECT_DOUBLE_EQ(units::degPerSToRadPerS(180.0), kPi);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.force.maxForceVel(3), 5 * kDeg);
  EXPECT_DOUBLE_EQ(p.teleop.maxTelVel(5), 10 * kDeg);
  EXPECT_DOUBLE_EQ(p.springs.maxSpringVel(3), 5 * kDeg);
  EXPECT_DOUBLE_EQ(p.monitor.endAngVel, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(p.jointSensor.maxJointSensorVel(0), 5 * kDeg);
}

TEST(TaskFileUnits, MillimetrePerMillimetre) {
  EXPECT_DOUBLE_EQ(units::mmPerMmToMPerM(0.007), 0.007);
  const auto& p = params(loadString(kFull, "t.toml"));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(p.springs.springGains(i), 0.007);
}

TEST(TaskFileUnits, DegreePerDegree) {
  EXPECT_DOUBLE_EQ(units::degPerDegToRadPerRad(0.015), 0.015);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.springs.springGains(3), 0.015);
}

TEST(TaskFileUnits, Millisecond) {
  EXPECT_DOUBLE_EQ(units::msToS(1400.0), 1.4);
  EXPECT_DOUBLE_EQ(units::msToS(200.0), 0.2);
}

TEST(TaskFileUnits, Second) {
  EXPECT_DOUBLE_EQ(units::secondToSecond(2.5), 2.5);
  LoadResult r = loadString(kFull, "t.toml");
  const auto& p = params(r);
  EXPECT_DOUBLE_EQ(p.system.cartesianPeriod, 0.010);
  EXPECT_DOUBLE_EQ(p.system.maxSensorAge, 0.004);
  EXPECT_DOUBLE_EQ(p.trajectory.timeVelVal, 2.0);
  EXPECT_DOUBLE_EQ(p.trajectory.accTime, 0.5);
  EXPECT_DOUBLE_EQ(p.monitor.testTime, 1.0);  // 1000 ms in the file (the paper's unit)
  EXPECT_DOUBLE_EQ(p.monitor.endTime, 20.0);
  EXPECT_DOUBLE_EQ(p.dither.ditherPeriod(0), 0.5);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.scene->operator_script.segments[0].t0, 1.0);
  EXPECT_DOUBLE_EQ(r.scene->operator_script.segments[0].t1, 3.0);
  EXPECT_DOUBLE_EQ(*r.scene->operator_script.stop_time, 25.0);
  EXPECT_FALSE(r.scene->operator_script.end_time.has_value());
  EXPECT_FALSE(r.scene->operator_script.abort_time.has_value());
}

// The operator's end button and the station's abort in the script: seconds, not negative.
TEST(TaskFileUnits, OperatorEndAndAbortTimes) {
  LoadResult r = loadString(kFull, "t.toml", {"operator.end_s=12.5", "operator.abort_s=30"});
  ASSERT_TRUE(r.ok()) << r.errorText();
  EXPECT_DOUBLE_EQ(*r.scene->operator_script.end_time, 12.5);
  EXPECT_DOUBLE_EQ(*r.scene->operator_script.abort_time, 30.0);
  LoadResult bad = loadString(kFull, "t.toml", {"operator.end_s=-1"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.errorText().find("end_s"), std::string::npos) << bad.errorText();
}

TEST(TaskFileUnits, NewtonPerSecond) {
  EXPECT_DOUBLE_EQ(units::newtonPerSToNewtonPerS(3.0), 3.0);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.monitor.endForceVel, 3.0);
}

TEST(TaskFileUnits, NewtonMillimetrePerSecond) {
  EXPECT_DOUBLE_EQ(units::nmmPerSToNmPerS(400.0), 0.4);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.monitor.endTorqueVel, 0.4);
}

TEST(TaskFileUnits, DegreeSquared) {
  EXPECT_DOUBLE_EQ(units::degSqToRadSq(1.0), kDeg * kDeg);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.jointSensor.jointSensorGain(4), 2 * kDeg * kDeg);
}

TEST(TaskFileUnits, Kilogram) {
  EXPECT_DOUBLE_EQ(units::kgToKg(4.87), 4.87);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.force.massProp.mass, 4.87);
}

TEST(TaskFileUnits, Unitless) {
  EXPECT_DOUBLE_EQ(units::unitless(0.5), 0.5);
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_DOUBLE_EQ(p.teleop.teleGains(5), 0.5);
  EXPECT_DOUBLE_EQ(p.teleop.reflectGains(3), 0.1);
}

TEST(TaskFileUnits, VelocityModeTimeVelVal) {
  std::string t = setLine(kFull, "timeVelSel", "timeVelSel = \"velocity\"");
  t = setLine(t, "timeVelVal", "timeVelVal = 25.0\ntimeVelAngVal = 6.0");
  const auto& p = params(loadString(t, "t.toml"));
  EXPECT_EQ(p.trajectory.timeVelSel, gcmsc::TimeVelSel::kVelocity);
  EXPECT_DOUBLE_EQ(p.trajectory.timeVelVal, 0.025);  // mm/s -> m/s
  EXPECT_DOUBLE_EQ(p.trajectory.timeVelAngVal, 6 * kDeg);
}

// ---- transforms --------------------------------------------------------------------------

}  // namespace
