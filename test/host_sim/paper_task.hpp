// The host_sim tests' way to a paper task: tasks/paper/<name>.toml loaded (a load error fails
// the calling test) and run through gcmsc-sim's engine at a Cartesian period. Tests run from the
// repository root, as make test runs them.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/gcmsc/hand_controller.hpp"

#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::sim {

/// The task file's task; an empty Task (and a test failure) if it does not load.
inline SimTask paperTask(const std::string& name) {
  const auto l = taskfile::loadFile("tasks/paper/" + name + ".toml");
  EXPECT_TRUE(l.ok()) << l.errorText();
  return l.ok() ? *simTaskOf(l) : SimTask{};
}

/// runTask at period_s (0: the file's), writing log.csv and result.json to out if not empty.
inline RunResult runPaper(const SimTask& t, double period_s, const std::string& out = "") {
  RunOptions o;
  o.cartesian_period_s = period_s;
  o.out_dir = out;
  return runTask(t, o);
}

inline RunResult runPaper(const std::string& name, double period_s, const std::string& out = "") {
  const auto l = taskfile::loadFile("tasks/paper/" + name + ".toml");
  EXPECT_TRUE(l.ok()) << l.errorText();
  if (!l.ok()) return RunResult{};
  return runPaper(*simTaskOf(l), period_s, out);
}

/// The named columns of every row of a run's log.csv (a column not in the header fails the calling
/// test and reads 0).
inline std::vector<std::vector<double>> logColumns(const std::string& dir,
                                                   const std::vector<std::string>& names) {
  std::ifstream f(dir + "/log.csv");
  std::string line;
  std::getline(f, line);
  std::vector<int> cols(names.size(), -1);
  std::stringstream h(line);
  int i = 0;
  for (std::string c; std::getline(h, c, ','); ++i) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (c == names[k]) cols[k] = i;
    }
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_GE(cols[k], 0) << "no column " << names[k] << " in " << dir << "/log.csv";
  }
  std::vector<std::vector<double>> out;
  while (std::getline(f, line)) {
    std::stringstream s(line);
    std::vector<double> row(names.size(), 0.0);
    i = 0;
    for (std::string c; std::getline(s, c, ','); ++i) {
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (i == cols[k]) row[k] = std::stod(c);
      }
    }
    out.push_back(row);
  }
  return out;
}

/// Where a task file's scripted operator takes the hand-controller grip by time t, in WORLD
/// axes through the task's camera (trCamera) [mm].
inline Vec3 scriptedGripTravelMm(const taskfile::LoadResult& l, double t) {
  const ArmModel<6> hc = handControllerModel();
  const JointVec<6> h0 = handControllerHome();
  Transform g0, g1;
  Jacobian<6> j;
  handControllerKinematics(hc, h0, g0, j);
  handControllerKinematics(hc, h0 + l.scene->operator_script.offsetAt(t), g1, j);
  return l.task->params.teleop.trCamera.linear() * (g1.translation() - g0.translation()) * 1000.0;
}

}  // namespace gcmsc::sim
