// host_sim/view's data path: sampleState copies the right frames and wrench out of a runner,
// StatesWriter samples at its rate and readStates gives back what was written (and refuses a
// malformed file with file:line), and the observe hook leaves the run itself unchanged.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "host_sim/view/scene_state.hpp"
#include "host_sim/view/sim_view.hpp"
#include "host_sim/view/states_csv.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::view {
namespace {

std::string tempDir() {
  char tmpl[] = "/tmp/gcmsc_view_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

TEST(SampleState, FramesAndWrenchFollowTheRunnerAndTheParameters) {
  const sim::SimTask task = sim::paperTask("door_open_auto");
  sim::RunOptions o;
  o.direct = true;
  sim::SimRunner r(task, o);
  ASSERT_TRUE(r.setup());
  ASSERT_TRUE(r.start(task.task.params).ok());
  const SceneState before = sampleState(r, "door");
  EXPECT_EQ(static_cast<int>(before.qpos.size()), r.plant()->sim().nq());
  for (int i = 0; i < 3000; ++i) (void)r.tick();  // 3 s: the door is being pushed
  const SceneState s = sampleState(r, "door");
  ASSERT_TRUE(s.ov.frames_valid);
  const GcmscParams& p = r.primitive().params();
  const Transform tn = r.plant()->tnPose();
  const Transform force = tn * p.trajectory.trNom * p.force.trForce;
  EXPECT_TRUE(s.ov.frame[0].isApprox(tn, 1e-12));
  EXPECT_TRUE(s.ov.frame[2].isApprox(force, 1e-12));
  EXPECT_TRUE(s.ov.frame[3].isApprox(tn * p.trajectory.trNom * p.teleop.trTeleop, 1e-12));
  const Vec3 f = force.linear() * r.status().contact_force.head<3>();
  EXPECT_TRUE(s.ov.force_world.isApprox(f, 1e-12));
  EXPECT_GT(s.ov.force_world.norm(), 0.5);  // pushing the door
  EXPECT_EQ(s.ov.segment, "nominal");
  EXPECT_EQ(s.ov.result, "running");
  EXPECT_NEAR(s.ov.env, r.envValue(), 1e-12);
  EXPECT_GT(s.ov.env, 1.0);  // the door has opened: its hinge is in qpos, and it moved
  double moved = 0.0;
  for (std::size_t i = 0; i < s.qpos.size(); ++i) moved += std::abs(s.qpos[i] - before.qpos[i]);
  EXPECT_GT(moved, 0.01);
}

TEST(StatesCsv, SampledAtItsRateAndReadBack) {
  const std::string dir = tempDir();
  StatesWriter w;
  std::string err;
  ASSERT_TRUE(w.open(dir, "<mujoco/>", 25.0, &err)) << err;
  SceneState s;
  s.qpos = {0.1, -0.2, 0.3};
  s.ov.task = "t";
  s.ov.env_unit = "deg";
  s.ov.frames_valid = true;
  s.ov.frame[1].translation() = Vec3(0.5, -0.25, 0.125);
  s.ov.frame[1].linear() = Eigen::AngleAxisd(0.3, Vec3(0, 0.6, 0.8)).toRotationMatrix();
  s.ov.force_world = Vec3(1.5, -2.0, 3.0);
  for (int i = 0; i <= 1000; ++i) {  // 1 s at 1 ms
    s.sim_t = 0.5 + 0.001 * i;
    s.qpos[0] = 0.001 * i;
    w.sample(s, i == 1000);
  }
  w.close();
  std::vector<SceneState> rows;
  ASSERT_TRUE(readStates(dir + "/states.csv", &rows, &err)) << err;
  ASSERT_EQ(rows.size(), 26u);  // 0.00, 0.04, ... 0.96 and the forced last row at 1.00
  EXPECT_NEAR(rows[1].sim_t - rows[0].sim_t, 0.04, 1e-9);
  EXPECT_NEAR(rows.back().sim_t, 1.5, 1e-9);
  EXPECT_NEAR(rows[10].qpos[0], 0.4, 1e-9);
  EXPECT_DOUBLE_EQ(rows[3].qpos[1], -0.2);
  EXPECT_TRUE(rows[5].ov.frame[1].isApprox(s.ov.frame[1], 1e-6));
  EXPECT_TRUE(rows[5].ov.force_world.isApprox(s.ov.force_world, 1e-4));
  EXPECT_EQ(rows[5].ov.env_unit, "deg");
  std::ifstream x(dir + "/scene.xml");
  std::string xml((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  EXPECT_EQ(xml, "<mujoco/>");
  // Malformed: a row cut short, a header of another file.
  {
    std::ofstream f(dir + "/bad.csv");
    std::ifstream in(dir + "/states.csv");
    std::string line;
    std::getline(in, line);
    f << line << "\n";
    std::getline(in, line);
    f << line << "\n" << line.substr(0, line.size() / 2) << "\n";
  }
  EXPECT_FALSE(readStates(dir + "/bad.csv", &rows, &err));
  EXPECT_NE(err.find("bad.csv:3:"), std::string::npos) << err;
  EXPECT_FALSE(readStates(dir + "/scene.xml", &rows, &err));
  EXPECT_NE(err.find("not a states.csv header"), std::string::npos) << err;
  std::remove((dir + "/bad.csv").c_str());
  std::remove((dir + "/states.csv").c_str());
  std::remove((dir + "/scene.xml").c_str());
  std::remove(dir.c_str());
}

TEST(Observe, FalseEndsThePrimitiveWithOperatorStop) {
  const sim::SimTask task = sim::paperTask("door_open_auto");
  sim::RunOptions o;
  o.direct = true;
  int calls = 0;
  o.observe = [&](const sim::SimRunner& r) { return ++calls < 200 && r.running(); };
  const sim::RunResult rr = sim::runTask(task, o);
  EXPECT_EQ(rr.result, "operator_stop");
  EXPECT_EQ(calls, 200);
}

}  // namespace
}  // namespace gcmsc::view
