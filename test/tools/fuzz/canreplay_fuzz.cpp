// libFuzzer target of gcmsc-canreplay's candump log reader (tools/canreplay/candump_replay.hpp),
// the input being a whole log fed line by line as the tool does. Besides no crash and no
// sanitizer report:
// - a refused line names "log:LINE:" with the line's own number and leaves the replay's totals
//   and the master's counters as they were before it;
// - the totals add up: every frame line is a SYNC, a frame the master sends, or a frame given to
//   the master; the master's receive counters never exceed the frames given to it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "test/lib/fuzz_scratch.hpp"
#include "tools/canreplay/candump_replay.hpp"

using namespace gcmsc;
using gcmsc::fuzz::fail;

namespace {
std::uint64_t counted(const can::CanMaster& m) {
  const auto& c = m.counters();
  return std::uint64_t{c.accepted} + c.unknown_id + c.wrong_length + c.wrong_format +
         c.out_of_range + c.invalid + c.stale + c.duplicate + c.wrong_bus;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto replay = std::make_unique<canreplay::CandumpReplay>(nullptr);
  char line[512], err[320];
  std::size_t i = 0;
  long syncs_and_master = 0;
  while (i < size) {
    // fgets's view of the text: up to a newline, at most 511 characters.
    std::size_t n = 0;
    while (i + n < size && n < sizeof line - 1 && data[i + n] != '\n') ++n;
    if (i + n < size && n < sizeof line - 1) ++n;  // the newline
    std::memcpy(line, data + i, n);
    line[n] = '\0';
    i += n;
    if (std::strlen(line) != n) break;  // a NUL: fgets would cut the line there too
    const canreplay::ReplayTotals before = replay->totals();
    const std::uint64_t counted_before = counted(replay->master());
    if (!replay->feed(line, "log", err, sizeof err)) {
      const std::string e(err), want = "log:" + std::to_string(before.lines + 1) + ": ";
      if (e.compare(0, want.size(), want) != 0) fail("error not naming the line", e);
      const canreplay::ReplayTotals& t = replay->totals();
      if (t.lines != before.lines || t.frames != before.frames || t.polled != before.polled ||
          counted(replay->master()) != counted_before)
        fail("a refused line changed the replay", e);
      return 0;
    }
  }
  replay->finish();
  const canreplay::ReplayTotals& t = replay->totals();
  syncs_and_master = t.frames - t.polled - t.master_frames;
  if (syncs_and_master < 0 || t.cycles > syncs_and_master || t.faulty > t.cycles)
    fail("totals do not add up", std::to_string(t.frames));
  if (counted(replay->master()) > static_cast<std::uint64_t>(t.polled))
    fail("master counted more frames than it was given", std::to_string(t.polled));
  return 0;
}
