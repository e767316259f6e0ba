// A task file as host_sim runs it: the primitive's parameter set and the scene around it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::sim {

struct SimTask {
  taskfile::Task task;    ///< name, parameter set
  taskfile::Scene scene;  ///< env, [scene], gripper, [operator]
};

/// Both parts of a loaded file (nullopt when it did not load).
inline std::optional<SimTask> simTaskOf(const taskfile::LoadResult& l) {
  if (!l.ok()) return std::nullopt;
  return SimTask{*l.task, *l.scene};
}

/// The options makeEnv builds the scene from.
inline EnvOptions envOptionsOf(const taskfile::Task& task, const taskfile::Scene& scene) {
  EnvOptions eo;
  eo.task = task.name;
  eo.gripper = scene.gripper;
  for (const auto& kv : scene.values) eo.scene[kv.first] = kv.second.value;
  return eo;
}

/// The task's scene, built from its [scene] table without MuJoCo (so a bad [scene] key or value
/// is found before anything is simulated); nullptr and *error otherwise, the error prefixed
/// with file:line:column when it names a [scene] key (then *in_scene_table, if given, is true:
/// the file is invalid; false: the scene itself is not available, e.g. env "free").
std::unique_ptr<TaskEnv> makeSceneOf(const SimTask& t, std::string* error,
                                     bool* in_scene_table = nullptr);

}  // namespace gcmsc::sim
