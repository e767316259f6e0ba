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

bool parseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_val = i + 1 < argc;
    if (std::strcmp(a, "--no-rt") == 0) {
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
      std::fprintf(stderr, "gcmsc-board: unknown or incomplete option '%s'\n", a);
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
