// Task files: the paper's parameter sets (Sec. II, VIII) as TOML in the paper's units, parsed
// into core's GcmscParams (SI) plus the host-side parts (task name, host_sim environment,
// scripted operator). The schema is documented in tasks/README.md.
//
// Every value is converted to SI exactly once, here, through host_sim/taskfile/units.hpp.
// Errors (TOML syntax, unknown key, missing required key, wrong type, out of range, and after
// conversion the first failure of gcmsc::validate()) each name file, line, column and key;
// a file with any error yields no Task, so nothing can run from it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/gcmsc/params.hpp"
#include "host_sim/taskfile/diagnostics.hpp"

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
  /// Hand-controller joint offsets from their initial angles at time t [rad].
  Vec6 offsetAt(double t) const;
};

/// One [scene] value: a number in the scene's own documented unit (the key names it, e.g.
/// door_open_deg), with where it stands in the file so that host_sim can report a key its
/// scene does not know as file:line:column.
struct SceneValue {
  double value = 0.0;
  int line = 0;
  int column = 0;
};

struct Task {
  std::string file;   ///< path as given to loadFile
  std::string name;   ///< [task] name
  std::string env;    ///< [task] env: the host_sim environment (see kEnvironments)
  std::string notes;  ///< [task] notes (may be empty)
  /// [task] gripper: what host_sim's gripper does during the task ("none", "close", "open").
  std::string gripper = "none";
  /// [scene]: start state and parameters of the host_sim environment (scene-specific keys,
  /// checked by the scene; host_sim/envs/README.md lists them). Not part of the primitive.
  std::map<std::string, SceneValue> scene;
  GcmscParams params;  ///< SI, validated
  OperatorScript operator_script;
};

/// The host_sim environments a task may name (issue 4, item 2).
extern const std::vector<std::string> kEnvironments;

struct LoadResult {
  std::optional<Task> task;  ///< set only when errors is empty
  Errors errors;
  bool ok() const { return task.has_value(); }
  /// All errors, one "file:line:column: key: message" a line.
  std::string errorText() const;
};

/// Parses, converts and validates a task file.
LoadResult loadFile(const std::string& path);
/// Same, from text; `file` is only used in error messages.
LoadResult loadString(std::string_view text, const std::string& file);

/// The dotted task-file key for a parameter that gcmsc::validate() names (e.g.
/// kForceGains -> "sensor.force.forceGains").
std::string keyFor(ParamField f);

}  // namespace gcmsc::taskfile
