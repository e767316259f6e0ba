// electronics card in a chassis slot scene. NOT BUILT YET: the factory reports env_unavailable.
#include <memory>
#include <string>

#include "host_sim/envs/envs.hpp"

namespace gcmsc::sim {

std::unique_ptr<TaskEnv> makeCardEnv(const EnvOptions& o, std::string* error) {
  (void)o;
  if (error) *error = "environment 'card' is not modelled yet";
  return nullptr;
}

}  // namespace gcmsc::sim
