// libFuzzer target of the task-file loader (host_sim/taskfile: TOML -> validated GcmscParams,
// the [scene] and [operator] sections). Besides no crash and no sanitizer report:
// - a rejected file yields no task and no scene, and every error names the file and a key
//   (only a TOML syntax error, the single error of a file that does not parse, has none);
// - an accepted file's parameter set passes gcmsc::validate() again, its env is one of the
//   known environments, its gripper one of none/close/open, and its operator script holds
//   finite segments with t0 < t1 on joints 0..5.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/gcmsc/params.hpp"
#include "host_sim/taskfile/taskfile.hpp"
#include "test/lib/fuzz_scratch.hpp"

using namespace gcmsc;
using gcmsc::fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const taskfile::LoadResult r = taskfile::loadString(text, "fuzz.toml");
  if (!r.ok()) {
    if (r.scene || r.errors.empty()) fail("a rejected file yields a scene or no error", "");
    for (const auto& e : r.errors) {
      if (e.file != "fuzz.toml" || e.message.empty())
        fail("error without file or reason", e.toString());
      if (e.key.empty() && r.errors.size() != 1) fail("error without key", r.errorText());
    }
    return 0;
  }
  if (!r.errors.empty() || !r.scene) fail("accepted with errors or without scene", r.errorText());
  const ValidationError v = validate(r.task->params);
  if (!v.ok()) fail("accepted set does not validate", toString(v.field));
  const taskfile::Scene& s = *r.scene;
  bool env_known = false;
  for (const auto& e : taskfile::kEnvironments) env_known = env_known || e == s.env;
  if (!env_known) fail("unknown env accepted", s.env);
  if (s.gripper != "none" && s.gripper != "close" && s.gripper != "open")
    fail("gripper accepted", s.gripper);
  for (const auto& g : s.operator_script.segments) {
    if (!(std::isfinite(g.t0) && std::isfinite(g.t1) && std::isfinite(g.delta) && g.t0 < g.t1 &&
          g.joint >= 0 && g.joint < 6))
      fail("operator segment accepted", std::to_string(g.t0) + " " + std::to_string(g.t1));
  }
  for (const auto& [k, sv] : s.values)
    if (!std::isfinite(sv.value)) fail("scene value not finite", k);
  return 0;
}
