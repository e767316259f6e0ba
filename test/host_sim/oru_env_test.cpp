// The paper's ORU outcomes (Sec. VIII, figs 2 and 3) through the whole stack (task file ->
// Gcmsc -> servo -> MuJoCo plant with the ORU scene), at the paper's 10 ms and at a 1 ms
// Cartesian period.
#include <gtest/gtest.h>

#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/sim/runner.hpp"
#include "tools/taskfile/taskfile.hpp"

namespace gcmsc::sim {
namespace {

RunResult run(const std::string& task, double period_s) {
  const auto l = taskfile::loadFile("tasks/paper/" + task + ".toml");
  EXPECT_TRUE(l.ok()) << l.errorText();
  if (!l.ok()) return RunResult{};
  RunOptions o;
  o.cartesian_period_s = period_s;
  return runTask(*l.task, o);
}

// Removal: the pin breaks free below the 15 N setpoint, then the ORU moves with the
// force-driven speed at its 30 mm/s cap (so the force never reaches 15 N) until trDel is 160 mm.
void expectRemoval(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "pos_threshold");
  EXPECT_NEAR(r.trdel_p_mm, 160.0, 1.0);
  EXPECT_NEAR(r.env_start, 0.0, 0.01);
  EXPECT_GT(r.env_final, 155.0);  // the ORU came out with the arm (pin 30 mm long)
  EXPECT_LT(r.max_force_vel_mm_s, 30.5);
  EXPECT_GT(r.max_force_vel_mm_s, 29.0);  // the cap was reached
  EXPECT_LT(r.max_abs_force_z_n, 14.0);   // never reaches the 15 N setpoint
  EXPECT_GT(r.max_abs_force_z_n, 8.0);    // the holding friction was felt (10 N)
  // 160 mm at about 30 mm/s: the run lasts a little more than 160/30 = 5.3 s.
  EXPECT_GT(r.t_end_s, 5.3);
  EXPECT_LT(r.t_end_s, 7.5);
}

TEST(OruPaperOutcomes, RemovalStopsOnPosThresholdWithSpeedCappedAt10ms) {
  expectRemoval(run("oru_removal", 0.010));
}

TEST(OruPaperOutcomes, RemovalStopsOnPosThresholdWithSpeedCappedAt1ms) {
  expectRemoval(run("oru_removal", 0.001));
}

// Insertion from 40 mm out: free motion, the pin slides in, seats, and the force settles at the
// -15 N setpoint; no termination condition is selected, so it ends on endTime.
void expectInsertion(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_NEAR(r.env_start, 40.0, 0.01);
  EXPECT_LT(r.env_final, 0.5);   // seated
  EXPECT_GT(r.env_final, -0.5);  // on the seat spring, not through it
  EXPECT_NEAR(r.final_force_z_n, -15.0, 1.0);
  EXPECT_LT(r.max_abs_force_z_n, 20.0);
  EXPECT_LT(r.max_force_vel_mm_s, 30.5);
  EXPECT_NEAR(r.t_end_s, 15.0, 0.05);  // timeVelVal 10 s + endTime 5 s
}

TEST(OruPaperOutcomes, InsertionSeatsAtMinus15NAndEndsOnTimeAt10ms) {
  expectInsertion(run("oru_insertion", 0.010));
}

TEST(OruPaperOutcomes, InsertionSeatsAtMinus15NAndEndsOnTimeAt1ms) {
  expectInsertion(run("oru_insertion", 0.001));
}

TEST(OruScene, RejectsATravelOutOfRangeAndAnUnknownKey) {
  std::string err;
  EnvOptions o;
  o.scene["oru_travel_mm"] = 150.0;
  EXPECT_EQ(makeEnv("oru", o, &err), nullptr);
  EXPECT_NE(err.find("scene.oru_travel_mm"), std::string::npos) << err;
  o.scene.clear();
  o.scene["door_open_deg"] = 10.0;
  EXPECT_EQ(makeEnv("oru", o, &err), nullptr);
  EXPECT_NE(err.find("scene.door_open_deg: unknown for scene 'oru'"), std::string::npos) << err;
  o.scene.clear();
  EXPECT_NE(makeEnv("oru", o, &err), nullptr) << err;
}

}  // namespace
}  // namespace gcmsc::sim
