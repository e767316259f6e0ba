// host_sim/live without a device: the grip motion through core's hand-controller model reaches the
// primitive's teleoperation step as the device's axes in the frame each teleMode reads (tool:
// GRIP = TELEOP axes, world: WORLD axes, camera: CAMERA axes); the maps and the virtual script
// parse or are refused; a recorded [operator] section replaces the task file's and loads back
// with exactly the recorded values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/gcmsc/hand_controller.hpp"
#include "core/gcmsc/teleoperation.hpp"
#include "core/geometry/geometry.hpp"
#include "host_sim/live/input.hpp"
#include "host_sim/live/live.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/taskfile/units.hpp"

namespace gcmsc::live {
namespace {

TeleopParams teleop(TeleMode m) {
  TeleopParams p;
  p.teleMode = m;
  p.selVectTp = {true, true, true, true, true, true};
  p.teleGains = Vec6::Ones();
  p.maxTelVel = Vec6::Constant(1e3);
  p.trTeleop = Transform::Identity();
  p.trCamera = Transform::Identity();
  p.trCamera.linear() = Eigen::AngleAxisd(0.5, Vec3(0.2, 0.3, 0.9).normalized()).toRotationMatrix();
  return p;
}

TEST(GripJointStep, EachModeReadsTheDeviceAxesInItsOwnFrame) {
  const ArmModel<6> hc = handControllerModel();
  const JointVec<6> h = handControllerHome();
  const Mat3 r_world_teleop =
      Eigen::AngleAxisd(0.7, Vec3(0.6, -0.2, 0.4).normalized()).toRotationMatrix();
  for (TeleMode m : {TeleMode::kTool, TeleMode::kWorld, TeleMode::kCamera}) {
    const TeleopParams p = teleop(m);
    for (int i = 0; i < 6; ++i) {
      Vec6 d = Vec6::Zero();
      d(i) = 1e-6;  // a small step: the primitive's Jacobian is taken at the new sample
      JointVec<6> dh;
      ASSERT_TRUE(gripJointStep(hc, h, d, m == TeleMode::kTool, dh));
      Transform grip;
      Jacobian<6> j;
      handControllerKinematics(hc, h + dh, grip, j);
      // teleopStep returns the NOM motion (TELEOP = NOM here) that the primitive reads.
      const Vec6 seen = teleopStep(p, j, grip.linear(), r_world_teleop, dh, 0.01);
      const Mat3 r = m == TeleMode::kTool ? Mat3::Identity()
                     : m == TeleMode::kWorld
                         ? Mat3(r_world_teleop.transpose())
                         : Mat3(r_world_teleop.transpose() * p.trCamera.linear());
      Vec6 want;
      want << r * d.head<3>(), r * d.tail<3>();
      EXPECT_LT((seen - want).norm(), 1e-4 * d.norm()) << toString(m) << " dof " << i;
    }
  }
}

TEST(GripJointStep, StopsAtAJointLimit) {
  const ArmModel<6> hc = handControllerModel();
  JointVec<6> h = handControllerHome();
  h(5) = hc.dh[5].q_max - 1e-4;  // grip roll at its limit
  Vec6 d = Vec6::Zero();
  d(5) = 1e-2;  // roll about GRIP Z: joint 6 alone
  JointVec<6> dh;
  EXPECT_FALSE(gripJointStep(hc, h, d, true, dh));
  EXPECT_EQ(dh.norm(), 0.0);
  d(5) = -1e-2;
  EXPECT_TRUE(gripJointStep(hc, h, d, true, dh));
  EXPECT_NEAR(dh(5), -1e-2, 1e-12);
  EXPECT_EQ(dh.head<5>().norm(), 0.0);  // the solve's noise is no motion
}

TEST(DeviceMap, ParsesAndRefuses) {
  DeviceMap m;
  std::string e;
  ASSERT_TRUE(parseAxisMap("x=a0,rz=a5-a4,ry=-b3", m, &e)) << e;
  EXPECT_EQ(m.dof[0].size(), 1u);
  ASSERT_EQ(m.dof[5].size(), 2u);
  EXPECT_EQ(m.dof[5][1].index, 4);
  EXPECT_EQ(m.dof[5][1].sign, -1.0);
  ASSERT_EQ(m.dof[4].size(), 1u);
  EXPECT_TRUE(m.dof[4][0].button);
  EXPECT_TRUE(m.dof[1].empty());
  EXPECT_FALSE(parseAxisMap("q=a0", m, &e));
  EXPECT_NE(e.find("--live-axes"), std::string::npos);
  EXPECT_FALSE(parseAxisMap("x=a", m, &e));
  EXPECT_FALSE(parseAxisMap("x=c1", m, &e));
  ASSERT_TRUE(parseButtonMap("deadman=none,end=b7", m, &e)) << e;
  EXPECT_EQ(m.deadman, -1);
  EXPECT_EQ(m.end, 7);
  EXPECT_FALSE(parseButtonMap("end=a1", m, &e));
  EXPECT_FALSE(parseButtonMap("jump=b1", m, &e));
  EXPECT_EQ(defaultJoystickMap().deadman, 0);
  EXPECT_EQ(defaultGamepadMap().dof[3].size(), 2u);  // the triggers' difference
}

TEST(VirtualScript, ParsesAndRefuses) {
  std::vector<VirtualStep> s;
  std::string e;
  ASSERT_TRUE(parseVirtualScript("# c\n0 b0=1\n0.5 a5=-0.5 b1=0  # x\n", s, &e)) << e;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].t_s, 0.5);
  ASSERT_EQ(s[1].axes.size(), 1u);
  EXPECT_EQ(s[1].axes[0].second, -0.5);
  EXPECT_FALSE(s[1].buttons[0].second);
  EXPECT_FALSE(parseVirtualScript("1 a0=1\n0.5 a0=0\n", s, &e));  // times go back
  EXPECT_NE(e.find("line 2"), std::string::npos);
  EXPECT_FALSE(parseVirtualScript("0 a0=2\n", s, &e));  // beyond full deflection
  EXPECT_FALSE(parseVirtualScript("0 z0=1\n", s, &e));
}

