// The task-file loader's state, shared by the files that read its sections: taskfile.cpp (the
// file, [task], validation), param_sections.cpp (the parameter set's sections) and
// scene_sections.cpp ([scene], [operator]). Internal to host_sim/taskfile.
#pragma once

#include <string>

#include "host_sim/taskfile/taskfile.hpp"
#include "host_sim/taskfile/toml_reader.hpp"

namespace gcmsc::taskfile::detail {

struct Loader {
  std::string file;
  Errors errors;
  SourceMap map;
  Task task;
  Scene scene;

  void run(const toml::table& root);
  void readTask(Section& s);
  void readSystem(Section& s);
  void readTrajectory(Section& s, bool trajectory_on);
  void readDestination(Section& s, bool trajectory_on, TrajectoryParams& p);
  void readFusion(Section& s);
  void readForce(Section& s);
  void readDither(Section& s);
  void readTeleop(Section& s);
  void readJoint(Section& s);
  void readSprings(Section& s);
  void readMonitor(Section& s);
  void readOperator(Section& s);
  void readScene(Section& s);
};

}  // namespace gcmsc::taskfile::detail
