// Task files: conversion of every unit (one test each), every kind of error with file, line and
// key, validate() failures mapped back to the file, and every file under tasks/paper/.
#include <gtest/gtest.h>

#include <dirent.h>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/taskfile/units.hpp"

namespace {

using gcmsc::ParamField;
using gcmsc::taskfile::loadFile;
using gcmsc::taskfile::LoadResult;
using gcmsc::taskfile::loadString;
namespace units = gcmsc::taskfile::units;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A valid file that turns every source and monitor on, so every key is exercised.
const std::string kFull = R"([task]
name = "full"
env = "free"
notes = "every key"
gripper = "none"

[system]
cartesianPeriod = 0.010
maxSensorAge = 0.004
trBase = { translation_mm = [0, 0, 0], rpy_deg = [0, 0, 0] }

[fusion]
trajectory = true
force = true
dither = true
teleop = true
jointSensor = true
springs = true

[trajectory]
trNom = { translation_mm = [10, 20, 30], rpy_deg = [0, 0, 90] }
trTnDest = { relative = true, translation_mm = [0, 0, 50], rpy_deg = [0, 0, 0] }
timeVelSel = "time"
timeVelVal = 2.0
accTime = 0.5

[sensor.force]
massProp = { mass_kg = 4.87, com_mm = [-90.3, -4.5, 336.6] }
trForce = { translation_mm = [0, 0, 400], rpy_deg = [0, 0, 0] }
deadZone = [1, 2, 3, 100, 200, 300]
selVectFc = [1, 1, 1, 1, 1, 1]
forceSetpoints = [0, 0, 15, 0, 0, 6000]
forceGains = [0.02, 0.02, 0.02, 0.00001, 0.00001, 0.00003]
maxForceVel = [30, 30, 30, 5, 5, 5]

[sensor.dither]
trDither = { translation_mm = [0, 0, 0], axis = [0, 0, 1], angle_deg = 0 }
ditherMag = [1, 0, 0, 2, 0, 0]
ditherPeriod = [0.5, 1, 1, 2, 1, 1]
ditherWave = "sine"

[sensor.teleop]
teleMode = "camera"
trTeleop = { translation_mm = [0, 0, 290], rpy_deg = [0, 0, 0] }
trCamera = { translation_mm = [-1000, 0, 800], rpy_deg = [-90, 0, -90] }
selVectTp = [1, 1, 0, 0, 0, 1]
teleGains = [1, 1, 1, 1, 1, 0.5]
maxTelVel = [30, 30, 30, 10, 10, 10]
forceReflection = true
reflectGains = [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
maxReflectTorque = [500, 500, 500, 100, 100, 100]

[sensor.joint]
jointSensorGain = [1, 1, 1, 1, 2, 1]
jointSensorZone = [10, 10, 10, 10, 10, 10]
maxJointSensorVel = [5, 5, 5, 5, 5, 5]
singularities = false

[sensor.springs]
selVectSp = [1, 1, 1, 1, 1, 1]
springGains = [0.007, 0.007, 0.007, 0.015]
maxSpringVel = [10, 10, 10, 5]

[monitor]
posThreshold = 160
orientThreshold = 90
forceThreshold = 100
torqueThreshold = 10000
jSafetyLimit = [1, 1, 1, 1, 2, 1]
select = ["endTransErr", "endAngErr", "endTransVel", "endAngVel", "endForceErr", "endTorqueErr", "endForceVel", "endTorqueVel"]
testTime = 1.0
endTransErr = 2
endAngErr = 0.1
endTransVel = 1
endAngVel = 0.1
endForceErr = 2
endTorqueErr = 500
endForceVel = 3
endTorqueVel = 400
endTime = 20

[operator]
segments = [
  { t0_s = 1.0, t1_s = 3.0, joint = 6, delta_deg = 30.0 },
  { t0_s = 2.0, t1_s = 4.0, joint = 1, delta_deg = -10.0 },
]
stop_s = 25
)";

/// Replaces the whole line that starts with `key` (the first one from `after`) by `line`.
std::string setLine(std::string text, const std::string& key, const std::string& line,
                    const std::string& after = "") {
  size_t from = after.empty() ? 0 : text.find(after);
  EXPECT_NE(from, std::string::npos) << after;
  size_t p = text.find("\n" + key, from);
  EXPECT_NE(p, std::string::npos) << key;
  size_t e = text.find('\n', p + 1);
  return text.substr(0, p + 1) + line + text.substr(e);
}
std::string dropLine(const std::string& text, const std::string& key,
                     const std::string& after = "") {
  std::string t = setLine(text, key, "", after);
  return t;
}
/// 1-based line of the first occurrence of s in text.
int lineOf(const std::string& text, const std::string& s) {
  size_t p = text.find(s);
  EXPECT_NE(p, std::string::npos) << s;
  int line = 1;
  for (size_t i = 0; i < p; ++i) line += text[i] == '\n';
  return line;
}

const gcmsc::GcmscParams& params(const LoadResult& r) {
  EXPECT_TRUE(r.ok()) << r.errorText();
  static gcmsc::GcmscParams empty;
  return r.ok() ? r.task->params : empty;
}

/// Expects exactly one error, on `key` at `line`, whose message contains `what`.
void expectOneError(const LoadResult& r, const std::string& key, int line,
                    const std::string& what) {
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
  EXPECT_EQ(r.errors[0].file, "t.toml");
  EXPECT_EQ(r.errors[0].key, key) << r.errorText();
  EXPECT_EQ(r.errors[0].line, line) << r.errorText();
  EXPECT_NE(r.errors[0].message.find(what), std::string::npos) << r.errorText();
}

TEST(TaskFile, FullFileLoads) {
  LoadResult r = loadString(kFull, "t.toml");
  ASSERT_TRUE(r.ok()) << r.errorText();
  EXPECT_EQ(r.task->name, "full");
  EXPECT_EQ(r.scene->env, "free");
  EXPECT_EQ(r.task->notes, "every key");
  EXPECT_TRUE(r.task->params.fusion.dither);
  EXPECT_EQ(r.task->params.dither.ditherWave, gcmsc::DitherWave::kSine);
  EXPECT_EQ(r.task->params.teleop.teleMode, gcmsc::TeleMode::kCamera);
  EXPECT_FALSE(r.task->params.jointSensor.singularities);
  EXPECT_TRUE(r.task->params.teleop.forceReflection);
  EXPECT_EQ(r.task->params.monitor.select, 0xFF);
  EXPECT_TRUE(r.task->params.monitor.posMonitor && r.task->params.monitor.orientMonitor &&
              r.task->params.monitor.forceMonitor && r.task->params.monitor.torqueMonitor &&
              r.task->params.monitor.jSafetyMonitor);
  const auto& sel = r.task->params.teleop.selVectTp;
  EXPECT_TRUE(sel[0] && sel[1] && !sel[2] && !sel[3] && !sel[4] && sel[5]);
}

TEST(TaskFileScene, NumbersAreKeptWithTheirPlace) {
  LoadResult r =
      loadString(kFull + "\n[scene]\ndoor_open_deg = 30.0\ncard_travel_mm = -2\n", "t.toml");
  ASSERT_TRUE(r.ok()) << r.errorText();
  ASSERT_EQ(r.scene->values.size(), 2u);
  EXPECT_DOUBLE_EQ(r.scene->values.at("door_open_deg").value, 30.0);
  EXPECT_DOUBLE_EQ(r.scene->values.at("card_travel_mm").value, -2.0);
  EXPECT_GT(r.scene->values.at("card_travel_mm").line, r.scene->values.at("door_open_deg").line);
}

TEST(TaskFileScene, ANonNumberIsAnErrorAtItsKey) {
  LoadResult r = loadString(kFull + "\n[scene]\ndoor_open_deg = \"open\"\n", "t.toml");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
  EXPECT_EQ(r.errors[0].key, "scene.door_open_deg");
}

// ---- one test per unit: the value lands in SI in the right field -------------------------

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

TEST(TaskFileUnits, Second) {
  EXPECT_DOUBLE_EQ(units::secondToSecond(2.5), 2.5);
  LoadResult r = loadString(kFull, "t.toml");
  const auto& p = params(r);
  EXPECT_DOUBLE_EQ(p.system.cartesianPeriod, 0.010);
  EXPECT_DOUBLE_EQ(p.system.maxSensorAge, 0.004);
  EXPECT_DOUBLE_EQ(p.trajectory.timeVelVal, 2.0);
  EXPECT_DOUBLE_EQ(p.trajectory.accTime, 0.5);
  EXPECT_DOUBLE_EQ(p.monitor.testTime, 1.0);  // seconds in task files (see tasks/README.md)
  EXPECT_DOUBLE_EQ(p.monitor.endTime, 20.0);
  EXPECT_DOUBLE_EQ(p.dither.ditherPeriod(0), 0.5);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.scene->operator_script.segments[0].t0, 1.0);
  EXPECT_DOUBLE_EQ(r.scene->operator_script.segments[0].t1, 3.0);
  EXPECT_DOUBLE_EQ(*r.scene->operator_script.stop_time, 25.0);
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

TEST(TaskFileTransform, RpyIsRzRyRx) {
  // rpy (90, 0, 90): R = Rz(90) Ry(0) Rx(90). Rx(90) takes y -> z; Rz(90) leaves z: y -> z.
  // And x -> (Rz(90)) y.
  std::string t =
      setLine(kFull, "trNom", "trNom = { translation_mm = [0, 0, 0], rpy_deg = [90, 0, 90] }");
  const auto& p = params(loadString(t, "t.toml"));
  gcmsc::Vec3 y = p.trajectory.trNom.linear() * gcmsc::Vec3::UnitY();
  gcmsc::Vec3 x = p.trajectory.trNom.linear() * gcmsc::Vec3::UnitX();
  EXPECT_NEAR((y - gcmsc::Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x - gcmsc::Vec3::UnitY()).norm(), 0.0, 1e-15);
}

TEST(TaskFileTransform, AxisAngleForm) {
  std::string t = setLine(
      kFull, "trNom", "trNom = { translation_mm = [1, 2, 3], axis = [0, 0, 2], angle_deg = 90 }");
  const auto& p = params(loadString(t, "t.toml"));
  gcmsc::Vec3 x = p.trajectory.trNom.linear() * gcmsc::Vec3::UnitX();
  EXPECT_NEAR((x - gcmsc::Vec3::UnitY()).norm(), 0.0, 1e-15);  // axis normalised
  EXPECT_DOUBLE_EQ(p.trajectory.trNom.translation().z(), 0.003);
}

TEST(TaskFileTransform, RpyOfAnOpticalCameraFrame) {
  // rpy (-90, 0, -90): camera z (viewing) = WORLD +x, image x = WORLD -y, image y = WORLD -z.
  const auto& p = params(loadString(kFull, "t.toml"));
  const gcmsc::Mat3 r = p.teleop.trCamera.linear();
  EXPECT_NEAR((r.col(2) - gcmsc::Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.col(0) - gcmsc::Vec3(0, -1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.col(1) - gcmsc::Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
}

TEST(TaskFileTransform, RelativeFlagAndDefaults) {
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_TRUE(p.trajectory.destIsRelative);
  EXPECT_DOUBLE_EQ(p.trajectory.trTnDest.translation().z(), 0.05);
  // trSense is not given: it is trForce (the paper: FORCE and SENSE usually coincide).
  EXPECT_TRUE(p.force.trSense.isApprox(p.force.trForce));
  std::string t = setLine(
      kFull, "trTnDest",
      "trTnDest = { relative = false, translation_mm = [500, 0, 300], rpy_deg = [180, 0, 0] }");
  const auto& q = params(loadString(t, "t.toml"));
  EXPECT_FALSE(q.trajectory.destIsRelative);
  EXPECT_DOUBLE_EQ(q.trajectory.trTnDest.translation().x(), 0.5);
}

TEST(TaskFileTransform, BothRotationFormsIsAnError) {
  std::string t =
      setLine(kFull, "trNom", "trNom = { rpy_deg = [0, 0, 0], axis = [0, 0, 1], angle_deg = 5 }");
  LoadResult r = loadString(t, "t.toml");
  EXPECT_FALSE(r.ok());
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0].key, "trajectory.trNom");
  EXPECT_EQ(r.errors[0].line, lineOf(t, "trNom ="));
}

TEST(TaskFileTransform, ZeroAxisIsAnError) {
  std::string t = setLine(kFull, "trNom", "trNom = { axis = [0, 0, 0], angle_deg = 5 }");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.trNom.axis", lineOf(t, "trNom ="), "non-zero");
}

TEST(TaskFileTransform, RelativeOnlyWhereAllowed) {
  std::string t = setLine(kFull, "trNom", "trNom = { relative = true }");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.trNom.relative", lineOf(t, "trNom ="), "unknown key");
}

// ---- errors: file, line, key; nothing runs -----------------------------------------------

TEST(TaskFileErrors, UnknownKeyInSection) {
  std::string t =
      setLine(kFull, "forceGains",
              "forceGains = [0.02, 0.02, 0.02, 0.00001, 0.00001, 0.00003]\nforceGain = 3");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "sensor.force.forceGain", lineOf(t, "forceGain = 3"), "unknown key");
  EXPECT_FALSE(r.task.has_value());
}

TEST(TaskFileErrors, UnknownSection) {
  std::string t = kFull + "\n[sensor.forcex]\na = 1\n";
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "sensor.forcex", lineOf(t, "[sensor.forcex]"), "unknown key");
  t = kFull + "\n[monitors]\nposThreshold = 1\n";
  r = loadString(t, "t.toml");
  expectOneError(r, "monitors", lineOf(t, "[monitors]"), "unknown key");
}

