#include "board/linux/options.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gcmsc::board {
namespace {

// "IF0,IF1,IF2" -> opt.can_if; false unless exactly three names of 1..15 characters.
bool splitCanInterfaces(Options& o) {
  const char* s = o.can;
  for (int b = 0; b < can::protocol::kBusCount; ++b) {
    std::size_t n = 0;
    while (s[n] != '\0' && s[n] != ',') ++n;
    if (n == 0 || n >= sizeof o.can_if[b]) return false;
    std::memcpy(o.can_if[b], s, n);
    o.can_if[b][n] = '\0';
    s += n;
    if (b + 1 < can::protocol::kBusCount) {
      if (*s != ',') return false;
      ++s;
    }
  }
  return *s == '\0';
}

}  // namespace

void printUsage(std::FILE* f) {
  std::fputs(
      "usage: gcmsc-board [options]\n"
      "The arm controller card: the cyclic executive, its tasks and the primitive, commanded\n"
      "over UDP (plain mode) or the authenticated uplink, on the card's own arm model or the\n"
      "arm over CAN.\n"
      "  --help               this text, then exit 0\n"
      "  --frames N           run N minor frames, then stop (default 0: until a quit command)\n"
      "  --frame-us U         minor frame period in microseconds, 1000..100000 (default 1000)\n"
      "  --prio P             SCHED_FIFO priority of the executive, 1..99 (default 80)\n"
      "  --cpu C              pin the executive to CPU C (default: not pinned)\n"
      "  --no-rt              no mlockall and no SCHED_FIFO (for a machine without the rights)\n"
      "  --udp PORT           plain command port on 127.0.0.1 (default 0: none)\n"
      "  --telemetry PORT     send status telemetry to 127.0.0.1:PORT (default 0: none)\n"
      "  --can IF0,IF1,IF2    the arm over CAN: its three CAN FD buses on these SocketCAN\n"
      "                       interfaces (docs/can/protocol.md), instead of the perfect plant\n"
      "  --autostart          start the card's guarded move at once (with --can: once the\n"
      "                       devices have settled); not with --uplink\n"
      "  --uplink PORT        the uplink's remote site on UDP PORT: primitives from the\n"
      "                       operator stations, authenticated (needs --key1)\n"
      "  --key1 FILE          station 1's 32-byte key (hex, as gcmsc-umi keygen writes it)\n"
      "  --key2 FILE          station 2's key (optional: a second station)\n"
      "Exit: 0 after --frames or a quit command, 2 on a bad option, others as docs say\n"
      "(board/README.md).\n",
      f);
}

bool parseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_val = i + 1 < argc;
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      o.help = true;
      return true;
    } else if (std::strcmp(a, "--no-rt") == 0) {
      o.rt = false;
    } else if (std::strcmp(a, "--autostart") == 0) {
      o.autostart = true;
    } else if (has_val && std::strcmp(a, "--frames") == 0) {
      o.frames = std::strtol(argv[++i], nullptr, 10);
    } else if (has_val && std::strcmp(a, "--frame-us") == 0) {
      o.frame_us = std::strtol(argv[++i], nullptr, 10);
    } else if (has_val && std::strcmp(a, "--prio") == 0) {
      o.prio = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--cpu") == 0) {
      o.cpu = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--udp") == 0) {
      o.udp_port = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--telemetry") == 0) {
      o.telemetry_port = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--uplink") == 0) {
      o.uplink_port = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    } else if (has_val && std::strcmp(a, "--key1") == 0) {
      o.key1 = argv[++i];
    } else if (has_val && std::strcmp(a, "--key2") == 0) {
      o.key2 = argv[++i];
    } else if (has_val && std::strcmp(a, "--can") == 0) {
      o.can = argv[++i];
    } else {
      std::fprintf(stderr, "gcmsc-board: unknown or incomplete option '%s' (--help lists them)\n",
                   a);
      return false;
    }
  }
  if (o.can != nullptr && !splitCanInterfaces(o)) {
    std::fprintf(stderr, "gcmsc-board: --can takes three interface names: IF0,IF1,IF2\n");
    return false;
  }
  if (o.uplink_port != 0 && (o.key1 == nullptr || o.autostart)) {
    std::fprintf(stderr, "gcmsc-board: --uplink needs --key1, and not --autostart\n");
    return false;
  }
  if (o.frames < 0 || o.frame_us < 1000 || o.frame_us > 100000 || o.prio < 1 || o.prio > 99 ||
      o.udp_port < 0 || o.udp_port > 65535 || o.telemetry_port < 0 || o.telemetry_port > 65535 ||
      o.uplink_port < 0 || o.uplink_port > 65535) {
    std::fprintf(stderr,
                 "gcmsc-board: out of range (frames >= 0, 1000 <= frame-us <= 100000, "
                 "1 <= prio <= 99, ports 0..65535)\n");
    return false;
  }
  return true;
}

}  // namespace gcmsc::board
