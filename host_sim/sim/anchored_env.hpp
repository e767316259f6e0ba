// A scene built around an arm carried over from another scene (RunOptions::start_q).
#pragma once

#include <memory>
#include <string>

#include "core/arm/kinematics.hpp"
#include "host_sim/plant/task_env.hpp"

namespace gcmsc::sim {

/// Decorates a scene: the arm starts at q, and the scene's world bodies sit in a body at
/// D = T6(q) T6(q_scene)^-1, so they are placed relative to T6(q) as the scene places them
/// relative to T6 at its own start posture. Everything else is the scene's own.
class AnchoredEnv final : public TaskEnv {
 public:
  AnchoredEnv(std::unique_ptr<TaskEnv> in, const ArmModel<6>& arm, const JointVec<6>& q);
  const char* name() const override { return in_->name(); }
  JointVec<6> startJoints() const override { return q_; }
  SceneSpec scene(const ArmModel<6>& arm) const override;
  bool bind(MujocoSim& sim, std::string* error) override { return in_->bind(sim, error); }
  void setInitialState(MujocoSim& sim) override { in_->setInitialState(sim); }
  void beginHold(MujocoSim& sim) override { in_->beginHold(sim); }
  void hold(MujocoSim& sim) override { in_->hold(sim); }
  void start(MujocoSim& sim) override { in_->start(sim); }
  void setGripper(const std::string& action) override { in_->setGripper(action); }
  bool hasFingers() const override { return in_->hasFingers(); }
  std::string gripperAction() const override { return in_->gripperAction(); }
  double fingerWidth() const override { return in_->fingerWidth(); }
  void fingerLimits(double* open_m, double* force_n, double* speed_m_s) const override {
    in_->fingerLimits(open_m, force_n, speed_m_s);
  }
  bool fingerObject(double* width_m) const override { return in_->fingerObject(width_m); }
  void driveFingers(double width_m, double force_n, bool enabled) override {
    in_->driveFingers(width_m, force_n, enabled);
  }
  bool placeableAtArm() const override { return in_->placeableAtArm(); }
  double settleSeconds() const override { return in_->settleSeconds(); }
  void applyForces(MujocoSim& sim) override { in_->applyForces(sim); }
  double env(const MujocoSim& sim) const override { return in_->env(sim); }
  const char* envUnit() const override { return in_->envUnit(); }
  double loadMass(const ArmModel<6>& arm) const override { return in_->loadMass(arm); }
  Vec3 loadCom(const ArmModel<6>& arm) const override { return in_->loadCom(arm); }

 private:
  std::unique_ptr<TaskEnv> in_;
  JointVec<6> q_;
  Transform d_ = Transform::Identity();
};

}  // namespace gcmsc::sim