TEST(TaskFileErrors, MissingRequiredKey) {
  std::string t = dropLine(kFull, "forceGains");
  LoadResult r = loadString(t, "t.toml");
  // A missing key is reported at its section's header line.
  expectOneError(r, "sensor.force.forceGains", lineOf(t, "[sensor.force]"), "missing");
  EXPECT_FALSE(r.ok());
}

TEST(TaskFileErrors, MissingRequiredSection) {
  std::string t = kFull;
  size_t a = t.find("[monitor]"), b = t.find("[operator]");
  t = t.substr(0, a) + t.substr(b);
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "monitor", 1, "missing");
}

TEST(TaskFileErrors, SourceOnWithoutSection) {
  std::string t = kFull;
  size_t a = t.find("[sensor.dither]"), b = t.find("[sensor.teleop]");
  t = t.substr(0, a) + t.substr(b);
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "fusion.dither", lineOf(t, "dither = true"), "[sensor.dither]");
}

TEST(TaskFileErrors, SelectedConditionNeedsItsLimit) {
  std::string t = dropLine(kFull, "endTorqueVel");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "monitor.endTorqueVel", lineOf(t, "[monitor]"), "missing");
}

TEST(TaskFileErrors, WrongType) {
  std::string t = setLine(kFull, "posThreshold", "posThreshold = \"160\"");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "monitor.posThreshold", lineOf(t, "posThreshold ="), "expected a number");
  t = setLine(kFull, "trajectory = true", "trajectory = 1");
  r = loadString(t, "t.toml");
  expectOneError(r, "fusion.trajectory", lineOf(t, "trajectory = 1"), "true or false");
  t = setLine(kFull, "trForce", "trForce = [0, 0, 400]");
  r = loadString(t, "t.toml");
  expectOneError(r, "sensor.force.trForce", lineOf(t, "trForce ="), "expected a transform");
}

