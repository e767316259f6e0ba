// gcmsc-uplink-station: a minimal local site for the card, cross-built beside it (test equipment,
// not card code): core's Station over UDP to gcmsc-board --uplink on 127.0.0.1, with the card's
// uplink port (drivers/uplink: socket and MAC). For test/board/board_vcan_test.sh, where both run
// inside the emulated card (qemu-system-aarch64 -icount: virtual time, so the card keeps 1 ms
// frames whatever the host's load; gcmsc-umi is a host program and cannot run there).
//
//   gcmsc-uplink-station KEYFILE PORT [BOARD_UDP_PORT]
//   gcmsc-uplink-station --cut [--can] [--resend-after-restart] KEYFILE PORT BOARD_UDP_PORT
//
// Takes control authority, sends a start and a queued command (the firmware's all-sources set
// without teleoperation, shortened; then the same with the trajectory's destination moved), waits
// for both results and prints, per command, the card's result and cycle count and the
// prediction: the same primitive stepped here on the card's perfect plant (measured = commanded,
// zero valid wrench, still hand controller) from the kinematic plant's home posture, one after
// the other (board/linux/uplink_tasks.cpp uplinkCartesian). Sends "quit" to BOARD_UDP_PORT at the
// end. Exit 0 when every result equals its prediction, 1 otherwise, 2 on errors.
//
// --cut: the card restart (board_vcan_test.sh's restart runs; docs/uplink.md, "Sessions"). Takes
// authority and starts one long primitive (2 s end time); prints "station: command 1 running" at
// the first status report that shows it running (the test then kills the card and boots it
// again). When the link sees the remote's new session epoch (Link::restarts) before the
// command's result, it prints "station: remote restarted: command 1 was cut short" and, as
// gcmsc-umi send does, sends nothing again: it asks for and prints the first status report of the
// restarted card (state, running command, commanded joints' distance from the kinematic plant's
// home posture), sends "quit" and ends with 6. With --resend-after-restart it asks for authority
// again and re-sends command 1, waits for its result and ends with 0. 1: no restart or no result
// within 60 s. --can: for a card whose arm is over CAN (gcmsc-board --uplink --can, the device
// emulators' plant), command 1 is the card's guarded move (board/linux/move_task.hpp: zero-force
// control with the payload compensated, the move relative to where TN is) slowed to 1 s of
// motion, so the card can be cut under it; it ends end_conditions_met about 1.2 s after its
// start.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "board/linux/move_task.hpp"
#include "executive/scenario.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/geometry/geometry.hpp"
#include "core/uplink/messages.hpp"
#include "core/uplink/station.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"

