// gcmsc-uplink-a64: the remote site's work per stage and per call on aarch64, in instructions
// (qemu-aarch64 with the TCG plugin tools/wcet/insn_plugin.c between the marker functions below;
// test/board/uplink_a64_insn_test.sh). The card's code: core's RemoteSite and codec, the card's
// MAC (drivers/uplink: libsodium crypto_auth, linked statically), the firmware's
// all-sources parameter set (executive/scenario.hpp) from its start posture.
// INSTRUCTIONS, NOT CYCLES.
//
// Pairs (in this order; each measured kRuns times):
//   0 verify       crypto_auth_verify over a start frame's 1937 authenticated bytes
//   1 decodeframe  decodeFrame of the 1969-byte start frame (wire checks, MAC, replay window)
//   2 decodecmd    decode() of its 1909-byte PrimitiveCommand payload
//   3 validate     gcmsc::validate() of the parameter set
//   4 start        Gcmsc::start (validates again, arms the nominal segment)
//   5 reply        CommandReply encode + frame + MAC
//   6 status       StatusReport encode + frame + MAC
//   7 result       ResultReport encode + frame + MAC
//   8 rs_rx        RemoteSite::onDatagram of the start frame
//   9 rs_tick      every RemoteSite::tick of the sequence below (its maximum is the worst tick)
//  10 rs_frame     every frame of it: the datagram of the frame (if any) and the tick
// The sequence (per run, on a fresh RemoteSite; stations 1 and 2 heard): authority request,
// status request from station 2, a start and 15 queued commands, ticks until the primitive runs
// and the queue holds 15, a stop (abort, 16 results to both stations), ticks until the outboxes
// are empty; every datagram from the stations handed in one per tick, as on the card.
#include <cstdio>
#include <cstring>
#include <new>

#include "executive/scenario.hpp"
#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/messages.hpp"
#include "core/uplink/remote_site.hpp"
#include "core/uplink/wire.hpp"
#include "drivers/uplink/sodium_mac.hpp"

// Markers: distinct bodies (no identical-code folding), never inlined.
volatile int g_ua_mark;
#define GCMSC_UA_MARKS(X) \
  X(verify, 1)            \
  X(decodeframe, 2)       \
  X(decodecmd, 3)         \
  X(validate, 4)          \
  X(start, 5)             \
  X(reply, 6)             \
  X(status, 7)            \
  X(result, 8)            \
  X(rs_rx, 9)             \
  X(rs_tick, 10)          \
  X(rs_frame, 11)
#define GCMSC_UA_DEFINE(name, k)                                  \
  extern "C" __attribute__((noinline)) void gcmsc_ua_b_##name() { \
    g_ua_mark = 2 * (k);                                          \
  }                                                               \
  extern "C" __attribute__((noinline)) void gcmsc_ua_e_##name() { \
    g_ua_mark = 2 * (k) + 1;                                      \
  }
GCMSC_UA_MARKS(GCMSC_UA_DEFINE)

