#include "host_sim/sim/anchored_env.hpp"

#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

AnchoredEnv::AnchoredEnv(std::unique_ptr<TaskEnv> in, const ArmModel<6>& arm, const JointVec<6>& q)
    : in_(std::move(in)), q_(q) {
  d_ = forwardKinematics(arm, q) * forwardKinematics(arm, in_->startJoints()).inverse();
}

SceneSpec AnchoredEnv::scene(const ArmModel<6>& arm) const {
  SceneSpec s = in_->scene(arm);
  if (!s.worldbody_xml.empty()) {
    s.worldbody_xml = "    <body name=\"world_anchor\" " + posQuat(d_) + ">\n" + s.worldbody_xml +
                      "    </body>\n";
  }
  return s;
}

}  // namespace gcmsc::sim