TEST(TaskFileErrors, WrongTypeInsideAnArrayNamesTheElement) {
  std::string t = setLine(kFull, "forceGains",
                          "forceGains = [0.02, 0.02,\n  \"x\", 0.00001, 0.00001, 0.00003]");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "sensor.force.forceGains[2]", lineOf(t, "\"x\""), "expected a number");
}

TEST(TaskFileErrors, WrongLength) {
  std::string t = setLine(kFull, "springGains", "springGains = [0.007, 0.007, 0.007]");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "sensor.springs.springGains", lineOf(t, "springGains ="), "expected 4");
}

TEST(TaskFileErrors, OutOfRange) {
  std::string t =
      setLine(kFull, "forceGains", "forceGains = [0.02, 0.02, -0.02, 0.00001, 0.00001, 0.00003]");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "sensor.force.forceGains[2]", lineOf(t, "forceGains ="), "out of range");
  t = setLine(kFull, "springGains", "springGains = [0.007, 0.007, 0.007, 1.0]");
  r = loadString(t, "t.toml");
  expectOneError(r, "sensor.springs.springGains[3]", lineOf(t, "springGains ="), "< 1");
  t = setLine(kFull, "selVectFc", "selVectFc = [1, 1, 2, 1, 1, 1]");
  r = loadString(t, "t.toml");
  expectOneError(r, "sensor.force.selVectFc[2]", lineOf(t, "selVectFc ="), "0 or 1");
  t = setLine(kFull, "  { t0_s = 2.0",
              "  { t0_s = 2.0, t1_s = 4.0, joint = 7, delta_deg = -10.0 },");
  r = loadString(t, "t.toml");
  expectOneError(r, "operator.segments[1].joint", lineOf(t, "joint = 7"), "out of range");
  t = setLine(kFull, "posThreshold", "posThreshold = nan");
  r = loadString(t, "t.toml");
  expectOneError(r, "monitor.posThreshold", lineOf(t, "posThreshold ="), "not finite");
  t = setLine(kFull, "posThreshold", "posThreshold = 0");
  r = loadString(t, "t.toml");
  expectOneError(r, "monitor.posThreshold", lineOf(t, "posThreshold ="), "> 0");
}

