// libFuzzer target of gcmsc-replay's CSV input (tools/replay/replay.hpp run), the task being
// tasks/paper/card_seat.toml (trajectory and force control, 10 ms rows). Besides no crash and no
// sanitizer report:
// - malformed input (exit kBadInput) or a start() refusal (kStartRejected) writes nothing to
//   out and one error line naming "in.csv:LINE:";
// - a replay that ran (kOk) writes the output header and at most one row per input row, each
//   with the 27 columns and only finite numbers.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "host_sim/taskfile/taskfile.hpp"
#include "test/lib/fuzz_scratch.hpp"
#include "tools/replay/replay.hpp"

using namespace gcmsc;
using gcmsc::fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const taskfile::LoadResult task =
      taskfile::loadFile(std::string(GCMSC_SOURCE_DIR) + "/tasks/paper/card_seat.toml");
  if (!task.ok()) fail("card_seat.toml does not load", task.errorText());
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  std::ostringstream out, err;
  const int rc = replay::run(*task.task, in, "in.csv", out, err);
  const std::string e = err.str(), o = out.str();
  if (rc == replay::kBadInput || rc == replay::kStartRejected) {
    if (!o.empty()) fail("a refused input wrote output", o.substr(0, 200));
    if (e.find("in.csv:") == std::string::npos || e.find('\n') != e.size() - 1)
      fail("not one error line naming in.csv:LINE", e);
    return 0;
  }
  if (rc != replay::kOk) fail("unexpected exit code", std::to_string(rc));
  std::size_t input_lines = 1;
  for (char c : text) input_lines += c == '\n';
  std::istringstream lines(o);
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    std::size_t commas = 0;
    for (char c : line) commas += c == ',';
    if (commas != 26) fail("an output row without 27 columns", line);
    if (n++ > 0 && (line.find("nan") != std::string::npos || line.find("inf") != std::string::npos))
      fail("a number that is not finite in the output", line);
  }
  if (n < 2 || n > input_lines) fail("output rows do not match input rows", std::to_string(n));
  return 0;
}
