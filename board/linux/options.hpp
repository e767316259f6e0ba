// gcmsc-board's command line:
//   gcmsc-board [--help] [--frames N] [--frame-us U] [--prio P] [--cpu C] [--no-rt]
//               [--udp PORT] [--telemetry PORT] [--can IF0,IF1,IF2] [--autostart]
//               [--uplink PORT --key1 FILE [--key2 FILE]]
// --uplink with --can: the uplink's primitives on the arm over CAN; --autostart not with --uplink.
#pragma once

#include <cstdio>

#include "drivers/devices/protocol.hpp"

namespace gcmsc::board {

struct Options {
  long frames = 0;  // 0: run until a "quit" command
  long frame_us = 1000;
  int prio = 80;
  int cpu = -1;
  bool rt = true;
  int udp_port = 0;
  int telemetry_port = 0;
  const char* can = nullptr;  // "IF0,IF1,IF2": the arm over CAN
  char can_if[can::protocol::kBusCount][16] = {};
  bool autostart = false;
  int uplink_port = 0;  // the uplink's remote site (needs --key1)
  const char* key1 = nullptr;
  const char* key2 = nullptr;
  bool help = false;  // --help: print the options and exit 0
};

/// Parses argv into o; false (after a message on stderr) on an unknown option or a value out of
/// range.
bool parseArgs(int argc, char** argv, Options& o);

/// Writes what each option does (gcmsc-board --help) to f.
void printUsage(std::FILE* f);

}  // namespace gcmsc::board
