// The paper's bolt outcomes (Sec. VIII: bolt seating, unscrew, screw) through the whole stack
// (task file -> Gcmsc -> servo -> CAN -> MuJoCo bolt scene) at the paper's 10 ms and at a 1 ms
// Cartesian period, and bolt_seating's scripted operator checked against the hand-controller
// model.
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

/// Column `name` of a run's log.csv against t.
std::vector<std::pair<double, double>> logSeries(const std::string& dir, const std::string& name) {
  std::ifstream f(dir + "/log.csv");
  std::string line;
  std::getline(f, line);
  int t_col = -1, col = -1, i = 0;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ','); ++i) {
    if (c == "t") t_col = i;
    if (c == name) col = i;
  }
  std::vector<std::pair<double, double>> out;
  while (std::getline(f, line)) {
    std::stringstream s(line);
    double t = 0.0, v = 0.0;
    i = 0;
    for (std::string c; std::getline(s, c, ','); ++i) {
      if (i == t_col) t = std::stod(c);
      if (i == col) v = std::stod(c);
    }
    out.emplace_back(t, v);
  }
  return out;
}

double at(const std::vector<std::pair<double, double>>& s, double t) {
  for (const auto& p : s) {
    if (p.first >= t) return p.second;
  }
  return s.empty() ? 0.0 : s.back().second;
}

// +6000 N-mm breaks the tight bolt loose (4.5 N m) and turns it (1.5 N m running friction) while
// -5 N keeps the socket on; orientThreshold 90 deg ends the task, the bolt then 1-2 deg behind
// trDel (the hex and tool springs wound up by the running torque).
void expectUnscrew(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "orient_threshold");
  EXPECT_NEAR(r.env_start, 0.0, 0.01);
  EXPECT_GT(r.env_final, 85.0);
  EXPECT_LT(r.env_max, 90.5);
  EXPECT_GT(r.t_end_s, 10.0);  // turned against friction at the force-control rate, not at once
}
TEST(BoltPaperOutcomes, UnscrewStopsAt90DegOnOrientThresholdAt10ms) {
  expectUnscrew(runPaper(paperTask("bolt_unscrew"), 0.010));
}
TEST(BoltPaperOutcomes, UnscrewStopsAt90DegOnOrientThresholdAt1ms) {
  expectUnscrew(runPaper(paperTask("bolt_unscrew"), 0.001));
}

// bolt_screw as the task file states it (bolt 60 deg out): -6000 N-mm turns it in until the head
// bears on the part and the break-away torque passes 6 N m; the bolt "would not turn any more"
// and the task ends on time, short of 90 deg.
void expectScrewTight(const RunResult& r) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_NEAR(r.env_start, 60.0, 0.01);
  EXPECT_LT(r.env_final, 0.0);   // past snug (3 deg) ...
  EXPECT_GT(r.env_final, -3.0);  // ... to where 6 N m no longer turns it (-1.5 deg)
  EXPECT_LT(r.trdel_angle_deg, 80.0);
}
TEST(BoltPaperOutcomes, ScrewEndsOnTimeWhenTheThreadIsTightAt10ms) {
  expectScrewTight(runPaper(paperTask("bolt_screw"), 0.010));
}
TEST(BoltPaperOutcomes, ScrewEndsOnTimeWhenTheThreadIsTightAt1ms) {
  expectScrewTight(runPaper(paperTask("bolt_screw"), 0.001));
}

// The other ending of the paper's bolt screw: a bolt 180 deg out turns the full 90 deg.
TEST(BoltPaperOutcomes, ScrewOfALooseBoltStopsAt90DegOnOrientThreshold) {
  SimTask t = paperTask("bolt_screw");
  t.scene.values["bolt_angle_deg"].value = 180.0;
  const RunResult r = runPaper(t, 0.010);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "orient_threshold");
  EXPECT_LT(r.env_final, 95.0);
  EXPECT_GT(r.env_final, 90.0);
}

// bolt_seating: the operator lowers the socket onto the head, where its rim rests (the flats are
// 12 deg off), turns it until the recess slips over the hex, and it drops 5 mm onto the head;
// force control keeps the contact forces small and the tight bolt does not turn.
void expectSeating(const RunResult& r, const std::string& dir) {
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");
  EXPECT_LT(std::abs(r.env_final), 0.5);
  EXPECT_LT(r.max_abs_force_z_n, 10.0);
  const auto dz = logSeries(dir, "force_dz");    // FORCE Z is down
  const double on_rim = at(dz, 6.5);             // before the flats line up
  EXPECT_GT(on_rim, 8.0);                        // lowered onto the head (10 mm less the sag) ...
  EXPECT_LT(on_rim, 9.8);                        // ... but not over it
  EXPECT_GT(dz.back().second - on_rim, 3.5);     // then on the hex (5 mm recess)
  const auto rot = logSeries(dir, "force_rot");  // socket turned towards the flats
  EXPECT_NEAR(at(rot, 6.5), -7.5, 2.0);
}
TEST(BoltPaperOutcomes, SeatingPutsTheSocketOnTheHexAt10ms) {
  const std::string dir = ::testing::TempDir() + "gcmsc_bolt_seating10";
  expectSeating(runPaper(paperTask("bolt_seating"), 0.010, dir), dir);
}
TEST(BoltPaperOutcomes, SeatingPutsTheSocketOnTheHexAt1ms) {
  const std::string dir = ::testing::TempDir() + "gcmsc_bolt_seating1";
  expectSeating(runPaper(paperTask("bolt_seating"), 0.001, dir), dir);
}

// The script does what its note says at the current hand-controller home: summed as the
// primitive sums it (Jacobian x joint increments, 1 ms), the grip goes 27 mm straight down and
// turns 15 deg about HC-BASE Z (= WORLD Z through the level camera).
TEST(BoltOperatorScript, Lowers27mmAndTurns15DegAboutTheVertical) {
  const SimTask t = paperTask("bolt_seating");
  const ArmModel<6> hc = handControllerModel();
  const JointVec<6> h0 = handControllerHome();
  Vec6 sum = Vec6::Zero();
  const double dt = 0.001;
  for (int k = 0; k < 12000; ++k) {
    const JointVec<6> a = h0 + t.scene.operator_script.offsetAt(k * dt);
    const JointVec<6> b = h0 + t.scene.operator_script.offsetAt((k + 1) * dt);
    Transform g;
    Jacobian<6> j;
    handControllerKinematics(hc, a, g, j);
    sum += j * (b - a);
  }
  const Mat3 rc = t.task.params.teleop.trCamera.linear();
  const Vec3 p = rc * sum.head<3>() * 1000.0;
  const Vec3 w = rc * sum.tail<3>() * 180.0 / 3.14159265358979323846;
  EXPECT_NEAR(p.x(), 0.0, 0.5);
  EXPECT_NEAR(p.y(), 0.0, 0.5);
  EXPECT_NEAR(p.z(), -27.0, 0.5);
  EXPECT_NEAR(w.z(), 15.0, 0.3);
}

TEST(BoltScene, ATurnedSocketCannotStartOnTheHex) {
  SimTask t = paperTask("bolt_unscrew");
  t.scene.values["socket_turn_deg"] = taskfile::SceneValue{10.0, 1, 1};
  const RunResult r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.result, "env_unavailable");
  EXPECT_NE(r.error.find("scene.socket_turn_deg"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace gcmsc::sim
