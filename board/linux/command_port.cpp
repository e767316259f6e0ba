#include "board/linux/command_port.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace gcmsc::board {

bool openUdp(const Options& opt, Udp& udp) {
  if (opt.udp_port == 0) return true;
  udp.fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(opt.udp_port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (udp.fd < 0 || bind(udp.fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "gcmsc-board: udp port %d: %s\n", opt.udp_port, std::strerror(errno));
    return false;
  }
  if (opt.telemetry_port != 0) {
    udp.peer = addr;
    udp.peer.sin_port = htons(static_cast<std::uint16_t>(opt.telemetry_port));
    udp.have_peer = true;
  }
  return true;
}

}  // namespace gcmsc::board
