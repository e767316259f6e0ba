// The remote site's work per stage for one start command (does the card's uplink fit a 1 ms
// minor frame?). The parameter set is the quick sequence's first step
// (tasks/paper/compliant_grasp.toml, as tools/umi/examples/quick.toml sends it), the arm at the
// kinematic plant's home posture, libsodium's crypto_auth as on the card.
//
//   BM_Recv                 sendto + recvfrom of the 1969-byte datagram on UDP loopback
//   BM_MacVerify            crypto_auth_verify over its 1937 authenticated bytes
//   BM_DecodeFrame          wire checks + MAC verify + replay window (decodeFrame)
//   BM_DecodeCommand        the 1909-byte PrimitiveCommand payload -> PrimitiveCommand
//   BM_Validate             gcmsc::validate() of the parameter set
//   BM_GcmscStart           Gcmsc::start (validates again, arms the nominal segment)
//   BM_ReplyEncodeMac       CommandReply encode + frame + MAC (one reply datagram)
//   BM_StatusEncodeMac      StatusReport encode + frame + MAC (one status datagram)
//   BM_ResultEncodeMac      ResultReport encode + frame + MAC (one result datagram)
//   BM_RemoteFirstStart     RemoteSite: the start datagram handed in, then ticks until the
//                           primitive runs (everything the remote does for it; the mean of
//                           each call and the longest call in the counters)
//   BM_RemoteTickIdle       one tick of a running remote with nothing due
//   BM_RemoteStopFlushTick  the worst tick: a stop with 15 queued, results to two stations
//
// Run: build/host/bench/gcmsc_uplink_bench (figures in docs/uplink.md, "Remote site timing").
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/messages.hpp"
#include "core/uplink/remote_site.hpp"
#include "core/uplink/wire.hpp"
#include "drivers/uplink/sodium_mac.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace {

// The remote site's session epoch here (the frames are made for it).
constexpr std::uint64_t kEpoch = 0x5e55;

using namespace gcmsc;
using namespace gcmsc::uplink;

Key key(std::uint8_t salt) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 3 + salt);
  return k;
}

// The quick sequence's first command: compliant_grasp with quick.toml's overrides.
PrimitiveCommand quickGrasp() {
  const auto r = taskfile::loadFile("tasks/paper/compliant_grasp.toml");
  if (!r.ok()) {
    std::fprintf(stderr, "uplink_bench: %s (run from the repository root)\n",
                 r.errorText().c_str());
    std::exit(2);
  }
  PrimitiveCommand c;
  c.command_id = 1;
  c.accept_mask = resultBit(GcmscResult::kEndConditionsMet) | resultBit(GcmscResult::kEndTime);
  c.params = r.task->params;
  c.params.trajectory.timeVelVal = 0.5;
  c.params.monitor.endTime = 0.4;
  return c;
}

struct Fixture {
  SodiumMac mac1{key(1)}, mac2{key(2)};
  PrimitiveCommand cmd = quickGrasp();
  std::vector<std::uint8_t> payload = std::vector<std::uint8_t>(kPrimitiveCommandSize);
  Fixture() {
    if (!sodiumInit()) std::exit(2);
    const std::size_t n = encode(cmd, payload.data(), payload.size());
    if (n != kPrimitiveCommandSize) std::exit(3);
  }
  // A station-1 frame of type t with packet number pkt and stream seq.
  std::vector<std::uint8_t> frame(MsgType t, std::uint64_t pkt, std::uint32_t seq,
                                  const std::uint8_t* p, std::size_t n) const {
    Header h;
    h.type = t;
    h.src = kStation1;
    h.dst = kRemote;
    h.payload_len = static_cast<std::uint16_t>(n);
    h.packet = pkt;
    h.epoch = kEpoch;
    h.seq = seq;
    std::vector<std::uint8_t> f(kMaxFrame);
    f.resize(encodeFrame(h, p, mac1, f.data(), f.size()));
    return f;
  }
  std::vector<std::uint8_t> startFrame(std::uint64_t pkt, std::uint32_t seq) const {
    return frame(MsgType::kStart, pkt, seq, payload.data(), payload.size());
  }
};

Fixture& fx() {
  static Fixture f;
  return f;
}

struct NullPort final : DatagramPort {
  std::size_t frames = 0;
  void send(std::uint8_t, const std::uint8_t*, std::size_t) override { ++frames; }
};

