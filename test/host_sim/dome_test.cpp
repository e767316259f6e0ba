// Dome cleaning (paper Sec. VIII, fig 9) through the whole stack at 10 ms and 1 ms: force control
// holds about 20 N along the pad normal while the scripted operator makes two tangential
// strokes and a turn, and turns the pad onto the dome's normal (from a 5 deg start tilt, and as
// the pad travels over the curved surface). Also the operator scripts of dome_cleaning and
// door_open_teleop, integrated as tool-mode teleoperation sees them with core's
// hand-controller model.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/gcmsc/hand_controller.hpp"
#include "core/geometry/geometry.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// Tool-mode teleoperation input between t0 and t1 (GRIP-axis increments summed along the
/// script, 10 ms steps): translation [mm] and rotation [deg] in GRIP axes.
Vec6 toolModeMotion(const taskfile::OperatorScript& op, double t0, double t1) {
  const ArmModel<6> hc = handControllerModel();
  const JointVec<6> h0 = handControllerHome();
  Vec6 sum = Vec6::Zero();
  for (double t = t0; t < t1 - 1e-9; t += 0.01) {
    const JointVec<6> a = h0 + op.offsetAt(t);
    const JointVec<6> b = h0 + op.offsetAt(t + 0.01);
    Transform g;
    Jacobian<6> j;
    handControllerKinematics(hc, a, g, j);
    const Vec6 d = j * (b - a);
    sum.head<3>() += g.linear().transpose() * d.head<3>() * 1000.0;
    sum.tail<3>() += g.linear().transpose() * d.tail<3>() / kDeg;
  }
  return sum;
}

TEST(OperatorScripts, DomeCleaningStrokes30mmAlongXThenYThenTurns30Deg) {
  const auto l = taskfile::loadFile("tasks/paper/dome_cleaning.toml");
  ASSERT_TRUE(l.ok()) << l.errorText();
  const Vec6 s1 = toolModeMotion(l.scene->operator_script, 0.0, 6.0);
  const Vec6 s2 = toolModeMotion(l.scene->operator_script, 6.0, 11.5);
  const Vec6 turn = toolModeMotion(l.scene->operator_script, 11.5, 20.0);
  EXPECT_NEAR(s1(0), 30.0, 0.3);
  EXPECT_NEAR(s1(1), 0.0, 0.3);
  EXPECT_NEAR(s1(5), 0.0, 0.1);  // no turn about the (selected) normal
  EXPECT_NEAR(s2(0), 0.0, 0.3);
  EXPECT_NEAR(s2(1), 30.0, 0.3);
  EXPECT_NEAR(s2(5), 0.0, 0.1);
  EXPECT_NEAR(turn.head<3>().norm(), 0.0, 0.1);
  EXPECT_NEAR(turn(5), 30.0, 0.1);
}

TEST(OperatorScripts, DoorTeleopIsAPure30DegGripRoll) {
  const auto l = taskfile::loadFile("tasks/paper/door_open_teleop.toml");
  ASSERT_TRUE(l.ok()) << l.errorText();
  const Vec6 m = toolModeMotion(l.scene->operator_script, 0.0, 15.0);
  EXPECT_NEAR(m.head<3>().norm(), 0.0, 0.01);
  EXPECT_NEAR(m(3), 0.0, 0.01);
  EXPECT_NEAR(m(4), 0.0, 0.01);
  EXPECT_NEAR(m(5), 30.0, 0.01);
}

/// log.csv of a run as columns by name.
std::map<std::string, std::vector<double>> readLog(const std::string& file) {
  std::map<std::string, std::vector<double>> cols;
  std::ifstream f(file);
  std::string line;
  if (!std::getline(f, line)) return cols;
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  while (std::getline(f, line)) {
    std::stringstream r(line);
    std::string v;
    for (std::size_t i = 0; i < names.size() && std::getline(r, v, ','); ++i) {
      cols[names[i]].push_back(names[i] == "segment" ? 0.0 : std::atof(v.c_str()));
    }
  }
  return cols;
}

Vec3 padNormal(const std::map<std::string, std::vector<double>>& c, std::size_t k) {
  const Vec3 rv(c.at("meas_rx")[k], c.at("meas_ry")[k], c.at("meas_rz")[k]);
  const double a = rv.norm() * kDeg;
  const Mat3 r =
      a > 0.0 ? Eigen::AngleAxisd(a, rv.normalized()).toRotationMatrix() : Mat3(Mat3::Identity());
  return r.col(2);
}

