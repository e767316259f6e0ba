// What both MuJoCo predictions share: simulateMujoco (predict.cpp: the steps back to back on the
// plant) and simulateUplink (predict_uplink.cpp: the steps sent over a simulated link to a
// simulated remote site): the runner's options, the line saying what runs, predict.csv and
// predict.png.
#pragma once

#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/world.hpp"
#include "tools/umi/predict.hpp"

namespace gcmsc::umi {

/// The runner's options of a prediction (path, sensor, noise seed, arm; the primitives' own
/// time limits end them).
sim::RunOptions runOptionsOf(const PredictOptions& opt);

/// What the prediction runs on (printed before the scene is built).
void printPlant(const sim::World& world, const PredictOptions& opt);

/// predict.csv (per Cartesian cycle: sequence time, step, cycle, contact force in FORCE, trDel
/// translation, env) and its plot predict.png; nothing at all when opt.write_csv is false.
class PredictFiles {
 public:
  /// Creates the directory (opt.out_dir, or <sequence name>-predict) and opens predict.csv;
  /// false (printed) if it cannot.
  bool open(const Sequence& seq, const PredictOptions& opt);
  [[nodiscard]] bool enabled() const { return f_.is_open(); }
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

}  // namespace gcmsc::umi