void BM_Recv(benchmark::State& state) {
  const auto f = fx().startFrame(1, 1);
  const int rx = socket(AF_INET, SOCK_DGRAM, 0), tx = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t al = sizeof a;
  if (bind(rx, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(rx, reinterpret_cast<sockaddr*>(&a), &al) != 0) {
    state.SkipWithError("socket");
    return;
  }
  std::uint8_t buf[kMaxFrame + 64];
  for (auto _ : state) {
    (void)sendto(tx, f.data(), f.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    benchmark::DoNotOptimize(recv(rx, buf, sizeof buf, 0));
  }
  close(rx);
  close(tx);
}
BENCHMARK(BM_Recv);

void BM_MacVerify(benchmark::State& state) {
  const auto f = fx().startFrame(1, 1);
  const std::size_t n = f.size() - kMacSize;
  for (auto _ : state) benchmark::DoNotOptimize(fx().mac1.verify(f.data(), n, f.data() + n));
}
BENCHMARK(BM_MacVerify);

void BM_DecodeFrame(benchmark::State& state) {
  const auto f = fx().startFrame(1, 1);
  Message m;
  for (auto _ : state) {
    ReplayWindow w;
    benchmark::DoNotOptimize(
        decodeFrame(f.data(), f.size(), kRemote, kStation1, fx().mac1, kEpoch, w, m));
  }
}
BENCHMARK(BM_DecodeFrame);

void BM_DecodeCommand(benchmark::State& state) {
  const auto f = fx().startFrame(1, 1);
  Message m;
  ReplayWindow w;
  if (decodeFrame(f.data(), f.size(), kRemote, kStation1, fx().mac1, kEpoch, w, m) !=
      DecodeStatus::kOk) {
    state.SkipWithError("frame");
    return;
  }
  PrimitiveCommand c;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decode(m, c));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DecodeCommand);

void BM_Validate(benchmark::State& state) {
  const GcmscParams p = fx().cmd.params;
  for (auto _ : state) benchmark::DoNotOptimize(validate(p));
}
BENCHMARK(BM_Validate);

void BM_GcmscStart(benchmark::State& state) {
  Gcmsc prim(puma560::model());
  const GcmscParams p = fx().cmd.params;
  const JointVec<6> q = puma560::homeQ();
  for (auto _ : state) {
    benchmark::DoNotOptimize(prim.start(p, q));
    prim.abort(GcmscResult::kAborted);
  }
}
BENCHMARK(BM_GcmscStart);

template <typename Msg>
void encodeAndMac(benchmark::State& state, const Msg& msg, MsgType t) {
  std::uint8_t p[kMaxPayload];
  std::uint8_t f[kMaxFrame];
  Header h;
  h.type = t;
  h.src = kRemote;
  h.dst = kStation1;
  h.epoch = kEpoch;
  h.seq = t == MsgType::kStatus ? 0 : 1;
  for (auto _ : state) {
    const std::size_t n = encode(msg, p, sizeof p);
    h.payload_len = static_cast<std::uint16_t>(n);
    ++h.packet;
    benchmark::DoNotOptimize(encodeFrame(h, p, fx().mac1, f, sizeof f));
  }
}

void BM_ReplyEncodeMac(benchmark::State& state) {
  CommandReply r;
  r.command_id = 1;
  encodeAndMac(state, r, MsgType::kCommandReply);
}
BENCHMARK(BM_ReplyEncodeMac);

void BM_StatusEncodeMac(benchmark::State& state) {
  StatusReport s;
  s.command_id = 1;
  encodeAndMac(state, s, MsgType::kStatus);
}
BENCHMARK(BM_StatusEncodeMac);

void BM_ResultEncodeMac(benchmark::State& state) {
  ResultReport r;
  r.command_id = 1;
  encodeAndMac(state, r, MsgType::kResult);
}
BENCHMARK(BM_ResultEncodeMac);

// A remote site whose station 1 holds authority (granted at t = 0), the arm idle at home.
struct Remote {
  Gcmsc prim{puma560::model()};
  GcmscHost host{prim};
  NullPort port;
  std::unique_ptr<RemoteSite> rs;
  double now = 0.0;
  Remote() {
    host.setMeasuredJoints(puma560::homeQ());
    rs = std::make_unique<RemoteSite>(fx().mac1, fx().mac2, RemoteConfig{}, kEpoch);
    const std::uint8_t grant[kSimpleCommandSize] = {9, 0, 0, 0, 0};
    const auto f = fx().frame(MsgType::kAuthorityRequest, 1, 1, grant, sizeof grant);
    std::uint8_t src = 0;
    (void)rs->onDatagram(f.data(), f.size(), now, src);
    for (int i = 0; i < 4; ++i) rs->tick(now += 0.001, host, port);
  }
};

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Everything the remote site does for the first start command, call by call: onDatagram (the
// link layer), then the ticks until the primitive runs (tick 1: the command waits, the verify
// was this frame's heavy job; tick 2: decoded, validated, queued, its reply framed; tick 3:
// Gcmsc::start and the status reports). Counters: the mean of each call [us] and the longest
// call seen [us].
void BM_RemoteFirstStart(benchmark::State& state) {
  const auto f = fx().startFrame(2, 2);
  constexpr int kCalls = 5;  // onDatagram + up to 4 ticks
  double sum[kCalls] = {}, max_call = 0.0, runs = 0.0;
  int calls = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto r = std::make_unique<Remote>();
    state.ResumeTiming();
    std::uint8_t src = 0;
    double t[kCalls] = {};
    auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r->rs->onDatagram(f.data(), f.size(), r->now, src));
    auto t1 = std::chrono::steady_clock::now();
    t[0] = seconds(t0, t1);
    int n = 1;
    for (; n < kCalls && r->rs->state() != RemoteState::kRunning; ++n) {
      r->now += 0.001;
      t0 = std::chrono::steady_clock::now();
      r->rs->tick(r->now, r->host, r->port);
      t1 = std::chrono::steady_clock::now();
      t[n] = seconds(t0, t1);
    }
    if (r->rs->state() != RemoteState::kRunning) state.SkipWithError("the primitive did not start");
    for (int i = 0; i < n; ++i) {
      sum[i] += t[i];
      max_call = std::max(max_call, t[i]);
    }
    calls = n;
    runs += 1;
    state.PauseTiming();
    r.reset();
    state.ResumeTiming();
  }
  state.counters["calls"] = calls;
  state.counters["rx_us"] = runs > 0 ? sum[0] / runs * 1e6 : 0;
  for (int i = 1; i < calls; ++i)
    state.counters["tick" + std::to_string(i) + "_us"] = sum[i] / runs * 1e6;
  state.counters["max_call_us"] = max_call * 1e6;
}
BENCHMARK(BM_RemoteFirstStart)->Iterations(300);