void expectDomeOutcome(double period_s, const std::string& tag) {
  const auto l = taskfile::loadFile("tasks/paper/dome_cleaning.toml");
  ASSERT_TRUE(l.ok()) << l.errorText();
  RunOptions o;
  o.cartesian_period_s = period_s;
  o.out_dir = ::testing::TempDir() + "gcmsc_dome_" + tag;
  const RunResult r = runTask(*simTaskOf(l), o);
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.result, "end_time");     // the operator's window, no monitor fired
  EXPECT_NEAR(r.env_start, 5.0, 0.3);  // [scene] pad_tilt_deg
  const auto c = readLog(o.out_dir + "/log.csv");
  ASSERT_GT(c.count("fz"), 0u);
  const auto& t = c.at("t");
  const auto& fz = c.at("fz");
  const auto& env = c.at("env");
  // While the operator moves (1-17 s): the normal force holds about 20 N (setpoint -20 N).
  double sum = 0.0, fmin = 1e9, fmax = -1e9, env_max = 0.0;
  int n = 0;
  std::size_t k1 = 0, k6 = 0, k11 = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] <= 1.0) k1 = k;
    if (t[k] <= 6.0) k6 = k;
    if (t[k] <= 11.5) k11 = k;
    if (t[k] < 1.0 || t[k] > 17.0) continue;
    // 50 ms means (the pad's contact rings a little at the sample rate).
    if (k >= 5 && (k % 5) == 0) {
      double m = 0.0;
      for (std::size_t i = k - 4; i <= k; ++i) m += fz[i];
      m /= 5.0;
      fmin = std::min(fmin, m);
      fmax = std::max(fmax, m);
    }
    sum += fz[k];
    ++n;
    if (t[k] >= 3.0) env_max = std::max(env_max, env[k]);
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(sum / n, -20.0, 1.0);
  EXPECT_GT(fmin, -26.0);
  EXPECT_LT(fmax, -14.0);
  // The pad turns onto the surface normal: from 5 deg to below 2 deg within 2 s of contact,
  // and it stays there while it travels.
  EXPECT_LT(env_max, 2.5);
  EXPECT_LT(r.env_final, 1.5);
  // The strokes moved the pad over the dome (FORCE-frame travel in its start axes) ...
  EXPECT_GT(c.at("force_dx")[k6] - c.at("force_dx")[k1], 20.0);
  EXPECT_GT(c.at("force_dy")[k11] - c.at("force_dy")[k6], 20.0);
  // ... and the pad's normal turned with the dome's: the surface normal turns by travel /
  // radius (0.25 m); the pad's by that within its angles from the normal at both ends.
  const Vec3 d(c.at("force_dx")[k11] - c.at("force_dx")[k1],
               c.at("force_dy")[k11] - c.at("force_dy")[k1],
               c.at("force_dz")[k11] - c.at("force_dz")[k1]);
  const Vec3 n1 = padNormal(c, k1), n11 = padNormal(c, k11);
  const double turned = std::atan2(n1.cross(n11).norm(), n1.dot(n11)) / kDeg;
  const double expected = d.norm() / (DomeSpec().radius_m * 1000.0) / kDeg;
  EXPECT_GT(turned, 7.0);
  EXPECT_NEAR(turned, expected, env[k1] + env[k11] + 0.5);
}

TEST(DomePaperOutcomes, Holds20NAndTurnsThePadToTheNormalAt10ms) {
  expectDomeOutcome(0.010, "10");
}

TEST(DomePaperOutcomes, Holds20NAndTurnsThePadToTheNormalAt1ms) {
  expectDomeOutcome(0.001, "1");
}

TEST(DomeScene, AnUnknownOrOutOfRangeSceneValueDoesNotStart) {
  auto l = taskfile::loadFile("tasks/paper/dome_cleaning.toml");
  ASSERT_TRUE(l.ok());
  SimTask t = *simTaskOf(l);
  t.scene.values["pad_tilt_deg"].value = 30.0;
  RunResult r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.error.find("scene.pad_tilt_deg"), std::string::npos) << r.error;
  t = *simTaskOf(l);
  t.scene.values["pad_tlit_deg"] = taskfile::SceneValue{5.0, 3, 1};
  r = runTask(t, RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.error.find("scene.pad_tlit_deg: unknown"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace gcmsc::sim
