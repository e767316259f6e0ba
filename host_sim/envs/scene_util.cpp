#include "host_sim/envs/scene_util.hpp"

#include "core/geometry/geometry.hpp"
#include "host_sim/envs/envs.hpp"

namespace gcmsc::sim {

SceneSpec baseScene() {
  SceneSpec s;
  s.tool.sensor_offset_m = kSensorOffset;
  return s;
}

std::string graspWeldXml(const Transform& t6, const char* handle_body) {
  const Transform grip = t6 * trans(0.0, 0.0, kSensorOffset);
  return std::string("    <weld name=\"grasp\" body1=\"gripper\" body2=\"") + handle_body +
         "\" relpose=\"" + relPose(grip, grip) + "\" solref=\"0.004 1\"/>\n";
}

int bindJoint(MujocoSim& sim, const char* scene, const char* joint, int* qpos_adr, int* dof_adr,
              std::string* error) {
  const int j = sim.jointId(joint);
  if (j < 0) {
    if (error) *error = std::string(scene) + " scene lacks " + joint;
    return -1;
  }
  *qpos_adr = sim.jointQposAdr(j);
  *dof_adr = sim.jointDofAdr(j);
  return j;
}

}  // namespace gcmsc::sim
