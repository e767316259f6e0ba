// The host_sim tests' way to a paper task: tasks/paper/<name>.toml loaded (a load error fails
// the calling test) and run through gcmsc-sim's engine at a Cartesian period. Tests run from the
// repository root, as make test runs them.
#pragma once

#include <gtest/gtest.h>

#include <string>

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

}  // namespace gcmsc::sim
