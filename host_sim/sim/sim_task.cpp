#include "host_sim/sim/sim_task.hpp"

namespace gcmsc::sim {

using taskfile::SceneValue;

std::unique_ptr<TaskEnv> makeSceneOf(const SimTask& t, std::string* error, bool* in_scene_table) {
  std::string err;
  auto env = makeEnv(t.scene.env, envOptionsOf(t.task, t.scene), &err);
  if (in_scene_table) *in_scene_table = false;
  if (env) return env;
  // A [scene] key the scene rejects, or whose value it rejects, is named with its place.
  const std::string pre = "scene.";
  if (err.compare(0, pre.size(), pre) == 0) {
    const std::string key = err.substr(pre.size(), err.find(':') - pre.size());
    const auto it = t.scene.values.find(key);
    if (it != t.scene.values.end()) {
      if (in_scene_table) *in_scene_table = true;
      const SceneValue& v = it->second;
      const std::string place =
          v.line > 0 ? ":" + std::to_string(v.line) + ":" + std::to_string(v.column) : "";
      err = (v.file.empty() ? t.scene.file : v.file) + place + ": " + err;
    }
  }
  if (error) *error = err;
  return nullptr;
}

}  // namespace gcmsc::sim