namespace {

// The remote site's session epoch here (the frames are made for it).
constexpr std::uint64_t kEpoch = 0x5e55;

using namespace gcmsc;
using namespace gcmsc::uplink;
namespace scenario = gcmsc::board::scenario;

constexpr int kRuns = 5;

struct CountPort final : DatagramPort {
  unsigned frames = 0;
  void send(std::uint8_t, const std::uint8_t*, std::size_t) override { ++frames; }
};

SodiumMac g_mac1, g_mac2;
std::uint8_t g_payload[kPrimitiveCommandSize];
std::uint8_t g_frame[kMaxFrame];
alignas(RemoteSite) unsigned char g_rs_storage[sizeof(RemoteSite)];
Message g_msg;
PrimitiveCommand g_cmd;

std::size_t frameOf(MsgType t, std::uint8_t src, std::uint64_t pkt, std::uint32_t seq,
                    const std::uint8_t* p, std::size_t n, const MacPort& mac, std::uint8_t* out) {
  Header h;
  h.type = t;
  h.src = src;
  h.dst = kRemote;
  h.payload_len = static_cast<std::uint16_t>(n);
  h.packet = pkt;
  h.seq = seq;
  h.epoch = kEpoch;
  return encodeFrame(h, p, mac, out, kMaxFrame);
}

template <typename Msg>
void encodeAndMac(const Msg& m, MsgType t, std::uint64_t pkt) {
  static std::uint8_t p[kMaxPayload];
  static std::uint8_t f[kMaxFrame];
  Header h;
  h.type = t;
  h.src = kRemote;
  h.dst = kStation1;
  h.seq = t == MsgType::kStatus ? 0 : 1;
  h.packet = pkt;
  h.payload_len = static_cast<std::uint16_t>(encode(m, p, sizeof p));
  if (encodeFrame(h, p, g_mac1, f, sizeof f) == 0) std::printf("encode failed\n");
}

// The remote-site sequence (see the top of the file); false if it did not go as planned.
bool remoteSequence(Gcmsc& prim) {
  auto* rs = new (g_rs_storage) RemoteSite(g_mac1, g_mac2, RemoteConfig{}, kEpoch);
  GcmscHost host(prim);
  host.setMeasuredJoints(scenario::startQ());
  CountPort port;
  double now = 0.0;
  static std::uint8_t rx[kMaxFrame];
  const std::uint8_t simple[kSimpleCommandSize] = {1, 0, 0, 0, 0};
  std::uint64_t pkt1 = 1, pkt2 = 1;
  std::uint32_t seq1 = 1, seq2 = 1;
  // Datagrams waiting "in the socket", handed in one per tick.
  struct Pending {
    std::size_t n = 0;
    std::uint8_t bytes[kMaxFrame];
  };
  static Pending queue[24];
  std::size_t q_in = 0, q_out = 0;
  auto push = [&](MsgType t, std::uint8_t src) {
    const bool param = t == MsgType::kStart || t == MsgType::kQueue;
    const MacPort& mac = src == kStation1 ? static_cast<const MacPort&>(g_mac1) : g_mac2;
    Pending& p = queue[q_in++];
    p.n = src == kStation1 ? frameOf(t, src, pkt1++, seq1++, param ? g_payload : simple,
                                     param ? kPrimitiveCommandSize : sizeof simple, mac, p.bytes)
                           : frameOf(t, src, pkt2++, seq2++, simple, sizeof simple, mac, p.bytes);
  };
  auto frame = [&]() {
    now += 0.001;
    gcmsc_ua_b_rs_frame();
    if (q_out < q_in) {
      std::memcpy(rx, queue[q_out].bytes, queue[q_out].n);
      std::uint8_t src = 0;
      const bool start = queue[q_out].n > RemoteSite::kHeavyFrame;
      if (start) gcmsc_ua_b_rs_rx();
      (void)rs->onDatagram(rx, queue[q_out].n, now, src);
      if (start) gcmsc_ua_e_rs_rx();
      ++q_out;
    }
    // The primitive is not stepped: it stays running until the stop.
    gcmsc_ua_b_rs_tick();
    rs->tick(now, host, port);
    gcmsc_ua_e_rs_tick();
    gcmsc_ua_e_rs_frame();
  };
  push(MsgType::kAuthorityRequest, kStation1);
  push(MsgType::kStatusRequest, kStation2);
  for (int k = 0; k < 16; ++k) push(k ? MsgType::kQueue : MsgType::kStart, kStation1);
  for (int i = 0; i < 200 && (q_out < q_in || rs->state() != RemoteState::kRunning); ++i) frame();
  const bool queued = rs->state() == RemoteState::kRunning && rs->queueDepth() == 15;
  if (!queued)
    std::printf(
        "set-up: state %s queue %zu started %u refused %u results %u commands %u accepted %u "
        "noauth %u bad %u\n",
        toString(rs->state()), rs->queueDepth(), rs->counters().started,
        rs->counters().start_refused, rs->counters().results, rs->counters().commands,
        rs->counters().reply(ReplyCode::kAccepted), rs->counters().reply(ReplyCode::kNoAuthority),
        rs->counters().reply(ReplyCode::kBadPayload));
  push(MsgType::kStop, kStation1);
  for (int i = 0; i < 200 && (q_out < q_in || rs->outboxDepth(1) + rs->outboxDepth(2) > 0); ++i)
    frame();
  const bool flushed = rs->state() == RemoteState::kHolding && rs->counters().flushed == 15;
  if (!queued || !flushed)
    std::printf("sequence: queued %d flushed %d (state %s, %u flushed)\n", queued, flushed,
                toString(rs->state()), rs->counters().flushed);
  rs->~RemoteSite();
  prim.abort(GcmscResult::kAborted);
  return queued && flushed;
}

}  // namespace

