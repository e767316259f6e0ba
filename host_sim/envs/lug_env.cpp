// grapple lug scene. NOT BUILT YET: the factory reports env_unavailable.
#include <memory>
#include <string>

#include "host_sim/envs/envs.hpp"

namespace gcmsc::sim {

std::unique_ptr<TaskEnv> makeLugEnv(const EnvOptions& o, std::string* error) {
  (void)o;
  if (error) *error = "environment 'grapple_lug' is not modelled yet";
  return nullptr;
}

}  // namespace gcmsc::sim
