#include "board/linux/uplink_tasks.hpp"

#include <sys/socket.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>

#include "core/uplink/wire.hpp"
#include "executive/frame_plan.hpp"

// Instruction-count markers around the uplink's work (test/board/board_remote_test.sh runs the
// card under qemu-aarch64 with tools/wcet/insn_plugin.c on their addresses, as make wcet does):
// distinct bodies (no identical-code folding), never inlined, a few instructions each.
volatile int g_uplink_mark;
extern "C" {
__attribute__((noinline)) void gcmsc_uplink_b_rx() {
  g_uplink_mark = 1;
}
__attribute__((noinline)) void gcmsc_uplink_e_rx() {
  g_uplink_mark = 2;
}
__attribute__((noinline)) void gcmsc_uplink_b_tick() {
  g_uplink_mark = 3;
}
__attribute__((noinline)) void gcmsc_uplink_e_tick() {
  g_uplink_mark = 4;
}
__attribute__((noinline)) void gcmsc_uplink_b_frame() {
  g_uplink_mark = 5;
}
__attribute__((noinline)) void gcmsc_uplink_e_frame() {
  g_uplink_mark = 6;
}
}

namespace gcmsc::board {
namespace {

// One Cartesian cycle per the primitive's period, on the perfect plant with a zero,
// valid wrench and a still hand controller (as the kinematic plant).
void uplinkCartesian(App* a) {
  if (!cartesianDue(*a)) return;
  const double period_s = a->prim.params().system.cartesianPeriod;
  GcmscInputs in;
  in.q = a->q;
  in.wrench_valid = true;
  in.hand_valid = true;
  GcmscOutputs out;
  const GcmscResult r = a->prim.step(in, out);
  ++a->step;
  if (r == GcmscResult::kRunning) {
    a->servo.setTarget(out.q_cmd, period_s);
    a->q = out.q_cmd;
  } else {
    a->exec->reportFault(StopCause::kPrimitiveEnded, static_cast<std::uint32_t>(r));
  }
}

void uplinkCartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->prim.running()) return;
  uplinkCartesian(a);
}

// Uplink mode: at most kUplinkDatagramsPerFrame datagrams into the remote site (one MAC
// verify each), then its tick (at most one command, one parameter-set job and two frames per
// station: core/uplink/remote_site.hpp), after the Cartesian task of the frame. More datagrams
// wait in the socket's receive buffer for the next frames (1000 a second at 1 ms).
constexpr int kUplinkDatagramsPerFrame = 1;
void uplinkCommands(App* a) {
  UplinkSite& u = *a->uplink;
  gcmsc_uplink_b_frame();
  const double now = static_cast<double>(a->clock.nowNs() - u.t0_ns) * 1e-9;  // [s] since start-up
  u.host.poll();
  static std::uint8_t buf[uplink::kMaxFrame + 64];
  for (int i = 0; i < kUplinkDatagramsPerFrame; ++i) {
    sockaddr_in from{};
    const long n = u.socket.receive(buf, sizeof buf, from, 0.0);
    if (n < 0) break;
    gcmsc_uplink_b_rx();
    std::uint8_t src = 0;
    const uplink::DecodeStatus st =
        u.remote->onDatagram(buf, static_cast<std::size_t>(n), now, src);
    gcmsc_uplink_e_rx();
    u.port.received(st, src, buf, static_cast<std::size_t>(n), from);
  }
  gcmsc_uplink_b_tick();
  u.remote->tick(now, u.host, u.port);
  gcmsc_uplink_e_tick();
  gcmsc_uplink_e_frame();
}

struct DiscardPort final : uplink::DatagramPort {
  void send(std::uint8_t, const std::uint8_t*, std::size_t) override {}
};

// Runs the remote site's command path once before the first frame (as warmUpPlain() does for the
// tasks), on a throwaway instance in the service instance's storage: a start and a queue of the
// all-sources parameter set from the home posture, status, a stop that flushes. So first-touch
// page faults and, under qemu, the translation of that code do not land in a frame.
constexpr std::uint64_t kWarmUpEpoch = 1;  // the throwaway instance's (its frames are local)
void warmUpUplink(App& a, UplinkSite& u, const uplink::RemoteConfig& rc) {
  auto* rs = new (u.storage) uplink::RemoteSite(u.mac1, u.mac2, rc, kWarmUpEpoch, 1);
  uplink::GcmscHost host(a.prim);
  host.setMeasuredJoints(puma560::homeQ());
  DiscardPort port;
  static uplink::PrimitiveCommand cmd;
  cmd.command_id = 1;
  cmd.accept_mask = uplink::resultBit(GcmscResult::kEndConditionsMet);
  cmd.params = scenario::params();
  static std::uint8_t payload[uplink::kPrimitiveCommandSize];
  static std::uint8_t frame[uplink::kMaxFrame];
  const std::size_t n_cmd = uplink::encode(cmd, payload, sizeof payload);
  const std::uint8_t simple[uplink::kSimpleCommandSize] = {1, 0, 0, 0, 0};
  const uplink::MsgType seq[] = {uplink::MsgType::kAuthorityRequest, uplink::MsgType::kStart,
                                 uplink::MsgType::kQueue, uplink::MsgType::kStatusRequest,
                                 uplink::MsgType::kStop};
  double now = 0.0;
  std::uint32_t k = 0;
  for (const uplink::MsgType t : seq) {
    uplink::Header h;
    h.type = t;
    h.src = uplink::kStation1;
    h.dst = uplink::kRemote;
    const bool prim = t == uplink::MsgType::kStart || t == uplink::MsgType::kQueue;
    h.payload_len = static_cast<std::uint16_t>(prim ? n_cmd : sizeof simple);
    h.packet = ++k;
    h.seq = k;
    h.epoch = kWarmUpEpoch;
    const std::size_t n =
        uplink::encodeFrame(h, prim ? payload : simple, u.mac1, frame, sizeof frame);
    std::uint8_t src = 0;
    (void)rs->onDatagram(frame, n, now, src);
    for (int i = 0; i < 4; ++i) rs->tick(now += 0.001, host, port);
  }
  a.prim.abort(GcmscResult::kAborted);
  rs->~RemoteSite();
}

