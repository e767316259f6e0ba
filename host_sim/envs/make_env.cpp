// The scene registry: one factory per scene, each in its own file.
#include <cstdio>
#include <memory>
#include <string>

#include "host_sim/envs/envs.hpp"

namespace gcmsc::sim {

bool sceneKeysKnown(const std::string& name, const std::map<std::string, double>& scene,
                    const std::vector<std::string>& known, std::string* error) {
  for (const auto& kv : scene) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == kv.first;
    if (ok) continue;
    if (error) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      *error = "scene." + kv.first + ": unknown for scene '" + name +
               "' (known: " + (list.empty() ? "none" : list) + ")";
    }
    return false;
  }
  return true;
}

bool sceneValueIn(const std::map<std::string, double>& scene, const std::string& key, double lo,
                  double hi, const char* unit, double* out, std::string* error) {
  const auto it = scene.find(key);
  if (it == scene.end()) return true;
  if (!(it->second >= lo && it->second <= hi)) {
    if (error) {
      char b[160];
      std::snprintf(b, sizeof b, "scene.%s: must be within %g .. %g %s", key.c_str(), lo, hi, unit);
      *error = b;
    }
    return false;
  }
  *out = it->second;
  return true;
}

std::unique_ptr<TaskEnv> makeEnv(const std::string& name, const EnvOptions& o, std::string* error) {
  if (name == "door") return makeDoorSceneEnv(o, error);
  if (name == "oru") return makeOruEnv(o, error);
  if (name == "card") return makeCardEnv(o, error);
  if (name == "bolt") return makeBoltEnv(o, error);
  if (name == "dome") return makeDomeEnv(o, error);
  if (name == "grapple_lug") return makeLugEnv(o, error);
  if (error) *error = "unknown or not yet modelled environment '" + name + "'";
  return nullptr;
}

}  // namespace gcmsc::sim
