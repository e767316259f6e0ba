// The paper's door outcomes (Sec. VIII, figs 11-15) through the whole stack: task file ->
// Gcmsc -> servo -> MuJoCo plant, at the paper's 10 ms and at a 1 ms Cartesian period; and a
// diverging simulation stops with its own result code, keeping its log.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

void expectSpringsOutcome(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  // Paper: the door opened 30 deg and the ending segment stopped on endAngErr 0.1 deg.
  EXPECT_EQ(r.result, "end_conditions_met");
  EXPECT_LT(r.t_end_s, 20.0);  // before endTime (20 s after the 10 s nominal segment)
  EXPECT_GT(r.env_final, 29.5);
  EXPECT_LT(r.env_max, 30.5);
  EXPECT_LT(r.trdel_angle_deg, 0.1);
}

TEST(DoorPaperOutcomes, WithSpringsTheDoorOpens30DegAndStopsOnEndAngErrAt10ms) {
  expectSpringsOutcome(runPaper("door_open_auto", 0.010));
}

TEST(DoorPaperOutcomes, WithSpringsTheDoorOpens30DegAndStopsOnEndAngErrAt1ms) {
  expectSpringsOutcome(runPaper("door_open_auto", 0.001));
}

void expectNoSpringsOutcome(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_LT(r.env_max, 27.0);  // falls short of 30 deg (paper: 21.6)
  EXPECT_GT(r.env_max, 15.0);
  EXPECT_LT(r.env_final, r.env_max - 1.0);  // sags after the nominal segment
}

TEST(DoorPaperOutcomes, WithoutSpringsFallsShortAndSagsAt10ms) {
  expectNoSpringsOutcome(runPaper("door_open_auto_nosprings", 0.010));
}

TEST(DoorPaperOutcomes, WithoutSpringsFallsShortAndSagsAt1ms) {
  expectNoSpringsOutcome(runPaper("door_open_auto_nosprings", 0.001));
}

void expectCloseOutcome(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_conditions_met");  // endTransVel and endAngVel
  EXPECT_NEAR(r.env_start, 30.0, 0.5);
  EXPECT_LT(r.env_final, 0.5);  // closed (slightly into the seal)
  EXPECT_GT(r.env_min, -4.0);   // the seal's hard backstop was not reached
  EXPECT_LT(r.max_abs_force_z_n, 30.0);
}

TEST(DoorPaperOutcomes, ClosingBy32DegClosesTheDoorAt10ms) {
  expectCloseOutcome(runPaper("door_close", 0.010));
}

TEST(DoorPaperOutcomes, ClosingBy32DegClosesTheDoorAt1ms) {
  expectCloseOutcome(runPaper("door_close", 0.001));
}

TEST(DoorPaperOutcomes, TeleoperatedDoorFollowsTheGripRotation) {
  const RunResult r = runPaper("door_open_teleop", 0.010);
  ASSERT_TRUE(r.started) << r.error;
  // The operator rolls the grip 30 deg; force control (no springs) lets the door lag behind.
  EXPECT_GT(r.env_max, 15.0);
  EXPECT_LT(r.env_max, 31.0);
}

TEST(Runner, ADivergingSimulationStopsWithItsOwnCodeAndKeepsTheLog) {
  const auto l = taskfile::loadFile("tasks/paper/door_open_auto.toml");
  ASSERT_TRUE(l.ok());
  RunOptions o;
  o.out_dir = ::testing::TempDir() + "gcmsc_sim_nan";
  std::remove((o.out_dir + "/log.csv").c_str());
  o.on_tick = [](ArmPlant& p, double t) {
    if (t > 1.0) p.sim().qvel()[0] = std::nan("");
  };
  const RunResult r = runTask(*simTaskOf(l), o);
  EXPECT_EQ(r.result, "sim_diverged");
  EXPECT_FALSE(r.error.empty());
  std::ifstream log(o.out_dir + "/log.csv");
  ASSERT_TRUE(log.good());
  int lines = 0;
  for (std::string s; std::getline(log, s);) ++lines;
  EXPECT_GT(lines, 40);  // header + about 50 cycles before the fault
  std::ifstream js(o.out_dir + "/result.json");
  std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"result\": \"sim_diverged\""), std::string::npos);
}

TEST(Runner, AnUnmodelledEnvironmentDoesNotStart) {
  const auto l = taskfile::loadFile("tasks/paper/oru_removal.toml");
  ASSERT_TRUE(l.ok());
  SimTask t = *simTaskOf(l);
  t.scene.env = "free";  // a valid task-file environment that is not a scene
  const RunResult r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.result, "env_unavailable");
}

TEST(Runner, AnUnknownSceneKeyIsNamedWithItsPlaceAndNothingStarts) {
  auto l = taskfile::loadFile("tasks/paper/door_close.toml");
  ASSERT_TRUE(l.ok());
  SimTask t = *simTaskOf(l);
  t.scene.values["door_opne_deg"] = taskfile::SceneValue{30.0, 44, 1};
  const RunResult r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.result, "env_unavailable");
  EXPECT_NE(r.error.find("tasks/paper/door_close.toml:44:1: scene.door_opne_deg: unknown"),
            std::string::npos)
      << r.error;
}

TEST(Runner, ASceneValueOutOfRangeDoesNotStart) {
  auto l = taskfile::loadFile("tasks/paper/door_close.toml");
  ASSERT_TRUE(l.ok());
  SimTask t = *simTaskOf(l);
  t.scene.values["door_open_deg"].value = 75.0;
  const RunResult r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.error.find("scene.door_open_deg"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace gcmsc::sim
