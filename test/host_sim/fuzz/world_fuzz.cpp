// libFuzzer target of the world-file reader (host_sim/sim/world.hpp loadWorld: TOML naming task
// files of tasks/paper for each part's scene and operator script). Besides no crash and no
// sanitizer report:
// - a rejected file yields no world, and every error is "FILE:LINE:COLUMN: message" or
//   "FILE: message" at the input;
// - an accepted world has parts, the first with a scene; every scene's parameter set passes
//   gcmsc::validate() again; every gripper is none/close/open; every operator script's segments
//   are finite with t0 < t1 on joints 0..5; describe() and envAt() answer for every part.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/gcmsc/params.hpp"
#include "host_sim/sim/world.hpp"
#include "test/lib/fuzz_scratch.hpp"

using namespace gcmsc;
using gcmsc::fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch;
  const std::string path = scratch.write("world.toml", data, size);
  const sim::WorldLoad w = sim::loadWorld(path);
  if (!w.ok()) {
    fuzz::requirePlacedErrors(w.errors, path);
    return 0;
  }
  if (!w.errors.empty()) fail("accepted with errors", w.errorText());
  const sim::World& world = *w.world;
  if (world.parts.empty() || !world.parts.front().scene) fail("accepted without a first scene", "");
  for (std::size_t k = 0; k < world.parts.size(); ++k) {
    const sim::WorldPart& p = world.parts[k];
    if (p.scene) {
      const ValidationError v = validate(p.scene->task.params);
      if (!v.ok()) fail("a part's set does not validate", toString(v.field));
    }
    if (p.gripper != "none" && p.gripper != "close" && p.gripper != "open")
      fail("gripper accepted", p.gripper);
    for (const auto& g : p.op.segments)
      if (!(std::isfinite(g.t0) && std::isfinite(g.t1) && std::isfinite(g.delta) && g.t0 < g.t1 &&
            g.joint >= 0 && g.joint < 6))
        fail("operator segment accepted", p.operator_file);
    if (world.envAt(k).empty()) fail("a part without a live scene", p.name);
  }
  if (world.describe().empty()) fail("no description", "");
  return 0;
}