TEST(RecordedSection, ReplacesTheTaskFilesAndLoadsBackExactly) {
  std::ifstream f(std::string(GCMSC_SOURCE_DIR) + "/tasks/paper/door_open_teleop.toml");
  std::stringstream ss;
  ss << f.rdbuf();
  taskfile::OperatorScript s;
  const std::vector<double> deg = {0.05000000000000001, -1.0 / 3.0};
  s.segments.push_back({0.195, 0.2, 5, taskfile::units::degToRad(deg[0])});
  s.segments.push_back({0.205, 0.21, 0, taskfile::units::degToRad(deg[1])});
  s.end_time = 0.1 + 0.2;  // not a short decimal
  const std::string text = withOperatorSection(ss.str(), operatorSection(s, deg));
  EXPECT_EQ(text.find("delta_deg = 30.0"), std::string::npos);  // the task's own script is gone
  EXPECT_NE(text.find("[monitor]"), std::string::npos);         // the rest is kept
  const auto l = taskfile::loadString(text, "recorded.toml");
  ASSERT_TRUE(l.ok()) << l.errorText();
  const taskfile::OperatorScript& r = l.scene->operator_script;
  ASSERT_EQ(r.segments.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(r.segments[i].t0, s.segments[i].t0);
    EXPECT_EQ(r.segments[i].t1, s.segments[i].t1);
    EXPECT_EQ(r.segments[i].joint, s.segments[i].joint);
    EXPECT_EQ(r.segments[i].delta, s.segments[i].delta);  // bit for bit
  }
  ASSERT_TRUE(r.end_time.has_value());
  EXPECT_EQ(*r.end_time, *s.end_time);
  EXPECT_FALSE(r.stop_time.has_value());
}

}  // namespace
}  // namespace gcmsc::live
