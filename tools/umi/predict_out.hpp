// What both MuJoCo predictions share: simulateMujoco (predict.cpp: the steps back to back on the
// plant) and simulateUplink (predict_uplink.cpp: the steps sent over a simulated link to a
// simulated remote site): the world runner set up, predict.csv and predict.png.
#pragma once

#include <cstddef>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "tools/umi/predict.hpp"

namespace gcmsc::umi {

/// predict.csv (per Cartesian cycle: sequence time, step, cycle, contact force in FORCE, trDel
/// translation, env) and its plot predict.png; nothing at all when opt.write_csv is false.
class PredictFiles {
 public:
  /// Creates the directory (opt.out_dir, or <sequence name>-predict) and opens predict.csv;
  /// false (printed) if it cannot.
  bool open(const Sequence& seq, const PredictOptions& opt);
  /// One Cartesian cycle of step i (0-based) at sequence time t [s].
  void cycle(double t, std::size_t i, const GcmscStatus& st, double env);
  /// A step after the first starts at sequence time t [s] (a line on the plot).
  void boundary(double t) { boundaries_.push_back(t); }
  /// Closes predict.csv and plots it (unless opt.plot is false); says where both are.
  void finish();

 private:
  std::ofstream f_;
  std::string name_, csv_, png_;
  bool plot_ = true;
  std::vector<double> boundaries_;
};

/// The world runner of a prediction of seq, set up: the remote's world (predictionWorld) with
/// opt.edit_world applied, files opened, what it runs on printed, the first scene built. Null
/// with *rc (printed): 2 no steps, a bad scene or world file, a step that does not fit it, files
/// that cannot be written; 4 the scene could not be built.
std::unique_ptr<sim::WorldRunner> preparePrediction(const Sequence& seq, const PredictOptions& opt,
                                                    PredictFiles& files, int* rc);

}  // namespace gcmsc::umi
