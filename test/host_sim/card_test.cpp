// The paper's electronics-card outcomes (Sec. VIII, figs 4, 6-8) through the whole stack (task
// file -> Gcmsc -> servo -> CAN -> MuJoCo card scene) at the paper's 10 ms and at a 1 ms Cartesian
// period, and the scripted operator of card_insertion checked against the hand-controller model.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/gcmsc/hand_controller.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "test/host_sim/paper_task.hpp"

namespace gcmsc::sim {
namespace {

/// (t, env) of every row of a run's log.csv.
std::vector<std::pair<double, double>> envSeries(const std::string& dir) {
  std::ifstream f(dir + "/log.csv");
  std::string line;
  std::getline(f, line);
  int t_col = -1, env_col = -1, i = 0;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ','); ++i) {
    if (c == "t") t_col = i;
    if (c == "env") env_col = i;
  }
  std::vector<std::pair<double, double>> out;
  while (std::getline(f, line)) {
    std::stringstream s(line);
    double t = 0.0, e = 0.0;
    i = 0;
    for (std::string c; std::getline(s, c, ','); ++i) {
      if (i == t_col) t = std::stod(c);
      if (i == env_col) e = std::stod(c);
    }
    out.emplace_back(t, e);
  }
  return out;
}

double envAt(const std::vector<std::pair<double, double>>& s, double t) {
  for (const auto& p : s) {
    if (p.first >= t) return p.second;
  }
  return s.empty() ? 0.0 : s.back().second;
}

// Fig. 6: -15 N slides the card from where card_insertion left it (50 mm) to the backplane
// connector (its pins touch at 94 mm, where 25 N of pin friction stops it); the force then
// holds 15 N and the card rests.
void expectSlide(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_conditions_met");
  EXPECT_NEAR(r.env_start, 50.0, 0.01);
  EXPECT_GT(r.env_final, 93.8);  // reached the connector ...
  EXPECT_LT(r.env_final, 95.0);  // ... and was not pushed into it
  EXPECT_NEAR(r.final_force_z_n, -15.0, 2.0);
  EXPECT_LT(r.max_abs_force_z_n, 20.0);
}
TEST(CardPaperOutcomes, SlideStopsAtTheBackplaneAt15NAt10ms) {
  expectSlide(runPaper("card_slide", 0.010));
}
TEST(CardPaperOutcomes, SlideStopsAtTheBackplaneAt15NAt1ms) {
  expectSlide(runPaper("card_slide", 0.001));
}

// Fig. 7: -60 N pushes the card through the connector's pin friction and seating detent (55.8 N)
// onto the backplane (100 mm), where it rests under 60 N.
void expectSeat(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_conditions_met");
  EXPECT_NEAR(r.env_start, 94.0, 0.01);
  EXPECT_GT(r.env_final, 99.9);  // seated
  EXPECT_NEAR(r.final_force_z_n, -60.0, 5.0);
}
TEST(CardPaperOutcomes, SeatPushesTheCardHomeAt60NAt10ms) {
  expectSeat(runPaper("card_seat", 0.010));
}
TEST(CardPaperOutcomes, SeatPushesTheCardHomeAt60NAt1ms) {
  expectSeat(runPaper("card_seat", 0.001));
}

