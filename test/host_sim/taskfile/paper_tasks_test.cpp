// Every task file of tasks/paper/ loads, validates, starts and steps at a comfortable posture,
// and holds the paper's numbers (Sec. VIII) in SI after the conversion at the boundary.
#include <gtest/gtest.h>

#include <dirent.h>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace {

using gcmsc::taskfile::loadFile;
using gcmsc::taskfile::LoadResult;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---- every paper task file loads and validates -------------------------------------------

std::vector<std::string> paperFiles() {
  std::vector<std::string> out;
  std::string dir = std::string(GCMSC_SOURCE_DIR) + "/tasks/paper";
  DIR* d = opendir(dir.c_str());
  EXPECT_NE(d, nullptr) << dir;
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".toml") out.push_back(dir + "/" + n);
  }
  closedir(d);
  return out;
}

TEST(PaperTasks, EveryFileLoadsAndValidates) {
  std::vector<std::string> files = paperFiles();
  EXPECT_EQ(files.size(), 16u);  // the sixteen parameter sets of Sec. VIII
  std::set<std::string> names;
  for (const auto& f : files) {
    LoadResult r = loadFile(f);
    EXPECT_TRUE(r.ok()) << r.errorText();
    if (!r.ok()) continue;
    EXPECT_TRUE(gcmsc::validate(r.task->params).ok()) << f;
    // The file is named after the task.
    std::string base = f.substr(f.find_last_of('/') + 1);
    EXPECT_EQ(base, r.task->name + ".toml");
    EXPECT_TRUE(names.insert(r.task->name).second) << r.task->name;
  }
}

TEST(PaperTasks, EveryTaskStartsAndStepsAtAComfortablePosture) {
  // start() checks more than validate() (reachability of the destination from the current
  // joints); every paper task must start from an ordinary PUMA posture.
  gcmsc::JointVec<6> q;
  q << 0.1, -0.6, 0.4, 0.2, 0.7, 0.1;
  for (const auto& f : paperFiles()) {
    LoadResult r = loadFile(f);
    ASSERT_TRUE(r.ok()) << r.errorText();
    auto prim = std::make_unique<gcmsc::Gcmsc>(gcmsc::puma560::model());
    gcmsc::ValidationError e = prim->start(r.task->params, q);
    EXPECT_TRUE(e.ok()) << f << ": " << gcmsc::toString(e.field) << " "
                        << gcmsc::toString(e.reason);
    gcmsc::GcmscInputs in;
    in.q = q;
    in.wrench_valid = true;
    in.hand_valid = true;
    in.hand << 0.0, 0.785398, 0.0, 0.0, 0.785398, 0.0;
    gcmsc::GcmscOutputs out;
    EXPECT_EQ(prim->step(in, out), gcmsc::GcmscResult::kRunning) << f;
  }
}

TEST(PaperTasks, ThePapersNumbers) {
  std::string dir = std::string(GCMSC_SOURCE_DIR) + "/tasks/paper/";
  LoadResult oru = loadFile(dir + "oru_removal.toml");
  ASSERT_TRUE(oru.ok()) << oru.errorText();
  const auto& p = oru.task->params;
  EXPECT_DOUBLE_EQ(p.force.massProp.mass, 4.87);
  EXPECT_DOUBLE_EQ(p.force.massProp.com.y(), -0.0045);
  EXPECT_DOUBLE_EQ(p.force.trForce.translation().z(), 0.4);
  EXPECT_DOUBLE_EQ(p.force.forceSetpoints(2), 15.0);
  EXPECT_DOUBLE_EQ(p.force.maxForceVel(2), 0.030);
  EXPECT_DOUBLE_EQ(p.monitor.posThreshold, 0.160);
  EXPECT_TRUE(p.monitor.posMonitor);
  // Free motion under the 15 N error runs exactly at the 30 mm/s cap: 0.02 mm/N * 15 N per
  // 10 ms; that is why the paper's force never reaches its setpoint.
  EXPECT_NEAR(p.force.forceGains(2) * 15.0 / 0.010, p.force.maxForceVel(2), 1e-15);

  LoadResult bolt = loadFile(dir + "bolt_unscrew.toml");
  ASSERT_TRUE(bolt.ok()) << bolt.errorText();
  EXPECT_DOUBLE_EQ(bolt.task->params.force.forceSetpoints(5), 6.0);
  EXPECT_DOUBLE_EQ(bolt.task->params.monitor.orientThreshold, kPi / 2);

  LoadResult door = loadFile(dir + "door_open_auto.toml");
  ASSERT_TRUE(door.ok()) << door.errorText();
  const auto& d = door.task->params;
  EXPECT_EQ(d.monitor.select, gcmsc::select_bit::kEndAngErr);
  EXPECT_DOUBLE_EQ(d.monitor.endAngErr, 0.1 * kDeg);
  // NOM's Z is the hinge axis, and FORCE (at the knob) is trNom^-1 * Trans(0, 0, 200 mm).
  gcmsc::Transform knob = d.trajectory.trNom * d.force.trForce;
  EXPECT_NEAR((knob.translation() - gcmsc::Vec3(0, 0, 0.2)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(knob.linear().isApprox(gcmsc::Mat3::Identity(), 1e-12));
  Eigen::AngleAxisd dest(d.trajectory.trTnDest.linear());
  EXPECT_NEAR(dest.angle(), 30 * kDeg, 1e-12);

  LoadResult nos = loadFile(dir + "door_open_auto_nosprings.toml");
  ASSERT_TRUE(nos.ok()) << nos.errorText();
  EXPECT_EQ(nos.task->params.springs.springGains, gcmsc::Vec4::Zero());
  EXPECT_TRUE(nos.task->params.fusion.springs);

  LoadResult close = loadFile(dir + "door_close.toml");
  ASSERT_TRUE(close.ok()) << close.errorText();
  EXPECT_EQ(close.task->params.monitor.select,
            gcmsc::select_bit::kEndTransVel | gcmsc::select_bit::kEndAngVel);
  EXPECT_DOUBLE_EQ(close.task->params.monitor.endTransVel, 0.001);

  LoadResult dome = loadFile(dir + "dome_cleaning.toml");
  ASSERT_TRUE(dome.ok()) << dome.errorText();
  const auto& sel = dome.task->params.teleop.selVectTp;
  EXPECT_TRUE(sel[0] && sel[1] && !sel[2] && !sel[3] && !sel[4] && sel[5]);
  EXPECT_DOUBLE_EQ(dome.task->params.teleop.trTeleop.translation().z(), 0.290);
}

}  // namespace
