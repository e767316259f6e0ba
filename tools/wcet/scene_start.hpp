// A paper task's start posture as host_sim's scene for it puts the arm (EnvOptions from the task
// file's [task] and [scene]), so the timing and instruction-count runs start each parameter set
// where the simulation does. Host code (links host_sim/envs); false for a task without a scene.
#pragma once

#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::wcet {

inline bool sceneStart(const taskfile::Task& task, const taskfile::Scene& scene, JointVec<6>& q) {
  sim::EnvOptions o;
  o.task = task.name;
  o.gripper = scene.gripper;
  for (const auto& kv : scene.values) o.scene[kv.first] = kv.second.value;
  std::string err;
  const auto env = sim::makeEnv(scene.env, o, &err);
  if (!env) return false;
  q = env->startJoints();
  return true;
}

}  // namespace gcmsc::wcet