namespace {

using namespace gcmsc;
using namespace gcmsc::uplink;

double nowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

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

PrimitiveCommand longCommand() {
  PrimitiveCommand c = command(0);
  c.params.monitor.endTime = 2.0;
  return c;
}

PrimitiveCommand canMoveCommand() {
  PrimitiveCommand c = command(0);
  c.params = board::move_task::params();
  c.params.trajectory.timeVelVal = 1.0;
  c.params.monitor.endTime = 3.0;
  return c;
}

void sendQuit(UdpSocket& sock, int port) {
  const std::uint8_t quit[] = {'q', 'u', 'i', 't'};
  (void)sock.sendTo(loopbackAddress(static_cast<std::uint16_t>(port)), quit, sizeof quit);
}

/// --cut: a long primitive, the card restarted under it, what the station does then.
int cutShort(Station& st, UdpSocket& sock, UdpStationPort& port, int board_port, bool resend,
             const PrimitiveCommand& cmd) {
  const double t0 = nowS();
  double t = 0.0;
  (void)st.sendSimple(MsgType::kAuthorityRequest, SimpleCommand{100, 0}, t, port);
  bool started = false, running = false, cut = false, resent = false, result = false;
  double cut_at = 0.0;
  int rc = 1;
  static std::uint8_t buf[kMaxFrame + 64];
  static Message m;
  sockaddr_in from{};
  while (t < 60.0 && rc == 1) {
    long n = sock.receive(buf, sizeof buf, from, 0.01);
    t = nowS() - t0;
    for (; n >= 0; n = sock.receive(buf, sizeof buf, from, 0.0)) {
      bool got_status = false;
      (void)st.onDatagram(buf, static_cast<std::size_t>(n), t, m, got_status);
      StatusReport s;
      if (got_status && decode(m, s)) {
        if (!cut && !running && s.state == RemoteState::kRunning && s.command_id == 1) {
          running = true;
          std::printf("station: command 1 running\n");
        } else if (cut && !resend) {
          const double d = (s.status.q_cmd - puma560::homeQ()).cwiseAbs().maxCoeff();
          std::printf(
              "station: card after the restart: state %s, command %u, q_cmd %.6f rad "
              "from home\n",
              toString(s.state), s.command_id, d);
          rc = 6;
        }
      }
      while (st.popDelivered(m)) {
        CommandReply r;
        ResultReport res;
        if (m.header.type == MsgType::kCommandReply && decode(m, r) &&
            r.code == ReplyCode::kAuthorityGranted && (!started || (cut && !resent))) {
          (void)st.sendPrimitive(MsgType::kStart, cmd, t, port);
          if (cut) {
            resent = true;
            std::printf("station: command 1 re-sent after the restart\n");
          }
          started = true;
        } else if (m.header.type == MsgType::kResult && decode(m, res) && res.command_id == 1) {
          std::printf("station: command 1 result %s after %u cycles%s\n", toString(res.result),
                      res.status.cycle, cut ? " (after the restart)" : "");
          result = true;
          if (cut) rc = 0;
        }
      }
    }
    if (!cut && st.link().restarts() > 0) {
      cut = true;
      cut_at = t;
      if (result) {
        std::printf("station: remote restarted after command 1 ended\n");
      } else {
        std::printf(
            "station: remote restarted: command 1 was cut short (%u unacknowledged "
            "dropped)\n",
            st.link().droppedAtRestart());
        if (resend) {
          (void)st.sendSimple(MsgType::kAuthorityRequest, SimpleCommand{101, 0}, t, port);
        } else {
          std::printf("station: command 1 not re-sent (--resend-after-restart not given)\n");
          // Asks for the restarted card's status at once (monitoring needs no authority).
          (void)st.sendSimple(MsgType::kStatusRequest, SimpleCommand{102, 0}, t, port);
        }
      }
    }
    if (cut && !resend && t > cut_at + 5.0) break;  // no status report from the card
    st.poll(t, port);
  }
  sendQuit(sock, board_port);
  std::printf("station: %s after %.2f s\n", rc == 1 ? "FAILED" : "done", t);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  setvbuf(stdout, nullptr, _IOLBF, 0);  // the test reads the lines as they come
  bool cut = false, resend = false, can = false;
  while (argc > 1 && std::strncmp(argv[1], "--", 2) == 0) {
    if (std::strcmp(argv[1], "--cut") == 0) {
      cut = true;
    } else if (std::strcmp(argv[1], "--can") == 0) {
      can = true;
    } else if (std::strcmp(argv[1], "--resend-after-restart") == 0) {
      resend = true;
    } else {
      std::fprintf(stderr, "gcmsc-uplink-station: unknown option %s\n", argv[1]);
      return 2;
    }
    ++argv;
    --argc;
  }
  if (argc < 3 || (cut && argc < 4)) {
    std::fprintf(stderr,
                 "usage: gcmsc-uplink-station KEYFILE PORT [BOARD_UDP_PORT]\n"
                 "       gcmsc-uplink-station --cut [--can] [--resend-after-restart] KEYFILE PORT "
                 "BOARD_UDP_PORT\n");
    return 2;
  }
  static SodiumMac mac;
  if (!sodiumInit()) {
    std::fprintf(stderr, "gcmsc-uplink-station: libsodium cannot be initialised\n");
    return 2;
  }
  if (const KeyResult k = mac.loadKeyFile(argv[1]); !k.ok()) {
    std::fprintf(stderr, "gcmsc-uplink-station: %s: %s\n", argv[1], toString(k.status));
    return 2;
  }
  static UdpSocket sock;
  const sockaddr_in remote = loopbackAddress(static_cast<std::uint16_t>(std::atoi(argv[2])));
  if (sock.open(loopbackAddress(0)) != UdpStatus::kOk) {
    std::perror("gcmsc-uplink-station: socket");
    return 2;
  }
  UdpStationPort port(sock, remote);
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  // --cut: a heartbeat every 0.25 s (1 s by default) without other traffic, so the station
  // hears a restarted card's new epoch sooner (a shorter test; the handling is the same).
  LinkConfig lc;
  if (cut) lc.heartbeat_period = 0.25;
  static Station st(kStation1, mac, lc,
                    static_cast<std::uint64_t>(rt.tv_sec) * 1000000u +
                        static_cast<std::uint64_t>(rt.tv_nsec / 1000));
  if (cut) {
    return cutShort(st, sock, port, std::atoi(argv[3]), resend,
                    can ? canMoveCommand() : longCommand());
  }
  Outcome predicted[kCommands], got[kCommands];
  predict(predicted);
  const double t0 = nowS();
  double t = 0.0;
  (void)st.sendSimple(MsgType::kAuthorityRequest, SimpleCommand{100, 0}, t, port);
  bool sent = false;
  int results = 0;
  static std::uint8_t buf[kMaxFrame + 64];
  static Message m;
  sockaddr_in from{};
  while (results < kCommands && t < 60.0) {
    long n = sock.receive(buf, sizeof buf, from, 0.01);
    t = nowS() - t0;
    for (; n >= 0; n = sock.receive(buf, sizeof buf, from, 0.0)) {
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
  if (argc > 3) sendQuit(sock, std::atoi(argv[3]));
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
