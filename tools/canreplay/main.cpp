// gcmsc-canreplay: feeds a candump log (candump -L, or gcmsc-sim --can-log) through the GCMSC
// drivers in listen-only mode: every SYNC on can0 opens a cycle, the frames of all buses go to
// the CanMaster, and the CanSupervisor judges each cycle as the executive would.
//   gcmsc-canreplay LOG [--quiet]
// Prints per-cycle faults (unless --quiet), then totals. Exit 0 if the log parsed, 1 on bad
// input (unreadable file, malformed line: reported with its line number), 2 on usage errors.
#include <cstdio>
#include <cstring>

#include "tools/canreplay/candump_replay.hpp"

using namespace gcmsc;

int main(int argc, char** argv) {
  const char* path = nullptr;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else if (path == nullptr && argv[i][0] != '-') {
      path = argv[i];
    } else {
      std::fprintf(stderr,
                   "gcmsc-canreplay: unknown argument '%s'\nusage: gcmsc-canreplay LOG [--quiet]\n",
                   argv[i]);
      return 2;
    }
  }
  if (path == nullptr) {
    std::fprintf(stderr, "usage: gcmsc-canreplay LOG [--quiet]\n");
    return 2;
  }
  std::FILE* in = std::fopen(path, "r");
  if (in == nullptr) {
    std::fprintf(stderr, "gcmsc-canreplay: cannot open '%s'\n", path);
    return 1;
  }
  // Static: the master is large and lives as long as the program.
  static canreplay::CandumpReplay replay(quiet ? nullptr : stdout);
  char line[512], err[320];
  while (std::fgets(line, sizeof line, in) != nullptr) {
    if (!replay.feed(line, path, err, sizeof err)) {
      std::fprintf(stderr, "gcmsc-canreplay: %s\n", err);
      std::fclose(in);
      return 1;
    }
  }
  std::fclose(in);
  replay.finish();
  const auto& c = replay.master().counters();
  const auto& t = replay.totals();
  std::printf("replayed %ld frames (%ld sent by the master), %ld cycles, %ld cycles with faults\n",
              t.frames, t.master_frames, t.cycles, t.faulty);
  std::printf(
      "rx: accepted %u unknown_id %u wrong_length %u wrong_format %u out_of_range %u invalid %u "
      "stale %u duplicate %u wrong_bus %u\n",
      c.accepted, c.unknown_id, c.wrong_length, c.wrong_format, c.out_of_range, c.invalid, c.stale,
      c.duplicate, c.wrong_bus);
  return 0;
}
