// The card's UDP endpoint on 127.0.0.1 for text commands ("start", "stop", "clear", "quit")
// and telemetry (one status line per telemetry period to the last command sender, or to
// --telemetry).
#pragma once

#include <netinet/in.h>

#include <cstdint>

#include "board/linux/options.hpp"

namespace gcmsc::board {

struct Udp {
  int fd = -1;
  sockaddr_in peer{};
  bool have_peer = false;
  std::uint32_t commands = 0;
  std::uint32_t rejected = 0;
};

/// Binds a non-blocking socket on --udp (nothing without it). False (after a message on
/// stderr) if it cannot.
bool openUdp(const Options& opt, Udp& udp);

}  // namespace gcmsc::board
