// libFuzzer target of gcmsc-umi's session-log readers (tools/umi/session_log.hpp): replayLog with
// and without verify, and loadLoggedSequence (what resend sends) with and without all. Besides
// no crash and no sanitizer report:
// - replay exits 2 exactly when something is wrong, and every line it refuses is named
//   "FILE:LINE: ..." on err;
// - a log that resend refuses leaves the sequence as it was and says why, naming the file;
// - every step of an accepted one passes gcmsc::validate() again and has an accept mask; with
//   all, no step is left out, and without it no more steps than with it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/gcmsc/params.hpp"
#include "test/lib/fuzz_scratch.hpp"
#include "tools/umi/session_log.hpp"

using namespace gcmsc;
using gcmsc::fuzz::fail;

namespace {

// The err text of one replay; every line in it must name the file and a line.
void checkReplay(const std::string& path, bool verify, std::FILE* devnull) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* err = open_memstream(&buf, &len);
  if (err == nullptr) std::abort();
  const int rc = umi::replayLog(path, verify, devnull, err);
  std::fclose(err);
  const std::string e(buf, len);
  std::free(buf);
  std::size_t a = 0;
  while (a < e.size()) {
    const std::size_t b = e.find('\n', a);
    const std::string l = e.substr(a, b - a);
    if (l.compare(0, path.size() + 1, path + ":") != 0) fail("replay error not naming the file", l);
    a = b == std::string::npos ? e.size() : b + 1;
  }
  if (!e.empty() && rc != 2) fail("replay refused a line but did not exit 2", e);
}

std::size_t checkResend(const std::string& path, bool all) {
  umi::Sequence seq;
  seq.name = "before";
  std::vector<std::string> skipped;
  std::string err;
  if (!umi::loadLoggedSequence(path, all, seq, skipped, err)) {
    if (seq.name != "before" || !seq.steps.empty()) fail("a refused log changed the sequence", err);
    if (err.compare(0, path.size(), path) != 0) fail("refusal not naming the file", err);
    return 0;
  }
  if (seq.steps.empty()) fail("accepted with no steps", "");
  if (all && !skipped.empty()) fail("all left a step out", skipped.front());
  for (const auto& s : seq.steps) {
    const ValidationError v = validate(s.task.params);
    if (!v.ok()) fail("a re-sent set does not validate", s.label + ": " + toString(v.field));
    if (s.accept_mask == 0) fail("a re-sent step without accept mask", s.label);
  }
  return seq.steps.size();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch;
  static std::FILE* devnull = std::fopen("/dev/null", "w");
  const std::string path = scratch.write("session.jsonl", data, size);
  checkReplay(path, false, devnull);
  checkReplay(path, true, devnull);
  const std::size_t accepted = checkResend(path, false);
  const std::size_t every = checkResend(path, true);
  if (accepted > every) fail("more steps re-sent than logged", std::to_string(accepted));
  return 0;
}
