// [sensor.field] and [[sensor.field.obstacle]]: the virtual force field in a task file, in the
// paper's units (mm, mm/s; the gain in mm^2 per 10 ms sample), converted once to SI, and its
// errors, each at its key and line, before anything runs.
#include <gtest/gtest.h>

#include <string>

#include "test/host_sim/taskfile/taskfile_fixture.hpp"

namespace {

using namespace taskfile_test;  // NOLINT(google-build-using-namespace): the fixture's helpers

const std::string kFieldSections = R"(
[sensor.field]
fieldGain = 2.0
maxFieldVel = 20
influenceDistance = 40
safetyDistance = 10
toolPoint = [0, 0, 200]
toolRadius = 15

[[sensor.field.obstacle]]
shape = "sphere"
center_mm = [500, -100, 50]
radius_mm = 30

[[sensor.field.obstacle]]
shape = "box"
frame = "nom"
center_mm = [0, 0, 120]
halfSize_mm = [50, 10, 85]

[[sensor.field.obstacle]]
shape = "plane"
center_mm = [0, 0, -200]
normal = [0, 0, 2]
)";

/// kFull with the field on and the sections above before [monitor].
std::string withField(const std::string& sections = kFieldSections) {
  std::string t = setLine(kFull, "springs = true", "springs = true\nfield = true");
  const size_t m = t.find("[monitor]");
  return t.substr(0, m) + sections.substr(1) + "\n" + t.substr(m);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(TaskFileField, LoadsInTheFileUnitsConvertedToSi) {
  EXPECT_DOUBLE_EQ(units::mmSqToMSq(2.0), 2e-6);
  const auto& p = params(loadString(withField(), "t.toml"));
  EXPECT_TRUE(p.fusion.field);
  const gcmsc::FieldParams& f = p.field;
  EXPECT_DOUBLE_EQ(f.fieldGain, 2e-6);  // mm^2 -> m^2
  EXPECT_DOUBLE_EQ(f.maxFieldVel, 0.020);
  EXPECT_DOUBLE_EQ(f.influenceDistance, 0.040);
  EXPECT_TRUE(f.fieldMonitor);
  EXPECT_DOUBLE_EQ(f.safetyDistance, 0.010);
  EXPECT_DOUBLE_EQ(f.toolPoint.z(), 0.2);
  EXPECT_DOUBLE_EQ(f.toolRadius, 0.015);
  ASSERT_EQ(f.count, 3);
  EXPECT_EQ(f.obstacles[0].shape, gcmsc::ObstacleShape::kSphere);
  EXPECT_EQ(f.obstacles[0].frame, gcmsc::ObstacleFrame::kWorld);  // the default
  EXPECT_DOUBLE_EQ(f.obstacles[0].center.x(), 0.5);
  EXPECT_DOUBLE_EQ(f.obstacles[0].center.y(), -0.1);
  EXPECT_DOUBLE_EQ(f.obstacles[0].radius, 0.030);
  EXPECT_EQ(f.obstacles[1].shape, gcmsc::ObstacleShape::kBox);
  EXPECT_EQ(f.obstacles[1].frame, gcmsc::ObstacleFrame::kNom);
  EXPECT_DOUBLE_EQ(f.obstacles[1].halfSize.z(), 0.085);
  EXPECT_EQ(f.obstacles[2].shape, gcmsc::ObstacleShape::kPlane);
  EXPECT_DOUBLE_EQ(f.obstacles[2].center.z(), -0.2);
  EXPECT_DOUBLE_EQ(f.obstacles[2].normal.z(), 2.0);  // a direction, kept as written
}

TEST(TaskFileField, OffByDefaultAndTheMonitorOnlyWithItsDistance) {
  const auto& p = params(loadString(kFull, "t.toml"));
  EXPECT_FALSE(p.fusion.field);
  EXPECT_FALSE(p.field.fieldMonitor);
  EXPECT_EQ(p.field.count, 0);
  // The section without the source: distances for the monitor only.
  std::string t = replaced(withField(), "field = true", "field = false");
  const auto& q = params(loadString(t, "t.toml"));
  EXPECT_FALSE(q.fusion.field);
  EXPECT_TRUE(q.field.fieldMonitor);
  EXPECT_EQ(q.field.count, 3);
  t = replaced(withField(), "safetyDistance = 10\n", "");
  EXPECT_FALSE(params(loadString(t, "t.toml")).field.fieldMonitor);
}

TEST(TaskFileField, FieldOnWithoutItsSection) {
  const std::string t = setLine(kFull, "springs = true", "springs = true\nfield = true");
  expectOneError(loadString(t, "t.toml"), "fusion.field", lineOf(t, "field = true"),
                 "[sensor.field]");
}

TEST(TaskFileField, NegativeSizesAreErrorsAtTheirKey) {
  std::string t = replaced(withField(), "radius_mm = 30", "radius_mm = -30");
  expectOneError(loadString(t, "t.toml"), "sensor.field.obstacle[0].radius_mm",
                 lineOf(t, "radius_mm = -30"), ">= 0");
  t = replaced(withField(), "halfSize_mm = [50, 10, 85]", "halfSize_mm = [50, -10, 85]");
  expectOneError(loadString(t, "t.toml"), "sensor.field.obstacle[1].halfSize_mm[1]",
                 lineOf(t, "halfSize_mm"), ">= 0");
  t = replaced(withField(), "toolRadius = 15", "toolRadius = -1");
  expectOneError(loadString(t, "t.toml"), "sensor.field.toolRadius", lineOf(t, "toolRadius"),
                 ">= 0");
}

TEST(TaskFileField, SafetyDistanceMustLieInsideTheField) {
  const std::string t = replaced(withField(), "safetyDistance = 10", "safetyDistance = 40");
  expectOneError(loadString(t, "t.toml"), "sensor.field.safetyDistance",
                 lineOf(t, "safetyDistance = 40"), "out_of_range (safetyDistance)");
}

TEST(TaskFileField, AtMostSixObstacles) {
  std::string extra;
  for (int i = 0; i < 4; ++i) {
    extra += "\n[[sensor.field.obstacle]]\nshape = \"sphere\"\ncenter_mm = [0, 0, " +
             std::to_string(i) + "]\nradius_mm = 1\n";
  }
  const std::string t = withField(kFieldSections + extra);
  const LoadResult r = loadString(t, "t.toml");
  ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
  EXPECT_EQ(r.errors[0].key, "sensor.field.obstacle[6]");
  EXPECT_NE(r.errors[0].message.find("at most 6"), std::string::npos) << r.errorText();
  EXPECT_FALSE(r.task.has_value());
}

TEST(TaskFileField, ShapeKeysAndNames) {
  // A key of another shape is unknown for this one.
  std::string t = replaced(withField(), "radius_mm = 30", "radius_mm = 30\nnormal = [1, 0, 0]");
  expectOneError(loadString(t, "t.toml"), "sensor.field.obstacle[0].normal",
                 lineOf(t, "normal = [1, 0, 0]"), "unknown key");
  t = replaced(withField(), "frame = \"nom\"", "frame = \"base\"");
  expectOneError(loadString(t, "t.toml"), "sensor.field.obstacle[1].frame",
                 lineOf(t, "frame = \"base\""), "world");
  t = replaced(withField(), "normal = [0, 0, 2]", "normal = [0, 0, 0]");
  expectOneError(loadString(t, "t.toml"), "sensor.field.obstacle[2].normal",
                 lineOf(t, "normal = [0, 0, 0]"), "zero");
  t = replaced(withField(), "halfSize_mm = [50, 10, 85]\n", "");
  expectOneError(loadString(t, "t.toml"), "sensor.field.obstacle[1].halfSize_mm",
                 lineOf(t, "frame = \"nom\"") - 2, "missing");
}

TEST(TaskFileField, CoreRejectionsNameTheObstacle) {
  // 200 m away: beyond what validate() accepts for a robot-arm scene; named at its table.
  const std::string t =
      replaced(withField(), "center_mm = [500, -100, 50]", "center_mm = [200000, 0, 0]");
  const LoadResult r = loadString(t, "t.toml");
  ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
  EXPECT_EQ(r.errors[0].key, "sensor.field.obstacle[0]");
  EXPECT_EQ(r.errors[0].line, lineOf(t, "[[sensor.field.obstacle]]"));
  EXPECT_NE(r.errors[0].message.find("out_of_range (obstacle.center)"), std::string::npos)
      << r.errorText();
  // The field on with a zero gain.
  const std::string z = replaced(withField(), "fieldGain = 2.0", "fieldGain = 0");
  expectOneError(loadString(z, "t.toml"), "sensor.field.fieldGain", lineOf(z, "fieldGain = 0"),
                 "selected_zero_gain");
}

}  // namespace