TEST(TaskFileErrors, BadName) {
  std::string t = setLine(kFull, "env", "env = \"moon\"");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "task.env", lineOf(t, "env ="), "not one of");
  t = setLine(kFull, "teleMode", "teleMode = \"Camera\"");
  r = loadString(t, "t.toml");
  expectOneError(r, "sensor.teleop.teleMode", lineOf(t, "teleMode ="), "not one of");
  t = setLine(kFull, "select", "select = [\"endAngErr\", \"endAngleErr\"]");
  r = loadString(t, "t.toml");
  expectOneError(r, "monitor.select[1]", lineOf(t, "select ="), "not one of");
  t = setLine(kFull, "select", "select = [\"endAngErr\", \"endAngErr\"]");
  r = loadString(t, "t.toml");
  expectOneError(r, "monitor.select[1]", lineOf(t, "select ="), "twice");
}

TEST(TaskFileErrors, OperatorSegmentOrder) {
  std::string t = setLine(kFull, "  { t0_s = 1.0",
                          "  { t0_s = 3.0, t1_s = 3.0, joint = 6, delta_deg = 30.0 },");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "operator.segments[0].t1_s", lineOf(t, "{ t0_s = 3.0"), "later");
}

TEST(TaskFileErrors, SyntaxError) {
  std::string t = setLine(kFull, "accTime", "accTime = = 0.5");
  LoadResult r = loadString(t, "t.toml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, lineOf(t, "accTime ="));
  EXPECT_NE(r.errors[0].message.find("TOML syntax"), std::string::npos);
  EXPECT_FALSE(r.ok());
}

TEST(TaskFileErrors, SeveralErrorsAreAllReported) {
  std::string t = setLine(kFull, "posThreshold", "posThreshold = -1");
  t = setLine(t, "endTime", "endTime = \"long\"");
  t = setLine(t, "ditherWave", "ditherWave = \"saw\"");
  LoadResult r = loadString(t, "t.toml");
  EXPECT_EQ(r.errors.size(), 3u) << r.errorText();
  // "file:line:column: key: message"
  EXPECT_NE(r.errorText().find("t.toml:" + std::to_string(lineOf(t, "posThreshold =")) + ":"),
            std::string::npos)
      << r.errorText();
}

TEST(TaskFileErrors, MissingFile) {
  LoadResult r = loadFile("/nonexistent/task.toml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].file, "/nonexistent/task.toml");
  EXPECT_FALSE(r.ok());
}

// ---- validate() after conversion: the failing field, at its line -------------------------

TEST(TaskFileValidate, TestTimeNotAMultipleOf200ms) {
  std::string t = setLine(kFull, "testTime", "testTime = 0.3");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "monitor.testTime", lineOf(t, "testTime ="), "not_multiple_of_200ms");
}

TEST(TaskFileValidate, SelectedForceDofWithZeroGain) {
  std::string t =
      setLine(kFull, "forceGains", "forceGains = [0.02, 0.02, 0.02, 0, 0.00001, 0.00003]");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "sensor.force.forceGains[3]", lineOf(t, "forceGains ="), "selected_zero_gain");
}

