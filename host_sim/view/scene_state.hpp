// What one picture of a run shows: the MuJoCo state to draw (every qpos of the plant's model: the
// arm, the gripper and the scene's own bodies) and the overlays (the primitive's frames, the
// contact wrench, its text). Plain data, copied out of the runner between servo ticks, so that a
// view or a video never reads the running simulation.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace gcmsc::sim {
class SimRunner;
}

namespace gcmsc::view {

/// The frames drawn as axes (paper Sec. III), world poses [m].
enum class FrameId { kTn, kNom, kForce, kTeleop };
constexpr int kFrameCount = 4;
const char* frameName(FrameId f);

struct Overlays {
  Eigen::Isometry3d frame[kFrameCount] = {
      Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(),
      Eigen::Isometry3d::Identity()};
  bool frames_valid = false;  ///< false before the primitive started: no axes drawn
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();   ///< contact force at FORCE [N]
  Eigen::Vector3d torque_world = Eigen::Vector3d::Zero();  ///< contact torque [N m]
  double trdel_mm = 0.0, trdel_deg = 0.0;                  ///< |trDel p|, its equivalent angle
  std::string segment = "idle";                            ///< idle, nominal, ending, stopped
  std::string monitor = "none";                            ///< the monitor nearest its threshold
  double ratio = 0.0;                                      ///< its value / threshold (>= 1 fires)
  std::string result = "idle";  ///< the primitive's result code (running while it runs)
  std::string task;             ///< the task's name (title line)
  double t = 0.0;               ///< primitive time [s]
  double env = 0.0;             ///< the scene's own coordinate (door angle, travel, ...)
  std::string env_unit;
};

struct SceneState {
  double sim_t = 0.0;        ///< plant time [s], settle included
  std::vector<double> qpos;  ///< the model's qpos (size nq)
  Overlays ov;
};

/// The runner's state now (call between ticks, e.g. from RunOptions::observe): qpos from the
/// plant, frames TN (measured, the plant's TN site) -> NOM (trNom) -> FORCE (trForce), TELEOP
/// (trTeleop), the contact wrench (GcmscStatus::contact_force, FORCE) turned into the world.
SceneState sampleState(const sim::SimRunner& r, const std::string& task_name);

}  // namespace gcmsc::view
