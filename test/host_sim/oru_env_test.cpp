// The paper's ORU outcomes (Sec. VIII, figs 2 and 3) through the whole stack (task file ->
// Gcmsc -> servo -> MuJoCo plant with the ORU scene), at the paper's 10 ms and at a 1 ms
// Cartesian period.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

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
  expectRemoval(runPaper("oru_removal", 0.010));
}

TEST(OruPaperOutcomes, RemovalStopsOnPosThresholdWithSpeedCappedAt1ms) {
  expectRemoval(runPaper("oru_removal", 0.001));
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
  expectInsertion(runPaper("oru_insertion", 0.010));
}

TEST(OruPaperOutcomes, InsertionSeatsAtMinus15NAndEndsOnTimeAt1ms) {
  expectInsertion(runPaper("oru_insertion", 0.001));
}

// The sensor bias holds once the ORU has settled on the grasp (OruSpec::settle_s): a
// position-controlled move of the free ORU (pin 60 mm out, force control off) reads no lateral
// force at rest. With the runner's 0.5 s settle the bias kept about -1.06 N along T6 x, which
// force control followed as a 13 mm drift over the 160 mm pull.
TEST(OruScene, BiasHoldsAfterTheSettleNoLateralReadingAtRest) {
  auto l = taskfile::loadFile("tasks/paper/oru_removal.toml");
  ASSERT_TRUE(l.ok()) << l.errorText();
  SimTask t = *simTaskOf(l);
  t.scene.values["oru_travel_mm"] = taskfile::SceneValue{60.0, 0, 0};
  t.task.params.fusion.force = false;
  t.task.params.fusion.trajectory = true;
  t.task.params.trajectory.destIsRelative = true;
  t.task.params.trajectory.trTnDest = Transform(Eigen::Translation3d(0.0, 0.0, -0.10));
  t.task.params.trajectory.timeVelVal = 4.0;
  t.task.params.trajectory.accTime = 0.5;
  t.task.params.monitor.endTime = 2.0;
  RunOptions o;
  o.direct = true;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  o.on_cartesian = [&](const GcmscInputs&, const GcmscOutputs& out, GcmscResult) {
    if (out.segment == GcmscSegment::kEnding) {
      sum += out.contact_force.head<3>();
      ++n;
    }
  };
  const RunResult r = runTask(t, o);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  ASSERT_GT(n, 100);
  const Vec3 mean = sum / n;
  EXPECT_LT(std::abs(mean.x()), 0.3) << mean.transpose();
  EXPECT_LT(std::abs(mean.y()), 0.3) << mean.transpose();
  EXPECT_LT(std::abs(mean.z()), 0.5) << mean.transpose();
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
