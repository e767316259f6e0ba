// Compliant grasp and ungrasp of the grapple lug (paper Sec. VIII) through the whole stack, at
// the paper's 10 ms and at a 1 ms Cartesian period: the gripper's fingers are MuJoCo bodies
// whose contact forces on the lug are what force control nulls.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/can/can_rig.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

struct LugRun {
  RunResult r;
  double finger_start_mm = -1.0;  // closing travel of finger_a when the primitive starts
  double finger_end_mm = -1.0;
};

LugRun run(const std::string& task, double period_s, bool springs = true) {
  LugRun out;
  SimTask t = paperTask(task);
  if (t.task.name.empty()) return out;
  t.task.params.fusion.springs = t.task.params.fusion.springs && springs;
  RunOptions o;
  o.cartesian_period_s = period_s;
  o.on_tick = [&out](ArmPlant& p, double t) {
    (void)t;
    MujocoSim& s = p.sim();
    const double q = s.qpos()[s.jointQposAdr(s.jointId("finger_a"))] * 1000.0;
    if (out.finger_start_mm < 0.0) out.finger_start_mm = q;
    out.finger_end_mm = q;
  };
  out.r = runTask(t, o);
  return out;
}

// The lug starts 3 mm off centre and tilted 2 deg, 2 mm beyond the palm. Force control presses
// it with 10 N along FORCE Z, levels the gripper on it and follows the fingers as they close:
// the grasp ends centred, level, at -10 N, with the lateral forces and all moments nulled.
void expectGrasp(const LugRun& g) {
  const RunResult& r = g.r;
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_conditions_met");  // endForceErr and endTransVel
  EXPECT_NEAR(r.env_start, 3.0, 0.05);
  EXPECT_LT(std::abs(r.env_final), 0.3);  // centred on the lug
  // Levelled: the arm turned by the lug's 2 deg (trDel is the whole sensor-driven motion).
  EXPECT_NEAR(r.trdel_angle_deg, 2.0, 0.3);
  const Vec6& f = r.status.contact_force;  // FORCE frame [N, N m]
  EXPECT_LT(std::abs(f(0)), 1.5);
  EXPECT_LT(std::abs(f(1)), 1.5);
  EXPECT_NEAR(f(2), -10.0, 1.5);
  EXPECT_LT(f.tail<3>().norm(), 0.1);
  // The fingers closed from open and stopped on the lug (20 mm), short of their 30 mm stop.
  EXPECT_NEAR(g.finger_start_mm, 0.0, 0.01);
  EXPECT_NEAR(g.finger_end_mm, 20.0, 1.0);
}

TEST(LugPaperOutcomes, CompliantGraspCentresAndLevelsOnTheLugAt10ms) {
  expectGrasp(run("compliant_grasp", 0.010));
}

TEST(LugPaperOutcomes, CompliantGraspCentresAndLevelsOnTheLugAt1ms) {
  expectGrasp(run("compliant_grasp", 0.001));
}

// The fingers start closed on the lug and open fully; force control nulls the contact wrench.
// The opening disturbs the arm a little (without springs trDel ends about 0.8 mm off, mostly
// along the finger axis, a slow push whose source was not traced); the springs pull trDel
// back, so the same run with springs ends several times closer.
void expectUngrasp(double period_s) {
  const LugRun g = run("compliant_ungrasp", period_s);
  const RunResult& r = g.r;
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_conditions_met");
  EXPECT_GT(g.finger_start_mm, 19.5);
  EXPECT_NEAR(g.finger_end_mm, 0.0, 0.2);  // fully open: 20 mm clear of the lug a side
  EXPECT_LT(std::abs(r.env_final - r.env_start), 0.4);
  EXPECT_LT(r.trdel_p_mm, 0.4);
  EXPECT_LT(r.trdel_angle_deg, 0.1);
  EXPECT_LT(r.max_abs_force_z_n, 2.0);
  EXPECT_LT(r.status.contact_force.head<3>().norm(), 1.0);
  const LugRun free = run("compliant_ungrasp", period_s, false);  // springs off
  ASSERT_TRUE(free.r.started) << free.r.error;
  EXPECT_GT(free.r.trdel_p_mm, 2.0 * r.trdel_p_mm);
  EXPECT_GT(free.r.trdel_p_mm, 0.6);
}

