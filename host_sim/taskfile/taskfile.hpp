// Task files: the paper's parameter sets (Sec. II, VIII) as TOML in the paper's units, parsed
// into core's GcmscParams (SI) with the task's name (Task), and the scene host_sim runs it in
// (Scene, scene.hpp: environment, [scene], gripper, scripted operator). The schema is
// documented in tasks/README.md.
//
// Every value is converted to SI exactly once, here, through host_sim/taskfile/units.hpp.
// Errors (TOML syntax, unknown key, missing required key, wrong type, out of range, and after
// conversion the first failure of gcmsc::validate()) each name file, line, column and key;
// a file with any error yields no Task, so nothing can run from it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/gcmsc/params.hpp"
#include "host_sim/taskfile/diagnostics.hpp"
#include "host_sim/taskfile/scene.hpp"

namespace gcmsc::taskfile {

/// The primitive's parameter set of a task file, with its name.
struct Task {
  std::string file;    ///< path as given to loadFile
  std::string name;    ///< [task] name
  std::string notes;   ///< [task] notes (may be empty)
  GcmscParams params;  ///< SI, validated
};

struct LoadResult {
  std::optional<Task> task;    ///< set only when errors is empty
  std::optional<Scene> scene;  ///< the file's scene description; set with task
  Errors errors;
  bool ok() const { return task.has_value(); }
  /// All errors, one "file:line:column: key: message" a line.
  std::string errorText() const;
};

/// Parses, converts and validates a task file. Each of `overrides` ("section.key=value", the
/// value in TOML as the file would write it, e.g. "monitor.posThreshold=120" or
/// "scene.door_open_deg=10") replaces or adds that key before the file is read, and is checked
/// like the file's own values; an error in one names "--set section.key" as its place.
LoadResult loadFile(const std::string& path, const std::vector<std::string>& overrides = {});
/// Same, from text; `file` is only used in error messages.
LoadResult loadString(std::string_view text, const std::string& file,
                      const std::vector<std::string>& overrides = {});

/// The dotted task-file key for a parameter that gcmsc::validate() names (e.g.
/// kForceGains -> "sensor.force.forceGains").
std::string keyFor(ParamField f);

}  // namespace gcmsc::taskfile
