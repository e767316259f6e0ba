// The virtual force field in a teleoperation scene (tasks/field/card_teleop_field.toml, the card
// scene) through the whole stack: the scripted operator pushes 120 mm along the slot; with the
// field the gripper's fingers stay off the card chassis, with it off the monitor stops the
// primitive with obstacle_distance, and with neither the fingers reach the chassis.
#include <gtest/gtest.h>

#include <string>

#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

constexpr const char* kFile = "tasks/field/card_teleop_field.toml";

SimTask fieldTask() {
  const auto l = taskfile::loadFile(kFile);
  EXPECT_TRUE(l.ok()) << l.errorText();
  return l.ok() ? *simTaskOf(l) : SimTask{};
}

// The fingertips (the card's front edge) are 100 mm - depth in front of the chassis entrance,
// the tool sphere 10 mm around them: the core's distance, taken from the measured joints, agrees
// with the scene's own coordinate to the grasp's compliance.
void expectDistanceMatchesTheScene(const std::string& dir) {
  const auto rows = logColumns(dir, {"env", "obstacle_mm"});
  ASSERT_GT(rows.size(), 100u);
  for (const auto& row : rows) {
    EXPECT_NEAR(row[1], 100.0 - row[0] - 10.0, 1.5) << "depth " << row[0];
  }
}

RunResult runField(double period_s, const std::string& out) {
  return runPaper(fieldTask(), period_s, out);
}

void expectFieldHolds(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  ASSERT_TRUE(r.field);
  EXPECT_GT(r.obstacle_min_mm, 10.0);  // never within the safety distance
  EXPECT_GT(r.obstacle_min_mm, 15.0);  // held near the 20 mm rest point of the file's gain
  EXPECT_LT(r.obstacle_min_mm, 30.0);  // ... after the operator brought it inside the field
  EXPECT_GT(r.max_field_vel_mm_s, 5.0);
  EXPECT_LT(r.env_max, 80.0);  // the card short of the pins (94 mm)
  EXPECT_GT(r.env_max, 55.0);  // but well in, past card_insertion's 50 mm
}

TEST(FieldScene, TheFieldKeepsTheFingersOffTheChassisAt10ms) {
  const std::string dir = ::testing::TempDir() + "gcmsc_field10";
  const RunResult r = runField(0.010, dir);
  expectFieldHolds(r);
  expectDistanceMatchesTheScene(dir);
  // After the script ends (13 s) the field eases the tool back out, never beyond its reach.
  EXPECT_GT(r.obstacle_final_mm, r.obstacle_min_mm + 2.0);
  EXPECT_LT(r.obstacle_final_mm, 40.0);
}

TEST(FieldScene, TheFieldKeepsTheFingersOffTheChassisAt1ms) {
  const RunResult r = runField(0.001, "");
  expectFieldHolds(r);
}

TEST(FieldScene, WithoutTheFieldTheMonitorStopsTheOperatorWithItsOwnCode) {
  SimTask t = fieldTask();
  t.task.params.fusion.field = false;  // the monitor stays on
  const std::string dir = ::testing::TempDir() + "gcmsc_nofield10";
  const RunResult r = runPaper(t, 0.010, dir);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "obstacle_distance");
  EXPECT_EQ(r.status.result, GcmscResult::kObstacleDistance);
  EXPECT_LT(r.status.obstacle_distance, 0.010);
  EXPECT_GT(r.status.obstacle_distance, 0.009);  // stopped on the first cycle below
  EXPECT_LT(r.t_end_s, 13.0);                    // before the operator's push was over
  EXPECT_DOUBLE_EQ(r.max_field_vel_mm_s, 0.0);
  expectDistanceMatchesTheScene(dir);
}

TEST(FieldScene, WithNeitherTheFingersReachTheChassis) {
  SimTask t = fieldTask();
  t.task.params.fusion.field = false;
  t.task.params.field.fieldMonitor = false;
  const RunResult r = runPaper(t, 0.010, "");
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_FALSE(r.field);       // nothing computed: the pins stop the card
  EXPECT_GT(r.env_max, 93.5);  // 100 - 93.5 - 10 mm: the finger sphere into the chassis face
}

TEST(FieldScene, TheOperatorScriptPushes120mmAlongTheSlot) {
  const auto l = taskfile::loadFile(kFile);
  ASSERT_TRUE(l.ok()) << l.errorText();
  const Vec3 d_world = scriptedGripTravelMm(l, 20.0);
  EXPECT_NEAR(d_world.x(), 120.0, 0.5);
  EXPECT_NEAR(d_world.y(), 0.0, 1.0);
  EXPECT_NEAR(d_world.z(), 0.0, 1.0);
}

}  // namespace
}  // namespace gcmsc::sim
