// Simulate before send (gcmsc-umi simulate): the sequence run on host_sim's MuJoCo plant through
// the same runner as gcmsc-sim (host_sim/sim SimRunner), one primitive after the other on one
// persistent plant, as `gcmsc-sim SCENE.toml --remote` runs the commands it receives: the next
// primitive starts from where the previous one left the arm and the environment. With a world
// file (as `gcmsc-sim --remote --world FILE`), each step runs in its part's world: scene changes
// with the arm carried over, the part's gripper action and scripted operator. Prints the
// predicted result code and duration of every step, writes the predicted force and translation
// per Cartesian cycle (predict.csv) and a gnuplot PNG of them (predict.png).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "host_sim/linkemu/link_emu.hpp"
#include "host_sim/plant/devices.hpp"
#include "tools/umi/sequence.hpp"

#include "host_sim/sim/world.hpp"

namespace gcmsc::umi {

struct PredictOptions {
  std::string scene_file;  ///< task file of the remote's scene ("": the first step's task)
  /// World file of the remote (host_sim/sim/world.hpp; the remote's --world): its scenes,
  /// gripper actions and operator scripts per primitive. Excludes scene_file.
  std::string world_file;
  bool direct = false;    ///< as gcmsc-sim --direct (must match the remote)
  std::string out_dir;    ///< predict.csv and predict.png ("": <sequence name>-predict)
  bool plot = true;       ///< run gnuplot for predict.png
  bool write_csv = true;  ///< false: no predict.csv (and no plot): a Monte-Carlo sample
  /// Changes the remote's world before it is built (a Monte-Carlo sample's scene values and
  /// operator scripts, montecarlo.hpp).
  std::function<void(sim::World&)> edit_world;
  std::optional<sim::FtSensorSpec> ft;  ///< the wrist sensor (absent: the plant's default)
  std::uint32_t noise_seed = 1;         ///< the sensor noise's seed
  sim::ArmVariation arm;                ///< payload and joint friction of the plant
  /// The link to the remote (both directions; the downlink's seed downlinkSeed(seed)): the
  /// sequence is sent over it as `send` sends it (simulateUplink). Absent: no link.
  std::optional<linkemu::LinkEmuConfig> link;
};

/// What one step of a prediction came to (simulateMujoco's outcomes).
struct StepOutcome {
  std::string label;
  bool ran = false;           ///< false: not reached (an earlier step stopped the sequence)
  std::string result;         ///< result code name, gripper result, "refused (...)", "sim_diverged"
  bool accepted = false;      ///< the step's accept list has its result
  double time_s = 0.0;        ///< the step's duration (primitive time, gripper elapsed)
  double env = 0.0;           ///< the env value at its end (primitive steps)
  double peak_force_n = 0.0;  ///< the largest |contact force| in FORCE during the step
  /// simulateUplink: how long the arm held still before the step started on the remote, since
  /// the previous step ended (the first step: since the session started) [s].
  std::optional<double> wait_s;
};

/// Loads the world file and checks that step k of seq is a task of the env the world has live for
/// primitive k (prints the parts and the fit). 0 fits, 2 a bad world file or a step that does
/// not fit (named).
int checkWorld(const Sequence& seq, const std::string& world_file);

/// Exit code: 0 every step ended with an accepted result; 1 a step did not (the rest would be
/// flushed); 2 bad scene or files; 4 the scene could not be built or the plant diverged.
/// The remote's world seq runs in under opt (its world file's, or the one-scene world of
/// opt.scene_file or of the first step's task file); nullopt with the reason on stderr if
/// a step does not fit it.
std::optional<sim::World> predictionWorld(const Sequence& seq, const PredictOptions& opt);

/// outcomes (if not null) gets one entry per step of seq.
int simulateMujoco(const Sequence& seq, const PredictOptions& opt,
                   std::vector<StepOutcome>* outcomes = nullptr);

/// The sequence sent over opt.link as `gcmsc-umi send` sends it (its session, SendStepper: the
/// authority request, the steps queued as the window allows, a gripper step once every result
/// before it is back, the link's timers and link-loss rules) to core's RemoteSite on the same
/// world runner as simulateMujoco's, which it ticks every servo cycle in lockstep with the
/// plant, as the card's command task does (host_sim/uplink/lockstep_uplink.hpp); the link's
/// delay, loss and outages act only through those state machines. The outcomes are what the
/// remote ran (a step the remote never started: not ran), each with its wait_s. Prints the
/// session's lines and each step's prediction; predict.csv and predict.png as simulateMujoco.
/// Exit code: 0 every step ran and ended with an accepted result; 1 not; 2 bad scene, files or
/// link; 4 the scene could not be built or the plant diverged. send_end (if not null): the
/// session's exit code and the first clause of why it ended ("4 (link lost at 20 s (remote
/// never heard) and not back within 20.301 s)").
int simulateUplink(const Sequence& seq, const PredictOptions& opt,
                   std::vector<StepOutcome>* outcomes = nullptr, std::string* send_end = nullptr);

}  // namespace gcmsc::umi