int main() {
  if (!sodiumInit()) return 2;
  // Random keys: HMAC-SHA512 runs the same instructions whatever the key and the data.
  for (SodiumMac* m : {&g_mac1, &g_mac2}) m->setKey(randomKey());
  g_cmd.command_id = 1;
  g_cmd.accept_mask = resultBit(GcmscResult::kEndConditionsMet);
  g_cmd.params = scenario::params();
  if (encode(g_cmd, g_payload, sizeof g_payload) != kPrimitiveCommandSize) return 3;
  const std::size_t n =
      frameOf(MsgType::kStart, kStation1, 1, 1, g_payload, sizeof g_payload, g_mac1, g_frame);
  static Gcmsc prim(puma560::model());
  int bad = 0;
  for (int run = 0; run < kRuns; ++run) {
    gcmsc_ua_b_verify();
    const bool ok = g_mac1.verify(g_frame, n - kMacSize, g_frame + n - kMacSize);
    gcmsc_ua_e_verify();
    ReplayWindow w;
    gcmsc_ua_b_decodeframe();
    const DecodeStatus st = decodeFrame(g_frame, n, kRemote, kStation1, g_mac1, kEpoch, w, g_msg);
    gcmsc_ua_e_decodeframe();
    gcmsc_ua_b_decodecmd();
    const bool dec = decode(g_msg, g_cmd);
    gcmsc_ua_e_decodecmd();
    gcmsc_ua_b_validate();
    const ValidationError e = validate(g_cmd.params);
    gcmsc_ua_e_validate();
    gcmsc_ua_b_start();
    const ValidationError s = prim.start(g_cmd.params, scenario::startQ());
    gcmsc_ua_e_start();
    prim.abort(GcmscResult::kAborted);
    CommandReply r;
    r.command_id = 1;
    gcmsc_ua_b_reply();
    encodeAndMac(r, MsgType::kCommandReply, 1);
    gcmsc_ua_e_reply();
    StatusReport sr;
    sr.status = toBlock(prim.status());
    gcmsc_ua_b_status();
    encodeAndMac(sr, MsgType::kStatus, 2);
    gcmsc_ua_e_status();
    ResultReport rr;
    gcmsc_ua_b_result();
    encodeAndMac(rr, MsgType::kResult, 3);
    gcmsc_ua_e_result();
    if (!ok || st != DecodeStatus::kOk || !dec || !e.ok() || !s.ok()) {
      std::printf("stage failed: verify %d decodeFrame %s decode %d validate %d start %d\n", ok,
                  toString(st), dec, e.ok(), s.ok());
      bad = 1;
    }
    if (!remoteSequence(prim)) bad = 1;
  }
  std::printf("gcmsc-uplink-a64: %d runs, start frame %zu bytes, %s\n", kRuns, n,
              bad ? "FAILED" : "ok");
  return bad;
}
