// The task-file loader's state, shared by the files that read its sections: taskfile.cpp (the
// file, [task], validation), param_sections.cpp (the parameter set's sections) and
// scene_sections.cpp ([scene], [operator]). Internal to host_sim/taskfile.
#pragma once

#include <string>
#include <vector>

#include "core/enum_names.hpp"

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
  void readField(Section& s);
  void readOperator(Section& s);
  void readScene(Section& s);
};

// An enum-valued key: its allowed names are the enum's own (core/enum_names.hpp), in declaration
// order. False when the key is absent or not one of them (the Section has said why).
template <class E>
bool readEnum(Section& s, std::string_view key, Need need, E& out) {
  std::vector<std::string> names;
  for (const EnumName<E>& e : enumTable(E{})) names.emplace_back(e.name);
  const auto v = s.string(key, need, names);
  return v && enumFromName(*v, out);
}

}  // namespace gcmsc::taskfile::detail