TEST(TaskFileValidate, ProfileTooShort) {
  std::string t = setLine(kFull, "accTime", "accTime = 1.5");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.accTime", lineOf(t, "accTime ="), "profile_too_short");
}

TEST(TaskFileValidate, CartesianPeriodNotWholeMs) {
  std::string t = setLine(kFull, "cartesianPeriod", "cartesianPeriod = 0.0015");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "system.cartesianPeriod", lineOf(t, "cartesianPeriod ="), "not_whole_ms");
}

TEST(TaskFileValidate, DefaultedFieldIsReportedAtItsSection) {
  // testTime is optional when select is empty; its default (1 s) is valid, so make the
  // selected window too long instead: 64 samples max = 12.8 s.
  std::string t = setLine(kFull, "testTime", "testTime = 13.0");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "monitor.testTime", lineOf(t, "testTime ="), "window_too_long");
}

TEST(TaskFileValidate, EveryFieldHasAKey) {
  for (int f = static_cast<int>(ParamField::kTrBase);
       f <= static_cast<int>(ParamField::kEndTorqueVel); ++f) {
    std::string k = gcmsc::taskfile::keyFor(static_cast<ParamField>(f));
    EXPECT_FALSE(k.empty()) << f;
    // The key's last component is the paper's name validate() reports (massProp.* aside).
    std::string name = gcmsc::toString(static_cast<ParamField>(f));
    if (name.rfind("massProp", 0) != 0) {
      EXPECT_EQ(k.substr(k.size() - name.size()), name) << k;
    }
  }
}