TEST(LugPaperOutcomes, CompliantUngraspOpensAndTheSpringsStopTheDriftAt10ms) {
  expectUngrasp(0.010);
}

TEST(LugPaperOutcomes, CompliantUngraspOpensAndTheSpringsStopTheDriftAt1ms) {
  expectUngrasp(0.001);
}

TEST(LugScene, RejectsBadSceneValues) {
  std::string err;
  EnvOptions o;
  o.scene["lug_tilt_deg"] = 9.0;
  EXPECT_EQ(makeEnv("grapple_lug", o, &err), nullptr);
  EXPECT_NE(err.find("scene.lug_tilt_deg"), std::string::npos) << err;
  o.scene.clear();
  o.scene["fingers_closed"] = 0.5;
  EXPECT_EQ(makeEnv("grapple_lug", o, &err), nullptr);
  EXPECT_NE(err.find("scene.fingers_closed"), std::string::npos) << err;
  o.scene.clear();
  o.scene["fingers_closed"] = 1.0;
  o.scene["lug_offset_mm"] = 2.0;  // closed fingers need a centred lug
  EXPECT_EQ(makeEnv("grapple_lug", o, &err), nullptr);
  o.scene.clear();
  o.scene["lug_offst_mm"] = 2.0;
  EXPECT_EQ(makeEnv("grapple_lug", o, &err), nullptr);
  EXPECT_NE(err.find("scene.lug_offst_mm: unknown for scene 'grapple_lug'"), std::string::npos)
      << err;
  o.scene.clear();
  EXPECT_NE(makeEnv("grapple_lug", o, &err), nullptr) << err;
}

// The grasp's gripper action goes through the CAN gripper device: the executive's gripper
// command closes it on the 30 mm lug at the finger drive's 20 N; the direct path has no CAN
// gripper (the scene's own ramp) and reports none.
TEST(LugCanGripper, TheGraspClosesTheCanGripperOnTheLugAndTheUngraspOpensIt) {
  const RunResult g = runPaper("compliant_grasp", 0.010);
  ASSERT_TRUE(g.started) << g.error;
  EXPECT_EQ(g.result, "end_conditions_met");
  EXPECT_EQ(g.gripper_result, "closed_on_object");
  EXPECT_NEAR(g.gripper_width_mm, 30.0, 0.01);
  EXPECT_NEAR(g.gripper_force_n, 20.0, 0.01);
  const RunResult u = runPaper("compliant_ungrasp", 0.010);
  ASSERT_TRUE(u.started) << u.error;
  EXPECT_EQ(u.gripper_result, "reached_width");
  EXPECT_NEAR(u.gripper_width_mm, 70.0, 0.2);
  RunOptions o;
  o.direct = true;
  const RunResult d = runTask(paperTask("compliant_grasp"), o);
  EXPECT_EQ(d.result, "end_conditions_met");
  EXPECT_EQ(d.gripper_result, "");
}

// A gripper fault mid-close (EMCY 0x2310, the drive switches off) ends the gripper command with
// gripper_fault and a hold; it is the gripper's fault, not the arm's: no arm CAN fault is reported.
TEST(LugCanGripper, AGripperFaultEndsTheGripperCommandNotTheArmsBusHealth) {
  RunOptions o;
  bool injected = false;
  o.on_can_tick = [&](hostsim::CanRig& rig, double t) {
    if (t >= 1.5 && !injected) {
      injected = true;
      rig.gripperEmu().injectFault(0x2310);
    }
  };
  const RunResult r = runTask(paperTask("compliant_grasp"), o);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_TRUE(injected);
  EXPECT_EQ(r.gripper_result, "gripper_fault");
  EXPECT_GT(r.gripper_width_mm, 31.0);  // stopped before the lug
  EXPECT_EQ(r.gripper_force_n, 0.0);
  EXPECT_EQ(r.can_fault, "");
}
}  // namespace
}  // namespace gcmsc::sim