// Fig. 8: +60 N builds up until the seating detent lets go (break-free near 60 N, below the
// setpoint); from then the force drops and the pull-out runs at maxForceVel 2.5 mm/s until
// posThreshold (20 mm) ends the task.
void expectUnseat(const RunResult& r, const std::string& dir) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "pos_threshold");
  EXPECT_NEAR(r.env_start, 100.0, 0.01);
  EXPECT_LT(r.env_final, 82.0);  // pulled out of the connector (pins free below 94 mm)
  EXPECT_GT(r.env_final, 78.0);
  EXPECT_GT(r.max_abs_force_z_n, 50.0);  // break-free force ...
  EXPECT_LT(r.max_abs_force_z_n, 60.0);  // ... below the 60 N setpoint, which is never reached
  EXPECT_LT(r.final_force_z_n, 5.0);     // free of the connector: only the guides' friction
  // Force-driven speed: each axis is capped at 2.5 mm/s; the norm also holds the small lateral
  // nulling motion.
  EXPECT_LT(r.max_force_vel_mm_s, 2.5 * 1.05);
  EXPECT_GT(r.max_force_vel_mm_s, 2.3);
  // The card itself leaves at the capped speed once free (4 .. 7 s, after break-free at ~2 s).
  const auto s = envSeries(dir);
  const double v = (envAt(s, 7.0) - envAt(s, 4.0)) / 3.0;
  EXPECT_NEAR(v, -2.5, 0.15);
}
TEST(CardPaperOutcomes, UnseatBreaksFreeThenPullsOutAt2_5mmPerSAt10ms) {
  const std::string dir = ::testing::TempDir() + "gcmsc_card_unseat10";
  expectUnseat(runPaper("card_unseat", 0.010, dir), dir);
}
TEST(CardPaperOutcomes, UnseatBreaksFreeThenPullsOutAt2_5mmPerSAt1ms) {
  const std::string dir = ::testing::TempDir() + "gcmsc_card_unseat1";
  expectUnseat(runPaper("card_unseat", 0.001, dir), dir);
}

// Fig. 4, first task: the scripted operator pushes the card about 40 mm into the slot in camera
// mode while force control nulls the contact forces (the card never meets the connector).
void expectInsertion(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_NEAR(r.env_start, 10.0, 0.01);
  EXPECT_NEAR(r.env_final - r.env_start, 40.0, 6.0);
  EXPECT_GT(r.env_min, r.env_start - 0.5);  // never pulled back out
  EXPECT_LT(r.max_abs_force_z_n, 10.0);     // nulled: far below the 60 N seating force
}
TEST(CardPaperOutcomes, InsertionByTheOperatorMovesTheCardAbout40mmAt10ms) {
  expectInsertion(runPaper("card_insertion", 0.010));
}
TEST(CardPaperOutcomes, InsertionByTheOperatorMovesTheCardAbout40mmAt1ms) {
  expectInsertion(runPaper("card_insertion", 0.001));
}

// The script does what its note says at the current hand-controller home: the grip moves 60 mm
// along the slot (WORLD +X) as seen through trCamera, and no more than 1 mm across it.
TEST(CardOperatorScript, MovesTheGrip60mmAlongTheSlotSeenThroughTheCamera) {
  const auto l = taskfile::loadFile("tasks/paper/card_insertion.toml");
  ASSERT_TRUE(l.ok()) << l.errorText();
  const ArmModel<6> hc = handControllerModel();
  const JointVec<6> h0 = handControllerHome();
  Transform g0, g1;
  Jacobian<6> j;
  handControllerKinematics(hc, h0, g0, j);
  handControllerKinematics(hc, h0 + l.scene->operator_script.offsetAt(20.0), g1, j);
  const Vec3 d_world =
      l.task->params.teleop.trCamera.linear() * (g1.translation() - g0.translation()) * 1000.0;
  EXPECT_NEAR(d_world.x(), 60.0, 0.5);
  EXPECT_NEAR(d_world.y(), 0.0, 1.0);
  EXPECT_NEAR(d_world.z(), 0.0, 1.0);
}

TEST(CardScene, AStartDepthOutsideTheGuidesDoesNotStart) {
  auto l = taskfile::loadFile("tasks/paper/card_seat.toml");
  ASSERT_TRUE(l.ok());
  SimTask t = *simTaskOf(l);
  t.scene.values["card_travel_mm"].value = 120.0;
  const RunResult r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.result, "env_unavailable");
  EXPECT_NE(r.error.find("scene.card_travel_mm"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace gcmsc::sim