void uplinkCommandTask(void* p) {
  auto* a = static_cast<App*>(p);
  uplinkCommands(a);
  commandTask(a);
}

}  // namespace

std::size_t uplinkTasks(App& a, TaskSpec (&t)[kMaxTasks]) {
  return perfectPlantTasks(a, frame_plan::kUplink, uplinkCartesianTask, uplinkCommandTask, t);
}

std::size_t canUplinkTasks(App& a, TaskSpec (&t)[kMaxTasks]) {
  return canTasks(a, frame_plan::kCanUplink, uplinkCommandTask, t);
}

bool openUplink(App& a, UplinkSite& u) {
  // The remote site (about 200 kB, static). Packet numbers start above anything sent before
  // under the same keys: the wall clock in microseconds (docs/uplink.md, "Known limit").
  if (!uplink::sodiumInit()) {
    std::fprintf(stderr, "gcmsc-board: libsodium cannot be initialised\n");
    return false;
  }
  if (const uplink::KeyResult k = u.mac1.loadKeyFile(a.opt.key1); !k.ok()) {
    std::fprintf(stderr, "gcmsc-board: --key1 %s: %s\n", a.opt.key1, uplink::toString(k.status));
    return false;
  }
  if (a.opt.key2 == nullptr) {
    u.mac2.setKey(uplink::randomKey());  // station 2 cannot talk
  } else if (const uplink::KeyResult k = u.mac2.loadKeyFile(a.opt.key2); !k.ok()) {
    std::fprintf(stderr, "gcmsc-board: --key2 %s: %s\n", a.opt.key2, uplink::toString(k.status));
    return false;
  }
  if (u.socket.open(uplink::loopbackAddress(static_cast<std::uint16_t>(a.opt.uplink_port))) !=
      uplink::UdpStatus::kOk) {
    std::fprintf(stderr, "gcmsc-board: uplink port %d: %s\n", a.opt.uplink_port,
                 std::strerror(errno));
    return false;
  }
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  const std::uint64_t first_packet = static_cast<std::uint64_t>(rt.tv_sec) * 1000000u +
                                     static_cast<std::uint64_t>(rt.tv_nsec / 1000);
  static const gcmsc::uplink::RemoteConfig rc{};
  warmUpUplink(a, u, rc);
  // A fresh session epoch at every start (docs/uplink.md, "Sessions"): what was captured
  // before is of another epoch and rejected.
  const std::uint64_t epoch = uplink::randomEpoch();
  u.remote = new (u.storage) gcmsc::uplink::RemoteSite(u.mac1, u.mac2, rc, epoch, first_packet);
  std::printf("uplink: session epoch %016llx\n", static_cast<unsigned long long>(epoch));
  gcmsc::uplink::RemoteSite& remote = *u.remote;
  u.t0_ns = a.clock.nowNs();
  if (a.can_mode) {
    u.host.setStartGate(canSettled, &a);  // the joints are the encoders' from the first cycle
  } else {
    a.q = puma560::homeQ();
    a.servo.reset(a.q);
  }
  u.host.setExecutive(a.exec);
  remote.tick(0.0, u.host, u.port);
  std::printf("uplink: remote site on 127.0.0.1:%d\n", a.opt.uplink_port);
  a.uplink = &u;
  return true;
}

void printUplinkSummary(const UplinkSite& u) {
  const gcmsc::uplink::RemoteCounters& c = u.remote->counters();
  std::printf(
      "uplink: %u commands (station 1: %u, station 2: %u), %u primitives run, %u results, "
      "%u flushed, %u link-loss stops, %u refused by the executive, station 1: %u frames "
      "rejected, %u messages dropped (outbox full: station 1 %u, station 2 %u)\n",
      c.commands, c.commandsFrom(gcmsc::uplink::kStation1),
      c.commandsFrom(gcmsc::uplink::kStation2), c.started, c.results, c.flushed, c.link_loss_stops,
      u.host.refusedStarts(), u.remote->link(gcmsc::uplink::kStation1).counters().rx.rejected(),
      c.outbox_overflow, c.outboxOverflow(gcmsc::uplink::kStation1),
      c.outboxOverflow(gcmsc::uplink::kStation2));
}

}  // namespace gcmsc::board