void BM_RemoteTickIdle(benchmark::State& state) {
  Remote r;
  const auto f = fx().startFrame(2, 2);
  std::uint8_t src = 0;
  (void)r.rs->onDatagram(f.data(), f.size(), r.now, src);
  for (int i = 0; i < 8; ++i) r.rs->tick(r.now += 0.001, r.host, r.port);
  // Status reports every 0.2 s while running; ticks in between have nothing due.
  for (auto _ : state) {
    r.rs->tick(r.now, r.host, r.port);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RemoteTickIdle);

// The worst tick the bounds allow: a stop (the one command of the tick) while 15 primitives are
// queued and two stations listen: the abort, 16 results encoded for both outboxes, and the
// budget's 2 frames per station built and MAC'd.
void BM_RemoteStopFlushTick(benchmark::State& state) {
  const std::uint8_t status_req[kSimpleCommandSize] = {8, 0, 0, 0, 0};
  const std::uint8_t stop[kSimpleCommandSize] = {7, 0, 0, 0, 0};
  for (auto _ : state) {
    state.PauseTiming();
    auto r = std::make_unique<Remote>();
    std::uint8_t src = 0;
    // Station 2 is heard (it monitors), so every result goes to both stations.
    Header h;
    h.type = MsgType::kStatusRequest;
    h.src = kStation2;
    h.dst = kRemote;
    h.payload_len = kSimpleCommandSize;
    h.packet = 1;
    h.epoch = kEpoch;
    h.seq = 1;
    std::vector<std::uint8_t> f2(kMaxFrame);
    f2.resize(encodeFrame(h, status_req, fx().mac2, f2.data(), f2.size()));
    (void)r->rs->onDatagram(f2.data(), f2.size(), r->now, src);
    std::uint64_t pkt = 2;
    std::uint32_t seq = 2;
    for (int k = 0; k < 16; ++k) {
      auto f = fx().frame(k ? MsgType::kQueue : MsgType::kStart, pkt++, seq++, fx().payload.data(),
                          fx().payload.size());
      (void)r->rs->onDatagram(f.data(), f.size(), r->now, src);
    }
    for (int i = 0; i < 200; ++i) r->rs->tick(r->now += 0.001, r->host, r->port);
    if (r->rs->queueDepth() != 15 || r->rs->state() != RemoteState::kRunning) {
      state.SkipWithError("set-up");
      break;
    }
    const auto fs = fx().frame(MsgType::kStop, pkt++, seq++, stop, sizeof stop);
    (void)r->rs->onDatagram(fs.data(), fs.size(), r->now, src);
    r->now += 0.001;
    state.ResumeTiming();
    r->rs->tick(r->now, r->host, r->port);
    state.PauseTiming();
    if (r->rs->state() != RemoteState::kHolding) state.SkipWithError("no flush");
    r.reset();
    state.ResumeTiming();
  }
}
BENCHMARK(BM_RemoteStopFlushTick)->Iterations(200);

}  // namespace

BENCHMARK_MAIN();
