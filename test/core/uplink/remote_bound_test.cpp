// The remote site's work per call is bounded (core/uplink/remote_site.hpp, docs/uplink.md
// "Remote site timing"), so that the card's command task fits its slot of a 1 ms frame. Counted
// with instruments outside the remote (a counting MAC, a counting primitive host, a counting
// port), never with a clock: every onDatagram() verifies at most one MAC, handles no command and
// sends nothing; every tick() handles at most one command, does at most one parameter-set job
// (decode + validate of a start/queue, or one start()), and builds at most
// kFramesPerStationPerTick frames per station. The load is the worst the protocol allows: 16
// parameter-set commands released at once (the first one arrives last), a flush of 15 queued
// commands to two stations, and a full window of results due for retransmission at once.
#include <gtest/gtest.h>

#include <vector>

#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::FakeHost;
using testing::fixedKey;
using testing::taggedCommand;

class CountingMac final : public MacPort {
 public:
  explicit CountingMac(const Key& k) : mac_(k) {}
  void compute(const std::uint8_t* d, std::size_t n, std::uint8_t m[kMacSize]) const override {
    ++computes;
    mac_.compute(d, n, m);
  }
  bool verify(const std::uint8_t* d, std::size_t n, const std::uint8_t m[kMacSize]) const override {
    ++verifies;
    return mac_.verify(d, n, m);
  }
  mutable std::size_t computes = 0, verifies = 0;

 private:
  SodiumMac mac_;
};

class CountingHost final : public PrimitiveHost {
 public:
  ValidationError start(const GcmscParams& p) override {
    ++starts;
    return fake.start(p);
  }
  void abort(GcmscResult cause) override { fake.abort(cause); }
  const GcmscStatus& status() const override { return fake.status(); }
  FakeHost fake;
  std::size_t starts = 0;
};

struct Queue final : DatagramPort {
  std::vector<std::vector<std::uint8_t>> frames[kMaxStations + 1];  // by destination
  void send(std::uint8_t dst, const std::uint8_t* d, std::size_t n) override {
    ASSERT_LE(dst, kMaxStations);
    frames[dst].emplace_back(d, d + n);
  }
  std::size_t total() const {
    std::size_t n = 0;
    for (const auto& f : frames) n += f.size();
    return n;
  }
};

struct Log {
  std::vector<CommandReply> replies;
  std::vector<ResultReport> results;
};

class RemoteBoundTest : public ::testing::Test {
 protected:
  CountingMac rk1{fixedKey(1)}, rk2{fixedKey(2)};  // the remote's ends
  SodiumMac sk1{fixedKey(1)}, sk2{fixedKey(2)};    // the stations' ends
  std::unique_ptr<RemoteSite> remote =
      std::make_unique<RemoteSite>(rk1, rk2, RemoteConfig{}, 0x5e55);
  std::unique_ptr<Station> st[2] = {std::make_unique<Station>(kStation1, sk1, LinkConfig{}),
                                    std::make_unique<Station>(kStation2, sk2, LinkConfig{})};
  CountingHost host;
  Queue up[2];  // station i -> remote
  Queue down;   // remote -> stations
  Log log[2];
  bool drop_down[2] = {false, false};
  double now = 0;
  static constexpr double kFrame = 0.001;  // the card's minor frame
  std::size_t max_cmds_per_tick = 0, max_frames_per_tick = 0, max_verifies_per_rx = 0;
  std::size_t param_and_start_ticks = 0, after_heavy_rx_ticks = 0;
  bool heavy_rx = false;  // a datagram of more than 512 bytes handed in since the last tick

  std::size_t computes() const { return rk1.computes + rk2.computes; }
  std::size_t verifies() const { return rk1.verifies + rk2.verifies; }

  // Hands one datagram to the remote and checks the link-layer-only bound.
  DecodeStatus rx(const std::vector<std::uint8_t>& f) {
    const std::size_t v0 = verifies(), c0 = computes(), cmd0 = remote->counters().commands,
                      s0 = host.starts, d0 = down.total();
    std::uint8_t src = 0;
    const DecodeStatus s = remote->onDatagram(f.data(), f.size(), now, src);
    if (f.size() > 512) heavy_rx = true;
    max_verifies_per_rx = std::max(max_verifies_per_rx, verifies() - v0);
    EXPECT_EQ(computes(), c0) << "onDatagram builds no frame";
    EXPECT_EQ(down.total(), d0) << "onDatagram sends nothing";
    EXPECT_EQ(remote->counters().commands, cmd0) << "onDatagram handles no command";
    EXPECT_EQ(host.starts, s0);
    return s;
  }