// ---- operator script ---------------------------------------------------------------------

TEST(TaskFileOperator, OffsetsAreLinearAndAdd) {
  LoadResult r = loadString(kFull, "t.toml");
  ASSERT_TRUE(r.ok()) << r.errorText();
  const auto& o = r.scene->operator_script;
  ASSERT_EQ(o.segments.size(), 2u);
  EXPECT_EQ(o.segments[0].joint, 5);  // file joint 6 -> index 5
  EXPECT_DOUBLE_EQ(o.segments[0].delta, 30 * kDeg);
  EXPECT_DOUBLE_EQ(o.offsetAt(0.5)(5), 0.0);
  EXPECT_NEAR(o.offsetAt(2.0)(5), 15 * kDeg, 1e-15);
  EXPECT_NEAR(o.offsetAt(3.0)(0), -5 * kDeg, 1e-15);
  EXPECT_NEAR(o.offsetAt(10.0)(5), 30 * kDeg, 1e-15);
  EXPECT_NEAR(o.offsetAt(10.0)(0), -10 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(o.offsetAt(10.0)(2), 0.0);
}

// ---- every paper task file loads and validates -------------------------------------------

std::vector<std::string> paperFiles() {
  std::vector<std::string> out;
  std::string dir = std::string(GCMSC_SOURCE_DIR) + "/tasks/paper";
  DIR* d = opendir(dir.c_str());
  EXPECT_NE(d, nullptr) << dir;
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".toml") out.push_back(dir + "/" + n);
  }
  closedir(d);
  return out;
}

TEST(PaperTasks, EveryFileLoadsAndValidates) {
  std::vector<std::string> files = paperFiles();
  EXPECT_EQ(files.size(), 16u);  // the sixteen parameter sets of Sec. VIII
  std::set<std::string> names;
  for (const auto& f : files) {
    LoadResult r = loadFile(f);
    EXPECT_TRUE(r.ok()) << r.errorText();
    if (!r.ok()) continue;
    EXPECT_TRUE(gcmsc::validate(r.task->params).ok()) << f;
    // The file is named after the task.
    std::string base = f.substr(f.find_last_of('/') + 1);
    EXPECT_EQ(base, r.task->name + ".toml");
    EXPECT_TRUE(names.insert(r.task->name).second) << r.task->name;
  }
}

TEST(PaperTasks, EveryTaskStartsAndStepsAtAComfortablePosture) {
  // start() checks more than validate() (reachability of the destination from the current
  // joints); every paper task must start from an ordinary PUMA posture.
  gcmsc::JointVec<6> q;
  q << 0.1, -0.6, 0.4, 0.2, 0.7, 0.1;
  for (const auto& f : paperFiles()) {
    LoadResult r = loadFile(f);
    ASSERT_TRUE(r.ok()) << r.errorText();
    auto prim = std::make_unique<gcmsc::Gcmsc>(gcmsc::puma560::model());
    gcmsc::ValidationError e = prim->start(r.task->params, q);
    EXPECT_TRUE(e.ok()) << f << ": " << gcmsc::toString(e.field) << " "
                        << gcmsc::toString(e.reason);
    gcmsc::GcmscInputs in;
    in.q = q;
    in.wrench_valid = true;
    in.hand_valid = true;
    in.hand << 0.0, 0.785398, 0.0, 0.0, 0.785398, 0.0;
    gcmsc::GcmscOutputs out;
    EXPECT_EQ(prim->step(in, out), gcmsc::GcmscResult::kRunning) << f;
  }
}

