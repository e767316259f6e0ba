// states.csv: what a run's picture needs, sampled at a video's frame rate (gcmsc-sim --states):
// one row per frame time with the plant's whole qpos (arm, gripper, the scene's door, ORU, card,
// bolt or dome bodies) and the overlays. Beside log.csv, never instead of it: log.csv and
// result.json are the same with or without it. Columns (SI units, world frame):
//   task, env_unit, sim_t, t, segment, result, monitor, ratio, trdel_mm, trdel_deg, env,
//   frames_valid, {TN,NOM,FORCE,TELEOP}_{px,py,pz,qw,qx,qy,qz}, fx, fy, fz, tx, ty, tz,
//   q0 .. q(nq-1)
// The plant's model text goes beside it as scene.xml (ArmPlant::mjcf()).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "host_sim/view/scene_state.hpp"

namespace gcmsc::view {

class StatesWriter {
 public:
  /// Opens dir/states.csv and writes dir/scene.xml (mjcf). False with *error on an I/O error.
  bool open(const std::string& dir, const std::string& mjcf, double fps, std::string* error);
  ~StatesWriter();
  /// Writes s if a frame time has come (the first call always writes); `last` forces the row
  /// (the run's final state).
  void sample(const SceneState& s, bool last = false);
  /// Whether a row is due at plant time sim_t (sample() would write it).
  bool due(double sim_t) const { return f_ && (next_ < 0.0 || sim_t + 1e-9 >= next_); }
  bool isOpen() const { return f_ != nullptr; }
  void close();

 private:
  std::FILE* f_ = nullptr;
  double period_ = 0.04, next_ = -1.0;
  int nq_ = -1;
};

/// Reads dir/states.csv: the rows in order; false with *error (file:line) on a malformed file.
bool readStates(const std::string& path, std::vector<SceneState>* out, std::string* error);

}  // namespace gcmsc::view
