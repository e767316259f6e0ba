// libFuzzer target of gcmsc-umi's sequence-file reader (tools/umi/sequence.hpp loadSequence:
// TOML steps and macros naming task files of tasks/paper, with overrides). Besides no crash and
// no sanitizer report:
// - a rejected file yields no steps, and every error is "FILE:LINE:COLUMN: message" or
//   "FILE: message" at the input;
// - an accepted sequence has steps, each with a task path, a label, an accept mask that is not
//   empty and a parameter set that passes gcmsc::validate() again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/gcmsc/params.hpp"
#include "executive/gripper_command.hpp"
#include "host_sim/sim/runner.hpp"
#include "test/lib/fuzz_scratch.hpp"
#include "tools/umi/sequence.hpp"

using namespace gcmsc;
using gcmsc::fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch;
  const std::string path = scratch.write("sequence.toml", data, size);
  const umi::SequenceResult r = umi::loadSequence(path);
  if (!r.ok) {
    if (!r.sequence.steps.empty()) fail("rejected with steps", r.errorText());
    fuzz::requirePlacedErrors(r.errors, path);
    return 0;
  }
  if (!r.errors.empty()) fail("accepted with errors", r.errorText());
  for (const auto& s : r.sequence.steps) {
    if (s.is_gripper) {  // a gripper step: its order is checked as the remote checks it
      if (s.label.empty() || s.grip.accept_mask == 0)
        fail("a gripper step without label or accept mask", s.label);
      if (board::GripperCommand::check(sim::gripperRequestOf(s.grip)) !=
          board::GripperRequestError::kOk)
        fail("a gripper step's order does not check", s.label);
      continue;
    }
    if (s.task_path.empty() || s.label.empty() || s.accept_mask == 0)
      fail("a step without task, label or accept mask", s.label);
    const ValidationError v = validate(s.task.params);
    if (!v.ok()) fail("a step's set does not validate", s.label + ": " + toString(v.field));
  }
  return 0;
}