TEST(PaperTasks, ThePapersNumbers) {
  std::string dir = std::string(GCMSC_SOURCE_DIR) + "/tasks/paper/";
  LoadResult oru = loadFile(dir + "oru_removal.toml");
  ASSERT_TRUE(oru.ok()) << oru.errorText();
  const auto& p = oru.task->params;
  EXPECT_DOUBLE_EQ(p.force.massProp.mass, 4.87);
  EXPECT_DOUBLE_EQ(p.force.massProp.com.y(), -0.0045);
  EXPECT_DOUBLE_EQ(p.force.trForce.translation().z(), 0.4);
  EXPECT_DOUBLE_EQ(p.force.forceSetpoints(2), 15.0);
  EXPECT_DOUBLE_EQ(p.force.maxForceVel(2), 0.030);
  EXPECT_DOUBLE_EQ(p.monitor.posThreshold, 0.160);
  EXPECT_TRUE(p.monitor.posMonitor);
  // Free motion under the 15 N error runs exactly at the 30 mm/s cap: 0.02 mm/N * 15 N per
  // 10 ms; that is why the paper's force never reaches its setpoint.
  EXPECT_NEAR(p.force.forceGains(2) * 15.0 / 0.010, p.force.maxForceVel(2), 1e-15);

  LoadResult bolt = loadFile(dir + "bolt_unscrew.toml");
  ASSERT_TRUE(bolt.ok()) << bolt.errorText();
  EXPECT_DOUBLE_EQ(bolt.task->params.force.forceSetpoints(5), 6.0);
  EXPECT_DOUBLE_EQ(bolt.task->params.monitor.orientThreshold, kPi / 2);

  LoadResult door = loadFile(dir + "door_open_auto.toml");
  ASSERT_TRUE(door.ok()) << door.errorText();
  const auto& d = door.task->params;
  EXPECT_EQ(d.monitor.select, gcmsc::select_bit::kEndAngErr);
  EXPECT_DOUBLE_EQ(d.monitor.endAngErr, 0.1 * kDeg);
  // NOM's Z is the hinge axis, and FORCE (at the knob) is trNom^-1 * Trans(0, 0, 200 mm).
  gcmsc::Transform knob = d.trajectory.trNom * d.force.trForce;
  EXPECT_NEAR((knob.translation() - gcmsc::Vec3(0, 0, 0.2)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(knob.linear().isApprox(gcmsc::Mat3::Identity(), 1e-12));
  Eigen::AngleAxisd dest(d.trajectory.trTnDest.linear());
  EXPECT_NEAR(dest.angle(), 30 * kDeg, 1e-12);

  LoadResult nos = loadFile(dir + "door_open_auto_nosprings.toml");
  ASSERT_TRUE(nos.ok()) << nos.errorText();
  EXPECT_EQ(nos.task->params.springs.springGains, gcmsc::Vec4::Zero());
  EXPECT_TRUE(nos.task->params.fusion.springs);

  LoadResult close = loadFile(dir + "door_close.toml");
  ASSERT_TRUE(close.ok()) << close.errorText();
  EXPECT_EQ(close.task->params.monitor.select,
            gcmsc::select_bit::kEndTransVel | gcmsc::select_bit::kEndAngVel);
  EXPECT_DOUBLE_EQ(close.task->params.monitor.endTransVel, 0.001);

  LoadResult dome = loadFile(dir + "dome_cleaning.toml");
  ASSERT_TRUE(dome.ok()) << dome.errorText();
  const auto& sel = dome.task->params.teleop.selVectTp;
  EXPECT_TRUE(sel[0] && sel[1] && !sel[2] && !sel[3] && !sel[4] && sel[5]);
  EXPECT_DOUBLE_EQ(dome.task->params.teleop.trTeleop.translation().z(), 0.290);
}

}  // namespace