  // One 1 ms frame: the primitive's step, the remote's tick (bounds checked), the stations.
  void frame() {
    now += kFrame;
    host.fake.step(kFrame);
    const std::size_t v0 = verifies(), c0 = computes(), cmd0 = remote->counters().commands,
                      s0 = host.starts;
    std::size_t d0[kMaxStations + 1];
    for (int i = 0; i <= kMaxStations; ++i) d0[i] = down.frames[i].size();
    remote->tick(now, host, down);
    const std::size_t cmds = remote->counters().commands - cmd0;
    max_cmds_per_tick = std::max(max_cmds_per_tick, cmds);
    EXPECT_EQ(verifies(), v0) << "tick verifies no MAC";
    std::size_t sent = 0;
    for (int i = 1; i <= kMaxStations; ++i) {
      const std::size_t n = down.frames[i].size() - d0[i];
      max_frames_per_tick = std::max(max_frames_per_tick, n);
      sent += n;
    }
    EXPECT_EQ(computes() - c0, sent) << "one MAC per frame sent";
    EXPECT_LE(host.starts - s0, 1u);
    // Commands 3..18 in stream order are the parameter sets (after the authority and status
    // requests): a tick that decoded one must not also start a primitive.
    const std::uint32_t n = remote->counters().commands;
    const bool param_decoded = cmds > 0 && n >= 3 && cmd0 + 1 <= 18;
    if (param_decoded && host.starts > s0) ++param_and_start_ticks;
    // A tick after a start/queue datagram's MAC verify decodes no parameter set, starts nothing.
    if (heavy_rx && (param_decoded || host.starts > s0)) ++after_heavy_rx_ticks;
    heavy_rx = false;
    deliverDown();
    for (int i = 0; i < 2; ++i) st[i]->poll(now, up[i]);
  }

  void deliverDown() {
    for (int i = 0; i < 2; ++i) {
      const auto& fr = down.frames[i + 1];
      for (; delivered_[i] < fr.size(); ++delivered_[i]) {
        if (drop_down[i]) continue;
        const auto& f = fr[delivered_[i]];
        Message m;
        bool got = false;
        (void)st[i]->onDatagram(f.data(), f.size(), now, m, got);
        while (st[i]->popDelivered(m)) {
          if (m.header.type == MsgType::kCommandReply) {
            CommandReply r;
            ASSERT_TRUE(decode(m, r));
            log[i].replies.push_back(r);
          } else if (m.header.type == MsgType::kResult) {
            ResultReport r;
            ASSERT_TRUE(decode(m, r));
            log[i].results.push_back(r);
          }
        }
      }
    }
  }
  std::size_t delivered_[2] = {0, 0};

  void deliverUp(int i) {
    for (const auto& f : up[i].frames[0]) (void)rx(f);
    up[i].frames[0].clear();
  }
  void run(double t) {
    for (const double end = now + t; now < end;) {
      deliverUp(0);
      deliverUp(1);
      frame();
    }
  }
};

