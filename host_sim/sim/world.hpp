// The remote site's simulated world: which scene is live while each primitive runs, the gripper
// action and the scripted operator at the hand controller. A remote site receives only parameter
// sets (docs/uplink.md: a real board has no scenes and no scripts), so what surrounds the
// simulated arm is the remote's own configuration: `gcmsc-sim --remote --world FILE`; the local
// site's prediction (`gcmsc-umi simulate --world FILE`) runs the same description. Schema and
// model choices: host_sim/envs/worlds.md.
//
// Part k of the world belongs to the k-th primitive the remote starts (1, 2, ...: every start
// that Gcmsc::start accepts); primitives beyond the last part run as the last part (its scene
// goes on, its gripper action and operator script again). A part with a scene builds that scene
// anew around the arm where the previous primitive left it (SimRunner, RunOptions::start_q): the
// plant is rebuilt, the arm settles (0.5 s; the oru scene 1.5 s), the F/T sensor is biased again
// at the start.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::sim {

struct WorldPart {
  std::string name;  ///< label ("part N" if the file names none)
  /// A new scene from this task file's env and [scene] start state; absent: the scene of the
  /// previous part goes on (the first part must have one).
  std::optional<SimTask> scene;
  std::string gripper = "none";  ///< gripper action during this primitive
  taskfile::OperatorScript op;   ///< the scripted operator (empty: the hand controller rests)
  std::string operator_file;     ///< the task file op comes from ("" : none)
};

struct World {
  std::string file;  ///< "" for the one-scene world of a SCENE.toml
  std::string name;
  std::vector<WorldPart> parts;  ///< never empty; parts[0].scene is set
  /// The part of the k-th primitive started (0-based); beyond the list, the last part.
  [[nodiscard]] const WorldPart& part(std::size_t k) const;
  /// The env of the scene live while the k-th primitive (0-based) runs.
  [[nodiscard]] const std::string& envAt(std::size_t k) const;
  /// One line per part: "part 2 remove: scene oru (tasks/paper/oru_removal.toml), gripper none".
  [[nodiscard]] std::string describe() const;
};

struct WorldLoad {
  std::optional<World> world;
  std::vector<std::string> errors;  ///< "file:line:col: message"
  [[nodiscard]] bool ok() const { return world.has_value(); }
  [[nodiscard]] std::string errorText() const;
};

/// Parses a world file (TOML). Every part's scene is built once without MuJoCo (makeEnv) so
/// that a bad [scene] key or a scene that cannot follow another is reported here, naming the
/// part; nothing runs.
WorldLoad loadWorld(const std::string& path);

/// The one-scene world of `gcmsc-sim SCENE.toml --remote`: the scene for every primitive with
/// its [task] gripper action, and no operator script (the hand controller rests).
World worldOfScene(const SimTask& scene);

/// A SimRunner per scene of a World, one after the other, the arm carried over at each scene
/// change. The interface of SimRunner that the remote and the prediction use.
class WorldRunner {
 public:
  WorldRunner(World world, const RunOptions& opt);
  ~WorldRunner();
  WorldRunner(const WorldRunner&) = delete;
  WorldRunner& operator=(const WorldRunner&) = delete;

  /// Builds the first part's scene at its own start posture (SimRunner::setup).
  bool setup();
  /// Starts p as the next primitive in its part's world: validates p first (a refused set
  /// changes nothing); builds the part's scene around the arm if it has one; sets its gripper
  /// action and operator script; SimRunner::start. If the new scene cannot be built, faulted()
  /// is set and the start is refused (kNone, kOutOfRange).
  [[nodiscard]] ValidationError start(const GcmscParams& p);
  void abort(GcmscResult cause);
  /// The live scene's runner (its gripper: SimRunner::startGripper ...).
  [[nodiscard]] SimRunner& runner() { return *r_; }
  bool tick();
  [[nodiscard]] bool running() const;
  [[nodiscard]] bool faulted() const;
  /// The fault text of faulted() (a diverged plant or a scene change that failed).
  [[nodiscard]] std::string faultText() const;
  /// World time [s]: the plant times of the scenes so far added up (settles included), so it
  /// runs on over a scene change (the new scene's settle later).
  [[nodiscard]] double time() const;
  [[nodiscard]] double envValue() const;
  [[nodiscard]] const GcmscStatus& status() const;
  [[nodiscard]] const RunResult& progress() const;
  /// Closes the current scene's files; the result of the last primitive.
  RunResult finish();
  [[nodiscard]] const World& world() const { return world_; }
  /// Primitives started so far; the part of the running (or last) one is part(started()-1).
  [[nodiscard]] std::size_t started() const { return started_; }
  /// The env of the live scene.
  [[nodiscard]] const std::string& sceneEnv() const;
  /// Scenes built so far (1 after setup).
  [[nodiscard]] int scenes() const { return scenes_; }
  /// What the last start() changed (a line: "part 2 remove: new scene oru ... arm carried
  /// over"); "" if it kept the scene. Cleared by the next start().
  [[nodiscard]] const std::string& lastChange() const { return change_; }

 private:
  World world_;
  RunOptions opt_;
  std::unique_ptr<SimRunner> r_;
  const SimTask* scene_ = nullptr;
  std::size_t started_ = 0;
  int scenes_ = 0;
  double t_off_ = 0.0;
  std::string fault_, change_;
};

}  // namespace gcmsc::sim
