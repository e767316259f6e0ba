// gcmsc-uplink-station: a minimal local site for the card, cross-built beside it (test equipment,
// not card code): core's Station over UDP to gcmsc-board --uplink on 127.0.0.1, the card's MAC
// (board/linux/uplink.cpp). For test/board/board_vcan_test.sh, where both run inside the
// emulated card (qemu-system-aarch64 -icount: virtual time, so the card keeps 1 ms frames
// whatever the host's load; gcmsc-umi is a host program and cannot run there).
//
//   gcmsc-uplink-station KEYFILE PORT [BOARD_UDP_PORT]
//
// Takes control authority, sends a start and a queued command (the firmware's all-sources set
// without teleoperation, shortened; then the same with the trajectory's destination moved), waits
// for both results and prints, per command, the card's result and cycle count and the
// prediction: the same primitive stepped here on the card's perfect plant (measured = commanded,
// zero valid wrench, still hand controller) from the kinematic plant's home posture, one after
// the other (board/linux/uplink_tasks.cpp uplinkCartesian). Sends "quit" to BOARD_UDP_PORT at the
// end. Exit 0 when every result equals its prediction, 1 otherwise, 2 on errors.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "executive/scenario.hpp"
#include "board/linux/uplink.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/geometry/geometry.hpp"
#include "core/uplink/messages.hpp"
#include "core/uplink/station.hpp"

namespace {

using namespace gcmsc;
using namespace gcmsc::uplink;

double nowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct UdpPort final : DatagramPort {
  int fd = -1;
  sockaddr_in remote{};
  void send(std::uint8_t, const std::uint8_t* d, std::size_t n) override {
    (void)sendto(fd, d, n, 0, reinterpret_cast<const sockaddr*>(&remote), sizeof remote);
  }
};

constexpr int kCommands = 2;

PrimitiveCommand command(int k) {
  PrimitiveCommand c;
  c.command_id = 1 + static_cast<std::uint32_t>(k);
  c.accept_mask = 0xFFFFFFFFu >> (31 - static_cast<unsigned>(kLastGcmscResult));  // all results
  c.params = board::scenario::params();
  c.params.fusion.teleop = false;
  c.params.monitor.endTime = 0.3;
  if (k == 1) c.params.trajectory.trTnDest = trans(0.0, 0.01, -0.01);
  return c;
}

struct Outcome {
  GcmscResult result = GcmscResult::kIdle;
  std::uint32_t cycles = 0;
};

// The card's uplink Cartesian cycle on its perfect plant, command after command.
void predict(Outcome out[kCommands]) {
  static Gcmsc prim(puma560::model());
  JointVec<6> q = puma560::homeQ();
  for (int k = 0; k < kCommands; ++k) {
    const PrimitiveCommand c = command(k);
    if (!prim.start(c.params, q).ok()) {
      out[k].result = GcmscResult::kInvalidParameters;
      continue;
    }
    for (int i = 0; i < 1000000 && prim.running(); ++i) {
      GcmscInputs in;
      in.q = q;
      in.wrench_valid = true;
      in.hand_valid = true;
      GcmscOutputs o;
      if (prim.step(in, o) == GcmscResult::kRunning) q = o.q_cmd;
    }
    out[k].result = prim.status().result;
    out[k].cycles = prim.status().cycle;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gcmsc-uplink-station KEYFILE PORT [BOARD_UDP_PORT]\n");
    return 2;
  }
  static board::BoardMac mac;
  const char* why = "";
  if (!board::sodiumReady() || !mac.loadKeyFile(argv[1], &why)) {
    std::fprintf(stderr, "gcmsc-uplink-station: %s: %s\n", argv[1], why);
    return 2;
  }
  UdpPort port;
  port.fd = socket(AF_INET, SOCK_DGRAM, 0);
  port.remote.sin_family = AF_INET;
  port.remote.sin_port = htons(static_cast<std::uint16_t>(std::atoi(argv[2])));
  port.remote.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  sockaddr_in self{};
  self.sin_family = AF_INET;
  self.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (port.fd < 0 || bind(port.fd, reinterpret_cast<sockaddr*>(&self), sizeof self) != 0) {
    std::perror("gcmsc-uplink-station: socket");
    return 2;
  }
  Outcome predicted[kCommands], got[kCommands];
  predict(predicted);
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  static Station st(kStation1, mac, LinkConfig{},
                    static_cast<std::uint64_t>(rt.tv_sec) * 1000000u +
                        static_cast<std::uint64_t>(rt.tv_nsec / 1000));
  const double t0 = nowS();
  double t = 0.0;
  (void)st.sendSimple(MsgType::kAuthorityRequest, SimpleCommand{100, 0}, t, port);
  bool sent = false;
  int results = 0;
  static std::uint8_t buf[kMaxFrame + 64];
  static Message m;
  while (results < kCommands && t < 60.0) {
    pollfd p{port.fd, POLLIN, 0};
    (void)::poll(&p, 1, 10);
    t = nowS() - t0;
    for (;;) {
      const ssize_t n = recv(port.fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) break;
      bool status = false;
      (void)st.onDatagram(buf, static_cast<std::size_t>(n), t, m, status);
      while (st.popDelivered(m)) {
        if (m.header.type == MsgType::kCommandReply) {
          CommandReply r;
          if (!decode(m, r)) continue;
          std::printf("reply %u: %s\n", r.command_id, toString(r.code));
          if (r.command_id == 100 && r.code == ReplyCode::kAuthorityGranted && !sent) {
            (void)st.sendPrimitive(MsgType::kStart, command(0), t, port);
            (void)st.sendPrimitive(MsgType::kQueue, command(1), t, port);
            sent = true;
          }
        } else if (m.header.type == MsgType::kResult) {
          ResultReport r;
          if (!decode(m, r) || r.command_id < 1 || r.command_id > kCommands) continue;
          got[r.command_id - 1] = Outcome{r.result, r.status.cycle};
          ++results;
        }
      }
    }
    st.poll(t, port);
  }
  if (argc > 3) {
    sockaddr_in b = port.remote;
    b.sin_port = htons(static_cast<std::uint16_t>(std::atoi(argv[3])));
    (void)sendto(port.fd, "quit", 4, 0, reinterpret_cast<const sockaddr*>(&b), sizeof b);
  }
  bool same = results == kCommands;
  for (int k = 0; k < kCommands; ++k) {
    std::printf("station: command %d: card %s (%u cycles), predicted %s (%u cycles)\n", k + 1,
                toString(got[k].result), got[k].cycles, toString(predicted[k].result),
                predicted[k].cycles);
    same = same && got[k].result == predicted[k].result && got[k].cycles == predicted[k].cycles;
  }
  std::printf("station: %d of %d results after %.2f s, %s\n", results, kCommands, t,
              same ? "all as predicted" : "NOT as predicted");
  return same ? 0 : 1;
}