TEST_F(RemoteBoundTest, WorstBurstsStayWithinThePerCallBounds) {
  // Station 1 takes authority, station 2 monitors.
  ASSERT_EQ(st[0]->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{1, 0}, now, up[0]),
            SendStatus::kOk);
  ASSERT_EQ(st[1]->sendSimple(MsgType::kStatusRequest, SimpleCommand{2, 0}, now, up[1]),
            SendStatus::kOk);
  run(0.05);
  ASSERT_EQ(remote->authority(), kStation1);
  // 16 parameter-set commands (a long first primitive, 15 queued), delivered first-one-last:
  // all 16 become deliverable in one onDatagram().
  for (int k = 0; k < 16; ++k) {
    PrimitiveCommand c = taggedCommand(100 + static_cast<std::uint32_t>(k), k);
    if (k == 0) c.params.trajectory.timeVelVal = 30;
    ASSERT_EQ(st[0]->sendPrimitive(k ? MsgType::kQueue : MsgType::kStart, c, now, up[0]),
              SendStatus::kOk);
  }
  auto& burst = up[0].frames[0];
  ASSERT_EQ(burst.size(), 16u);
  for (std::size_t k = burst.size(); k-- > 0;) EXPECT_EQ(rx(burst[k]), DecodeStatus::kOk);
  burst.clear();
  EXPECT_EQ(remote->pendingCommands(), 16u);
  run(0.1);
  EXPECT_EQ(remote->pendingCommands(), 0u);
  EXPECT_EQ(host.fake.started.size(), 1u);
  EXPECT_EQ(remote->queueDepth(), 15u);
  // The ground stops: 1 executed + 15 flushed results to both stations, at once.
  ASSERT_EQ(st[0]->sendSimple(MsgType::kStop, SimpleCommand{200, 0}, now, up[0]), SendStatus::kOk);
  // Station 1 hears nothing for 11 s: every rto its whole window of results falls due at once.
  drop_down[0] = true;
  run(11.0);
  drop_down[0] = false;
  run(5.0);

  // Everything arrived, exactly once, in order, to both stations.
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(log[i].results.size(), 16u);
    EXPECT_EQ(log[i].results[0].result, GcmscResult::kOperatorStop);
    for (std::size_t k = 0; k < 16; ++k) {
      EXPECT_EQ(log[i].results[k].command_id, 100u + k);
      if (k > 0) {
        EXPECT_EQ(log[i].results[k].kind, ResultKind::kFlushed);
      }
    }
  }
  ASSERT_EQ(log[0].replies.size(), 18u);  // authority, 16 commands, stop
  for (std::size_t k = 0; k < 16; ++k) EXPECT_EQ(log[0].replies[1 + k].code, ReplyCode::kAccepted);
  ASSERT_EQ(host.fake.started.size(), 1u);
  EXPECT_DOUBLE_EQ(host.fake.started[0], 30.0) << "the first command ran, nothing else";
  EXPECT_EQ(remote->counters().outbox_overflow, 0u);
  EXPECT_GT(remote->link(kStation1).counters().retransmissions, 8u) << "the window fell due";

  // The bounds.
  EXPECT_EQ(max_verifies_per_rx, 1u);
  EXPECT_EQ(max_cmds_per_tick, 1u);    // RemoteSite::kCommandsPerTick
  EXPECT_EQ(max_frames_per_tick, 1u);  // RemoteSite::kFramesPerStationPerTick
  EXPECT_EQ(param_and_start_ticks, 0u) << "a decode and a start() never share a tick";
  EXPECT_EQ(after_heavy_rx_ticks, 0u) << "nor a long datagram's verify and either of them";
}

// One start command on the card: its MAC verify (onDatagram) and the three ticks after it each
// do one heavy job: nothing, then decode + validate + reply, then start() + status.
TEST_F(RemoteBoundTest, AStartCommandIsVerifiedDecodedAndStartedInSeparateTicks) {
  ASSERT_EQ(st[0]->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{1, 0}, now, up[0]),
            SendStatus::kOk);
  run(0.01);
  ASSERT_EQ(remote->authority(), kStation1);
  ASSERT_EQ(st[0]->sendPrimitive(MsgType::kStart, taggedCommand(5, 0), now, up[0]),
            SendStatus::kOk);
  ASSERT_EQ(up[0].frames[0].size(), 1u);
  const std::size_t v0 = verifies();
  EXPECT_EQ(rx(up[0].frames[0][0]), DecodeStatus::kOk);
  up[0].frames[0].clear();
  EXPECT_EQ(verifies() - v0, 1u);
  const std::uint32_t c0 = remote->counters().commands;
  const std::size_t replies0 = log[0].replies.size();
  frame();  // the verify's frame: the command waits
  EXPECT_EQ(remote->counters().commands, c0);
  EXPECT_EQ(remote->pendingCommands(), 1u);
  frame();  // decode + validate + reply
  EXPECT_EQ(remote->counters().commands, c0 + 1);
  EXPECT_EQ(log[0].replies.size(), replies0 + 1);
  EXPECT_EQ(log[0].replies.back().code, ReplyCode::kAccepted);
  EXPECT_EQ(host.starts, 0u);
  EXPECT_EQ(remote->queueDepth(), 1u);
  frame();  // start()
  EXPECT_EQ(host.starts, 1u);
  EXPECT_EQ(remote->state(), RemoteState::kRunning);
  EXPECT_EQ(remote->currentCommand(), 5u);
}

}  // namespace
}  // namespace gcmsc::uplink
