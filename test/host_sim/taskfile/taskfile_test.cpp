// Task files: the full file loads, transforms in both rotation forms, every kind of error with
// file, line and key, validate() failures mapped back to the file, operator scripts (units:
// units_test.cpp; the paper's files: paper_tasks_test.cpp).
#include <gtest/gtest.h>

#include <dirent.h>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/gcmsc/monitors.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/taskfile/units.hpp"
#include "test/host_sim/taskfile/taskfile_fixture.hpp"

namespace {

using namespace taskfile_test;  // NOLINT(google-build-using-namespace): the fixture's helpers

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

// Paper Sec. III: "trTnDest is the constant transform used to specify the nominal destination of
// the TN frame (is the expected value of the trTn transform at the end of nominal motion)".
TEST(TaskFileTransform, TrTnDestIsThePapersAbsoluteDestination) {
  std::string t = setLine(kFull, "trTnDestRelative",
                          "trTnDest = { translation_mm = [500, 0, 300], rpy_deg = [180, 0, 0] }");
  const auto& q = params(loadString(t, "t.toml"));
  EXPECT_FALSE(q.trajectory.destIsRelative);
  EXPECT_DOUBLE_EQ(q.trajectory.trTnDest.translation().x(), 0.5);
  EXPECT_DOUBLE_EQ(q.trajectory.trTnDest.translation().z(), 0.3);
}

TEST(TaskFileTransform, TrTnDestRelativeIsTheNamedExtension) {
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_TRUE(p.trajectory.destIsRelative);
  EXPECT_DOUBLE_EQ(p.trajectory.trTnDest.translation().z(), 0.05);
  // trSense is not given: it is trForce (the paper: FORCE and SENSE usually coincide).
  EXPECT_TRUE(p.force.trSense.isApprox(p.force.trForce));
}

TEST(TaskFileTransform, BothDestinationKeysIsAnError) {
  std::string t = setLine(kFull, "trTnDestRelative",
                          "trTnDest = { translation_mm = [500, 0, 300] }\n"
                          "trTnDestRelative = { translation_mm = [0, 0, 50] }");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.trTnDestRelative", lineOf(t, "trTnDestRelative ="), "not both");
}

TEST(TaskFileTransform, TheOldRelativeFieldNamesTheExtensionKey) {
  std::string t = setLine(kFull, "trTnDestRelative",
                          "trTnDest = { relative = true, translation_mm = [0, 0, 50] }");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.trTnDest.relative", lineOf(t, "trTnDest ="),
                 "is the extension key trajectory.trTnDestRelative");
}

TEST(TaskFileTransform, ADestinationIsRequiredWithTheTrajectoryOn) {
  std::string t = setLine(kFull, "trTnDestRelative", "");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.trTnDest", lineOf(t, "[trajectory]"), "or the extension");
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

TEST(TaskFileTransform, RelativeIsNotATransformKey) {
  std::string t = setLine(kFull, "trNom", "trNom = { relative = true }");
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "trajectory.trNom.relative", lineOf(t, "trNom ="), "not a transform key");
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

// An empty key is legal TOML; as an unknown key it is named "" (alone or inside a section).
TEST(TaskFileErrors, UnknownEmptyKey) {
  std::string t = kFull + "\n[\"\"]\na = 1\n";
  LoadResult r = loadString(t, "t.toml");
  expectOneError(r, "\"\"", lineOf(t, "[\"\"]"), "unknown key");
  t = kFull + "\n[sensor.\"\"]\n";
  r = loadString(t, "t.toml");
  expectOneError(r, "sensor.\"\"", lineOf(t, "[sensor.\"\"]"), "unknown key");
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

// Paper Sec. V: "Each termination condition is calculated as a moving average of data sampled
// each 200 ms over a window of testTime ms."
TEST(TaskFileTestTime, IsInMsAndConvertedOnce) {
  std::string t = setLine(kFull, "testTime", "testTime = 1400");
  const auto& p = params(loadString(t, "t.toml"));
  EXPECT_DOUBLE_EQ(p.monitor.testTime, 1.4);
}

TEST(TaskFileTestTime, ANonMultipleOf200msKeepsTheWholeSamplesInsideIt) {
  std::string t = setLine(kFull, "testTime", "testTime = 1100");
  LoadResult r = loadString(t, "t.toml");
  ASSERT_TRUE(r.ok()) << r.errorText();
  EXPECT_DOUBLE_EQ(r.task->params.monitor.testTime, 1.1);
  EXPECT_EQ(gcmsc::monitorWindowSamples(r.task->params.monitor.testTime), 5u);
}

TEST(TaskFileTestTime, BelowOneSampleIsAnEmptyWindowNamedAtItsKey) {
  for (const char* v : {"150", "199.9", "0.2"}) {  // 0.2: seconds written where ms belong
    std::string t = setLine(kFull, "testTime", std::string("testTime = ") + v);
    LoadResult r = loadString(t, "t.toml");
    expectOneError(r, "monitor.testTime", lineOf(t, "testTime ="), "empty window");
  }
  std::string t = setLine(kFull, "testTime", "testTime = 200");
  EXPECT_TRUE(loadString(t, "t.toml").ok());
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
  // A selected window too long for the ring buffer: 64 samples max = 12.8 s.
  std::string t = setLine(kFull, "testTime", "testTime = 13000");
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

}  // namespace
