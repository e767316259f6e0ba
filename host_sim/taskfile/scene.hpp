// The scene description of a task file: what host_sim builds around the primitive (the
// environment, its [scene] start state, the gripper action, the scripted operator). It is read
// from the same file as the parameter set (taskfile.hpp loadFile) but is no part of the
// primitive: the uplink, gcmsc-replay and the WCET harness use only the parameter set.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/eigen.hpp"

namespace gcmsc::taskfile {

/// One scripted hand-controller motion (the [operator] section): between t0 and t1 the
/// hand-controller joint `joint` moves linearly by `delta` relative to where it was at t0.
/// Segments add; outside all segments the joints hold still.
struct OperatorSegment {
  double t0 = 0.0;     ///< [s] since the task started
  double t1 = 0.0;     ///< [s], > t0
  int joint = 0;       ///< 0-based hand-controller joint (the file's `joint` is 1-based)
  double delta = 0.0;  ///< [rad]
};

struct OperatorScript {
  std::vector<OperatorSegment> segments;
  /// Operator presses stop at this time [s] (absent: never).
  std::optional<double> stop_time;
  /// Operator presses the hand controller's end button at this time [s] (absent: never): a
  /// teleoperating primitive ends with operator_end.
  std::optional<double> end_time;
  /// The station aborts at this time [s] (absent: never): the primitive ends with aborted.
  std::optional<double> abort_time;
  /// Hand-controller joint offsets from their initial angles at time t [rad].
  Vec6 offsetAt(double t) const;
};

/// One [scene] value: a number in the scene's own documented unit (the key names it, e.g.
/// door_open_deg), with where it stands in the file so that host_sim can report a key its
/// scene does not know as file:line:column.
struct SceneValue {
  SceneValue(double v = 0.0, int l = 0, int c = 0, std::string f = {})
      : value(v), line(l), column(c), file(std::move(f)) {}
  double value;
  int line;  ///< 0 for a --set override
  int column;
  std::string file;  ///< where the value was given when not the task file (a --set override)
};

struct Scene {
  std::string file;  ///< path as given to loadFile
  std::string env;   ///< [task] env: the host_sim environment (see kEnvironments)
  /// [task] gripper: what host_sim's gripper does during the task ("none", "close", "open").
  std::string gripper = "none";
  /// [scene]: start state and parameters of the host_sim environment (scene-specific keys,
  /// checked by the scene; host_sim/envs/README.md lists them).
  std::map<std::string, SceneValue> values;
  OperatorScript operator_script;  ///< [operator]
};

/// The host_sim environments a task may name.
extern const std::vector<std::string> kEnvironments;

}  // namespace gcmsc::taskfile
