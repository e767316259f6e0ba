// A task environment: a MuJoCo scene around the arm plus the force laws MuJoCo does not model
// directly (detents, thread coupling, connector holding), and the environment's own coordinate
// `env` (door angle deg, ORU or card travel mm, bolt angle deg, ...).
#pragma once

#include <string>

#include "core/arm/arm_model.hpp"
#include "host_sim/plant/arm_mjcf.hpp"
#include "host_sim/plant/mujoco_sim.hpp"

namespace gcmsc::sim {

class TaskEnv {
 public:
  virtual ~TaskEnv() = default;
  virtual const char* name() const = 0;
  /// Joint angles the arm starts in [rad] (the scene is placed relative to TN there).
  virtual JointVec<6> startJoints() const = 0;
  /// The scene for the arm model `arm` (placed from forwardKinematics at startJoints()).
  virtual SceneSpec scene(const ArmModel<6>& arm) const = 0;
  /// Looks up the ids it needs after compilation; false (with *error) if the model lacks them.
  virtual bool bind(MujocoSim& sim, std::string* error) = 0;
  /// Puts the environment's own coordinates at their start values (after the arm's).
  virtual void setInitialState(MujocoSim& sim) { (void)sim; }
  /// While the runner settles the arm with the grasp released, the environment holds still:
  /// beginHold() records its state, hold() (every plant step) restores it.
  virtual void beginHold(MujocoSim& sim) { (void)sim; }
  virtual void hold(MujocoSim& sim) { (void)sim; }
  /// The primitive has started (after the settle): e.g. the gripper begins its close or open
  /// action from here.
  virtual void start(MujocoSim& sim) { (void)sim; }
  /// The gripper action of the primitives started from now on ("none", "close", "open"; the
  /// factory's EnvOptions::gripper until then). A world description (host_sim/sim/world.hpp)
  /// sets it per primitive; scenes without a gripper drive ignore it.
  virtual void setGripper(const std::string& action) { (void)action; }

  /// The CAN gripper device (drivers/emu/gripper.hpp) drives this scene's fingers: false for a
  /// scene without a finger drive (the gripper then closes or opens on nothing).
  [[nodiscard]] virtual bool hasFingers() const { return false; }
  /// The gripper action of the next primitive ("none", "close", "open"): what the runner
  /// commands the gripper device to do at its start.
  [[nodiscard]] virtual std::string gripperAction() const { return "none"; }
  /// The fingers' opening at the scene's start [m] (the device starts there).
  [[nodiscard]] virtual double fingerWidth() const { return 0.0; }
  /// The fully open width of the fingers [m], the drive's force limit [N], its speed [m/s].
  virtual void fingerLimits(double* open_m, double* force_n, double* speed_m_s) const {
    *open_m = 0.0;
    *force_n = 0.0;
    *speed_m_s = 0.0;
  }
  /// What lies between the fingers: its width along the finger axis [m]; false: nothing.
  [[nodiscard]] virtual bool fingerObject(double* width_m) const {
    (void)width_m;
    return false;
  }
  /// The gripper device's state of this servo cycle: its opening [m], the grip force it applies
  /// [N], and whether its drive is on. The scene's finger servo follows it from then on (its own
  /// close/open ramp is the --direct path's, which has no CAN gripper).
  virtual void driveFingers(double width_m, double force_n, bool enabled) {
    (void)width_m;
    (void)force_n;
    (void)enabled;
  }
  /// False if the scene keeps world-fixed geometry in its run-time force laws, so that it
  /// cannot be built around an arm carried over from another scene (SimRunner
  /// RunOptions::start_q places the scene's world bodies relative to the arm's T6 there).
  virtual bool placeableAtArm() const { return true; }
  /// The settle the scene needs before the F/T sensor is biased [s] (0: the runner's
  /// RunOptions::settle_s). A scene with a slow, lightly damped mode of its load on the grasp
  /// compliance needs longer, or the bias takes in part of the ringing.
  virtual double settleSeconds() const { return 0.0; }
  /// Called before every plant step: writes the environment's own forces (qfrc_applied or
  /// xfrc_applied entries it owns).
  virtual void applyForces(MujocoSim& sim) { (void)sim; }
  /// The environment coordinate, in envUnit().
  virtual double env(const MujocoSim& sim) const = 0;
  virtual const char* envUnit() const = 0;
  /// Load beyond the F/T sensor that the gripper carries (for the servo's gravity model):
  /// mass [kg] and centre of mass in TN [m]. Default: the bare gripper of scene().tool.
  virtual double loadMass(const ArmModel<6>& arm) const;
  virtual Vec3 loadCom(const ArmModel<6>& arm) const;
};

}  // namespace gcmsc::sim
