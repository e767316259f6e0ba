// Simulate before send (gcmsc-umi simulate): the sequence run on host_sim's MuJoCo plant through
// the same runner as gcmsc-sim (host_sim/sim SimRunner), one primitive after the other on one
// persistent plant, as `gcmsc-sim SCENE.toml --remote` runs the commands it receives: the next
// primitive starts from where the previous one left the arm and the environment. With a world
// file (as `gcmsc-sim --remote --world FILE`), each step runs in its part's world: scene changes
// with the arm carried over, the part's gripper action and scripted operator. Prints the
// predicted result code and duration of every step, writes the predicted force and translation
// per Cartesian cycle (predict.csv) and a gnuplot PNG of them (predict.png).
#pragma once

#include <string>

#include "tools/umi/sequence.hpp"

namespace gcmsc::umi {

struct PredictOptions {
  std::string scene_file;  ///< task file of the remote's scene ("": the first step's task)
  /// World file of the remote (host_sim/sim/world.hpp; the remote's --world): its scenes,
  /// gripper actions and operator scripts per primitive. Excludes scene_file.
  std::string world_file;
  bool direct = false;  ///< as gcmsc-sim --direct (must match the remote)
  std::string out_dir;  ///< predict.csv and predict.png ("": <sequence name>-predict)
  bool plot = true;     ///< run gnuplot for predict.png
};

/// Loads the world file and checks that step k of seq is a task of the env the world has live for
/// primitive k (prints the parts and the fit). 0 fits, 2 a bad world file or a step that does
/// not fit (named).
int checkWorld(const Sequence& seq, const std::string& world_file);

/// Exit code: 0 every step ended with an accepted result; 1 a step did not (the rest would be
/// flushed); 2 bad scene or files; 4 the scene could not be built or the plant diverged.
int simulateMujoco(const Sequence& seq, const PredictOptions& opt);

}  // namespace gcmsc::umi
