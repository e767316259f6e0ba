// Sequence files of the operator station (gcmsc-umi): an ordered list of primitives, each a
// task file (host_sim/taskfile, the paper's units) with parameter overrides, and reusable macros
// (e.g. grasp, remove the ORU, move, insert, ungrasp). Schema in tools/umi/README.md.
//
// A step's overrides are applied to the task file's own TOML (same keys, same units) before the
// task-file loader converts and validates it, so a bad override is reported exactly like a bad
// task file and nothing runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/messages.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::umi {

/// A step is a primitive (a task file) or a gripper command (`gripper = "close"`, ...).
struct Step {
  std::string label;                   ///< "macro/step name" or the step's name
  bool is_gripper = false;             ///< a gripper step: grip is set, task and scene are not
  uplink::GripperOrder grip;           ///< SI units, checked like the remote's gripper does
  std::string task_path;               ///< resolved path of the task file
  std::vector<std::string> overrides;  ///< "dotted.key = value" as written, for display and logs
  std::uint32_t accept_mask = 0;       ///< results that let the sequence continue
  taskfile::Task task;                 ///< loaded with the overrides applied, validated
  taskfile::Scene scene;               ///< the task file's scene (its simulation's surroundings)
};

struct Sequence {
  std::string file;
  std::string name;
  std::vector<Step> steps;
};

struct SequenceResult {
  bool ok = false;
  Sequence sequence;
  std::vector<std::string> errors;  ///< "file:line:col: message", one per problem
  std::string errorText() const;
};

/// Result names accepted by default: a primitive that met its termination conditions, ran out
/// its ending-segment time or was ended by the operator (operator_end: the normal end of a
/// shared-control step).
std::uint32_t defaultAcceptMask();
/// "pos_threshold" -> kPosThreshold; false if the name is not a stopping result.
bool resultFromName(const std::string& name, GcmscResult& out);
std::string acceptNames(std::uint32_t mask);
/// A step's accept list as text: result names of its primitive or of its gripper command.
std::string stepAcceptNames(const Step& s);

SequenceResult loadSequence(const std::string& path);

}  // namespace gcmsc::umi
