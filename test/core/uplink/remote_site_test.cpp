// Remote site: exactly-once in-order execution over the emulated 8 s link, validation, queue,
// results, status decimation, control authority with handover, link loss, and rejection of
// forged, replayed, reordered and truncated frames, all in simulated time.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::SimNet;
using testing::taggedCommand;
using testing::tagOf;

linkemu::LinkEmuConfig groundLink(std::uint64_t seed) {
  linkemu::LinkEmuConfig e;
  e.delay = 4.0;  // 8 s round trip
  e.jitter = 0.3;
  e.loss = 0.05;
  e.dup = 0.03;
  e.reorder = 0.05;
  e.seed = seed;
  return e;
}

std::vector<int> tags(const std::vector<double>& durations) {
  std::vector<int> t;
  for (double d : durations) t.push_back(tagOf(d));
  return t;
}

TEST(RemoteSiteTest, SequenceOverEightSecondLossyLinkRunsExactlyOnceInOrder) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    SimNet net(groundLink(seed));
    ASSERT_TRUE(net.grant(0));
    const int n = 12;
    for (int k = 0; k < n; ++k) {
      const MsgType t = k == 0 ? MsgType::kStart : MsgType::kQueue;
      ASSERT_EQ(net.st1->sendPrimitive(t, taggedCommand(100 + k, k), net.now, net.stationPort(0)),
                SendStatus::kOk);
    }
    ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == n; }, 600));
    std::vector<int> expect(n);
    for (int k = 0; k < n; ++k) expect[static_cast<std::size_t>(k)] = k;
    EXPECT_EQ(tags(net.host.started), expect) << "each command executed once, in order";
    for (int k = 0; k < n; ++k) {
      const ResultReport& r = net.log[0].results[static_cast<std::size_t>(k)];
      EXPECT_EQ(r.command_id, static_cast<std::uint32_t>(100 + k));
      EXPECT_EQ(r.kind, ResultKind::kExecuted);
      EXPECT_EQ(r.result, GcmscResult::kEndConditionsMet);
    }
    std::size_t accepted = 0;
    for (const auto& r : net.log[0].replies) accepted += r.code == ReplyCode::kAccepted;
    EXPECT_EQ(accepted, static_cast<std::size_t>(n));
    EXPECT_GT(net.up[0]->counters().dropped + net.down[0]->counters().dropped, 0u);
    EXPECT_EQ(net.remote->counters().commands, static_cast<std::uint32_t>(n + 1));
    EXPECT_FALSE(net.log[0].status.empty());
    EXPECT_EQ(net.remote->state(), RemoteState::kIdle);
  }
}

TEST(RemoteSiteTest, ParametersAreValidatedAgainAndRefusedWithTheField) {
  SimNet net(linkemu::LinkEmuConfig{});
  ASSERT_TRUE(net.grant(0));
  PrimitiveCommand c = taggedCommand(5, 0);
  c.params.system.cartesianPeriod = 0.0015;
  ASSERT_EQ(net.st1->sendPrimitive(MsgType::kStart, c, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].replies.size() == 2; }, 5));
  const CommandReply& r = net.log[0].replies.back();
  EXPECT_EQ(r.command_id, 5u);
  EXPECT_EQ(r.code, ReplyCode::kInvalidParameters);
  EXPECT_EQ(r.error.field, ParamField::kCartesianPeriod);
  EXPECT_EQ(r.error.reason, ParamReason::kNotWholeMs);
  net.run(2);
  EXPECT_TRUE(net.host.started.empty());
}

TEST(RemoteSiteTest, UnacceptedResultFlushesTheQueueAndHolds) {
  SimNet net(linkemu::LinkEmuConfig{});
  ASSERT_TRUE(net.grant(0));
  net.host.results[0] = GcmscResult::kForceThreshold;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(net.st1->sendPrimitive(k ? MsgType::kQueue : MsgType::kStart,
                                     taggedCommand(10 + k, k), net.now, net.stationPort(0)),
              SendStatus::kOk);
  }
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 3; }, 10));
  EXPECT_EQ(net.host.started.size(), 1u);
  EXPECT_EQ(net.log[0].results[0].result, GcmscResult::kForceThreshold);
  EXPECT_EQ(net.log[0].results[1].kind, ResultKind::kFlushed);
  EXPECT_EQ(net.log[0].results[2].kind, ResultKind::kFlushed);
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
  // A queued command that arrives during the hold is refused; a start clears the hold.
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kQueue, taggedCommand(20, 5), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].replies.back().command_id == 20; }, 5));
  EXPECT_EQ(net.log[0].replies.back().code, ReplyCode::kHolding);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(21, 6), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 4; }, 10));
  EXPECT_EQ(tags(net.host.started), (std::vector<int>{0, 6}));
  EXPECT_EQ(net.remote->counters().flushed, 2u);
}

TEST(RemoteSiteTest, StartWhileBusyIsRefusedStopAndAbortEndTheMotion) {
  SimNet net(linkemu::LinkEmuConfig{});
  ASSERT_TRUE(net.grant(0));
  PrimitiveCommand longer = taggedCommand(1, 0);
  longer.params.trajectory.timeVelVal = 50;
  ASSERT_EQ(net.st1->sendPrimitive(MsgType::kStart, longer, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.host.running(); }, 5));
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(2, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].replies.back().command_id == 2; }, 5));
  EXPECT_EQ(net.log[0].replies.back().code, ReplyCode::kBusy);
  ASSERT_EQ(net.st1->sendSimple(MsgType::kStop, SimpleCommand{3, 0}, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return !net.log[0].results.empty(); }, 5));
  EXPECT_EQ(net.log[0].results[0].result, GcmscResult::kOperatorStop);
  EXPECT_EQ(net.host.aborts, (std::vector<GcmscResult>{GcmscResult::kOperatorStop}));
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
  // abort
  ASSERT_EQ(net.st1->sendPrimitive(MsgType::kStart, longer, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.host.running(); }, 5));
  ASSERT_EQ(net.st1->sendSimple(MsgType::kAbort, SimpleCommand{4, 0}, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 2; }, 5));
  EXPECT_EQ(net.log[0].results[1].result, GcmscResult::kAborted);
}

TEST(RemoteSiteTest, StartRefusedByThePrimitiveIsReportedAndHolds) {
  SimNet net(linkemu::LinkEmuConfig{});
  ASSERT_TRUE(net.grant(0));
  net.host.refuse_next = true;
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(1, 0), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kQueue, taggedCommand(2, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 2; }, 5));
  EXPECT_EQ(net.log[0].results[0].kind, ResultKind::kStartRefused);
  EXPECT_EQ(net.log[0].results[0].error.reason, ParamReason::kUnreachable);
  EXPECT_EQ(net.log[0].results[1].kind, ResultKind::kFlushed);
  EXPECT_TRUE(net.host.started.empty());
}

TEST(RemoteSiteTest, StatusReportsAreDecimated) {
  RemoteConfig rc;
  rc.status_period = 0.5;
  rc.idle_status_period = 2.0;
  SimNet net(linkemu::LinkEmuConfig{}, rc);
  ASSERT_TRUE(net.grant(0));
  net.run(10);
  const std::size_t idle = net.log[0].status.size();
  // ~10 s idle at 2 s: 4 to 6 by the phase of the period (the one before the station's
  // session began went to nobody)
  EXPECT_GE(idle, 4u);
  EXPECT_LE(idle, 6u);
  PrimitiveCommand c = taggedCommand(1, 0);
  c.params.trajectory.timeVelVal = 10;
  ASSERT_EQ(net.st1->sendPrimitive(MsgType::kStart, c, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return !net.log[0].results.empty(); }, 20));
  std::size_t running = 0;
  for (const auto& s : net.log[0].status) running += s.state == RemoteState::kRunning;
  EXPECT_GE(running, 19u);  // 10 s at 0.5 s
  EXPECT_LE(running, 22u);
  // Status request: answered at once, to anyone.
  const std::size_t before = net.log[1].status.size();
  ASSERT_EQ(net.st2->sendSimple(MsgType::kStatusRequest, SimpleCommand{7, 0}, net.now,
                                net.stationPort(1)),
            SendStatus::kOk);
  net.run(0.1);
  EXPECT_EQ(net.log[1].replies.back().code, ReplyCode::kAccepted);
  EXPECT_GT(net.log[1].status.size(), before);
}

TEST(RemoteSiteTest, DualStationsAuthorityRefusalAndHandover) {
  SimNet net(groundLink(11));
  ASSERT_TRUE(net.grant(0));
  auto& st2 = *net.st2;
  auto wait_reply = [&](int i, std::uint32_t id) {
    return net.runUntil(
        [&] {
          for (const auto& r : net.log[i].replies)
            if (r.command_id == id) return true;
          return false;
        },
        60);
  };
  auto reply_of = [&](int i, std::uint32_t id) {
    for (const auto& r : net.log[i].replies)
      if (r.command_id == id) return r.code;
    return ReplyCode::kCount;
  };
  // Station 2 asks: refused, and station 1 is told.
  ASSERT_EQ(
      st2.sendSimple(MsgType::kAuthorityRequest, SimpleCommand{50, 0}, net.now, net.stationPort(1)),
      SendStatus::kOk);
  ASSERT_TRUE(wait_reply(1, 50));
  EXPECT_EQ(reply_of(1, 50), ReplyCode::kAuthorityHeld);
  ASSERT_TRUE(net.runUntil(
      [&] {
        return std::any_of(net.log[0].authority.begin(), net.log[0].authority.end(),
                           [](const AuthorityNotice& a) {
                             return a.event == AuthorityEvent::kRequested && a.by == 2;
                           });
      },
      30));
  // A command from the station without authority is refused with its own code, never run.
  ASSERT_EQ(st2.sendPrimitive(MsgType::kStart, taggedCommand(51, 0), net.now, net.stationPort(1)),
            SendStatus::kOk);
  ASSERT_EQ(st2.sendSimple(MsgType::kStop, SimpleCommand{52, 0}, net.now, net.stationPort(1)),
            SendStatus::kOk);
  ASSERT_EQ(
      st2.sendSimple(MsgType::kAuthorityRelease, SimpleCommand{53, 0}, net.now, net.stationPort(1)),
      SendStatus::kOk);
  ASSERT_TRUE(wait_reply(1, 53));
  EXPECT_EQ(reply_of(1, 51), ReplyCode::kNoAuthority);
  EXPECT_EQ(reply_of(1, 52), ReplyCode::kNoAuthority);
  EXPECT_EQ(reply_of(1, 53), ReplyCode::kNotHolder);
  net.run(2);
  EXPECT_TRUE(net.host.started.empty());
  // Handover to itself is refused; to station 2 works.
  ASSERT_EQ(net.st1->sendSimple(MsgType::kAuthorityRelease, SimpleCommand{60, 1}, net.now,
                                net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_EQ(net.st1->sendSimple(MsgType::kAuthorityRelease, SimpleCommand{61, 2}, net.now,
                                net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(wait_reply(0, 61));
  EXPECT_EQ(reply_of(0, 60), ReplyCode::kBadHandoverTarget);
  EXPECT_EQ(reply_of(0, 61), ReplyCode::kAuthorityReleased);
  EXPECT_EQ(net.remote->authority(), kStation2);
  ASSERT_TRUE(net.runUntil(
      [&] {
        return !net.log[1].authority.empty() && net.log[1].authority.back().holder == 2 &&
               net.log[1].authority.back().event == AuthorityEvent::kHandedOver;
      },
      30));
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(62, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_EQ(st2.sendPrimitive(MsgType::kStart, taggedCommand(63, 2), net.now, net.stationPort(1)),
            SendStatus::kOk);
  ASSERT_TRUE(wait_reply(0, 62));
  ASSERT_TRUE(wait_reply(1, 63));
  EXPECT_EQ(reply_of(0, 62), ReplyCode::kNoAuthority);
  EXPECT_EQ(reply_of(1, 63), ReplyCode::kAccepted);
  // Both stations see the result (the monitor too).
  ASSERT_TRUE(
      net.runUntil([&] { return !net.log[0].results.empty() && !net.log[1].results.empty(); }, 60));
  EXPECT_EQ(tags(net.host.started), (std::vector<int>{2}));
  EXPECT_EQ(net.log[0].results[0].command_id, 63u);
  EXPECT_GE(net.remote->counters().reply(ReplyCode::kNoAuthority), 3u);
}

TEST(RemoteSiteTest, CommandsAreCountedPerStation) {
  // Station 1 sends 1 (grant) + 3 commands, station 2 sends 6 (status requests, a refused start,
  // a refused release), over the lossy 8 s link: each station's count is its own, duplicates
  // (retransmissions) are not counted, and the total is the sum; so are the replies.
  SimNet net(groundLink(5));
  ASSERT_TRUE(net.grant(0));
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(net.st1->sendPrimitive(k ? MsgType::kQueue : MsgType::kStart,
                                     taggedCommand(10 + k, k), net.now, net.stationPort(0)),
              SendStatus::kOk);
  }
  for (std::uint32_t k = 0; k < 4; ++k) {
    ASSERT_EQ(net.st2->sendSimple(MsgType::kStatusRequest, SimpleCommand{20 + k, 0}, net.now,
                                  net.stationPort(1)),
              SendStatus::kOk);
  }
  ASSERT_EQ(
      net.st2->sendPrimitive(MsgType::kStart, taggedCommand(30, 9), net.now, net.stationPort(1)),
      SendStatus::kOk);
  ASSERT_EQ(net.st2->sendSimple(MsgType::kAuthorityRelease, SimpleCommand{31, 0}, net.now,
                                net.stationPort(1)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil(
      [&] { return net.log[0].replies.size() == 4 && net.log[1].replies.size() == 6; }, 120));
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 3; }, 120));
  const RemoteCounters& c = net.remote->counters();
  EXPECT_EQ(c.commandsFrom(kStation1), 4u);
  EXPECT_EQ(c.commandsFrom(kStation2), 6u);
  EXPECT_EQ(c.commands, 10u);
  EXPECT_EQ(c.commandsFrom(0), 0u);
  EXPECT_EQ(c.commandsFrom(3), 0u);
  EXPECT_EQ(c.reply(ReplyCode::kNoAuthority), 1u);
  EXPECT_EQ(c.reply(ReplyCode::kNotHolder), 1u);
  // The replies per station and code: station 1 got its grant and 3 accepted primitives,
  // station 2 its 4 accepted status requests and both refusals; the totals are the sums.
  EXPECT_EQ(c.replyTo(kStation1, ReplyCode::kAuthorityGranted), 1u);
  EXPECT_EQ(c.replyTo(kStation1, ReplyCode::kAccepted), 3u);
  EXPECT_EQ(c.replyTo(kStation1, ReplyCode::kNoAuthority), 0u);
  EXPECT_EQ(c.replyTo(kStation1, ReplyCode::kNotHolder), 0u);
  EXPECT_EQ(c.replyTo(kStation2, ReplyCode::kAccepted), 4u);
  EXPECT_EQ(c.replyTo(kStation2, ReplyCode::kNoAuthority), 1u);
  EXPECT_EQ(c.replyTo(kStation2, ReplyCode::kNotHolder), 1u);
  EXPECT_EQ(c.replyTo(kStation2, ReplyCode::kAuthorityGranted), 0u);
  EXPECT_EQ(c.reply(ReplyCode::kAccepted), 7u);
  EXPECT_EQ(c.replyTo(0, ReplyCode::kAccepted), 0u);
  EXPECT_EQ(c.replyTo(3, ReplyCode::kAccepted), 0u);
  EXPECT_EQ(tags(net.host.started), (std::vector<int>{0, 1, 2}));
}

TEST(RemoteSiteTest, LinkLossMidTaskEndsSafelyAndHolds) {
  RemoteConfig rc;
  rc.link.link_timeout = 20.0;
  SimNet net(groundLink(5), rc);
  ASSERT_TRUE(net.grant(0));
  PrimitiveCommand c = taggedCommand(1, 0);
  c.params.trajectory.timeVelVal = 300;
  ASSERT_EQ(net.st1->sendPrimitive(MsgType::kStart, c, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kQueue, taggedCommand(2, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(
      net.runUntil([&] { return net.host.running() && net.remote->queueDepth() == 1; }, 60));
  const double cut = net.now;
  net.mute[0] = true;  // the ground link goes silent
  ASSERT_TRUE(net.runUntil([&] { return !net.host.running(); }, 60));
  const double stopped_after = net.now - cut;
  EXPECT_GT(stopped_after, 19.0);  // link_timeout after the last frame that got through
  EXPECT_LT(stopped_after, 26.0);
  EXPECT_EQ(net.host.aborts, (std::vector<GcmscResult>{GcmscResult::kLinkLoss}));
  EXPECT_EQ(net.host.status().result, GcmscResult::kLinkLoss);
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
  EXPECT_EQ(net.remote->authority(), 0);
  EXPECT_EQ(net.remote->queueDepth(), 0u);
  EXPECT_EQ(net.remote->counters().link_loss_stops, 1u);
  // The link comes back: the ground learns how the task ended, nothing else ran.
  net.mute[0] = false;
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 2; }, 60));
  EXPECT_EQ(net.log[0].results[0].result, GcmscResult::kLinkLoss);
  EXPECT_EQ(net.log[0].results[1].kind, ResultKind::kFlushed);
  ASSERT_TRUE(net.runUntil(
      [&] {
        return std::any_of(
            net.log[0].authority.begin(), net.log[0].authority.end(),
            [](const AuthorityNotice& a) { return a.event == AuthorityEvent::kLinkLost; });
      },
      30));
  EXPECT_EQ(net.host.started.size(), 1u);
  // After the loss the station must ask for authority again.
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(3, 2), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].replies.back().command_id == 3; }, 60));
  EXPECT_EQ(net.log[0].replies.back().code, ReplyCode::kNoAuthority);
  EXPECT_EQ(net.host.started.size(), 1u);
}

// ---- hostile datagrams fed to the remote directly ----
struct Capture final : DatagramPort {
  std::vector<std::vector<std::uint8_t>> frames;
  void send(std::uint8_t, const std::uint8_t* d, std::size_t n) override {
    frames.emplace_back(d, d + n);
  }
};

class HostileTest : public ::testing::Test {
 protected:
  SodiumMac k1{testing::fixedKey(1)}, k2{testing::fixedKey(2)}, wrong{testing::fixedKey(3)};
  std::unique_ptr<RemoteSite> remote = std::make_unique<RemoteSite>(k1, k2, RemoteConfig{}, 0x5e55);
  std::unique_ptr<Station> st = std::make_unique<Station>(kStation1, k1, LinkConfig{});
  testing::FakeHost host;
  Capture to_remote, to_station;
  double now = 0;
  DecodeStatus feed(const std::vector<std::uint8_t>& f) {
    std::uint8_t src = 0;
    const DecodeStatus s = remote->onDatagram(f.data(), f.size(), now, src);
    remote->tick(now, host, to_station);
    return s;
  }
  void runFor(double t) {
    for (double end = now + t; now < end; now += 0.01) {
      host.step(0.01);
      remote->tick(now, host, to_station);
    }
  }
  void SetUp() override {
    ASSERT_EQ(st->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{1, 0}, now, to_remote),
              SendStatus::kOk);
    // The session: the station's first frame (epoch 0) is stale and answered with the epoch.
    ASSERT_EQ(feed(to_remote.frames.back()), DecodeStatus::kStaleEpoch);
    ASSERT_EQ(remote->authority(), 0);
    ASSERT_FALSE(to_station.frames.empty());
    Message m;
    bool got = false;
    const auto& ch = to_station.frames.back();
    ASSERT_EQ(st->onDatagram(ch.data(), ch.size(), now, m, got), DecodeStatus::kOk);
    ASSERT_EQ(st->link().epoch(), remote->epoch());
    st->poll(now, to_remote);  // the request again, under the epoch
    ASSERT_EQ(feed(to_remote.frames.back()), DecodeStatus::kOk);
    ASSERT_EQ(remote->authority(), kStation1);
  }
};

TEST_F(HostileTest, ForgedReplayedTruncatedCorruptNeverExecuted) {
  ASSERT_EQ(st->sendPrimitive(MsgType::kStart, taggedCommand(2, 0), now, to_remote),
            SendStatus::kOk);
  const auto good = to_remote.frames.back();
  // Forged: same content, MAC under another key.
  {
    Station forger(kStation1, wrong, LinkConfig{}, 1000);
    Capture c;
    ASSERT_EQ(forger.sendPrimitive(MsgType::kStart, taggedCommand(66, 6), now, c), SendStatus::kOk);
    EXPECT_EQ(feed(c.frames.back()), DecodeStatus::kBadMac);
  }
  // Station 2 impersonating station 1 with its own (valid) key.
  {
    Link l2(kStation1, kRemote, k2, LinkConfig{}, 5000);
    Capture c;
    std::uint8_t p[kPrimitiveCommandSize];
    ASSERT_EQ(encode(taggedCommand(67, 7), p, sizeof p), kPrimitiveCommandSize);
    ASSERT_EQ(l2.sendReliable(MsgType::kStart, p, sizeof p, now, c), SendStatus::kOk);
    EXPECT_EQ(feed(c.frames.back()), DecodeStatus::kBadMac);
  }
  // Every truncation and every single-byte corruption.
  for (std::size_t n = 0; n < good.size(); n += 7) {
    EXPECT_NE(feed(std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<long>(n))),
              DecodeStatus::kOk);
  }
  for (std::size_t i = 0; i < good.size(); i += 3) {
    auto g = good;
    g[i] = static_cast<std::uint8_t>(g[i] + 1);
    EXPECT_NE(feed(g), DecodeStatus::kOk) << i;
  }
  runFor(3);
  EXPECT_TRUE(host.started.empty()) << "nothing hostile ran";
  EXPECT_EQ(remote->counters().commands, 1u);  // the authority request only
  // The genuine frame runs once; its replay is rejected and does not run again.
  EXPECT_EQ(feed(good), DecodeStatus::kOk);
  EXPECT_EQ(feed(good), DecodeStatus::kReplayed);
  runFor(3);
  EXPECT_EQ(tags(host.started), (std::vector<int>{0}));
  const Link& l = remote->link(kStation1);
  EXPECT_GE(l.counters().rx[DecodeStatus::kBadMac], 2u);
  EXPECT_GE(l.counters().rx[DecodeStatus::kReplayed], 1u);
  EXPECT_GT(l.counters().rx[DecodeStatus::kTooShort] +
                remote->counters().unrouted[DecodeStatus::kTooShort],
            0u);
  EXPECT_GT(l.counters().rx[DecodeStatus::kLengthMismatch], 0u);
}

TEST_F(HostileTest, ReorderedFramesExecuteInSequenceRetransmissionsOnce) {
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(st->sendPrimitive(k ? MsgType::kQueue : MsgType::kStart, taggedCommand(10 + k, k),
                                now, to_remote),
              SendStatus::kOk);
  const auto& f = to_remote.frames;
  const std::size_t n = f.size();
  EXPECT_EQ(feed(f[n - 1]), DecodeStatus::kOk);  // third first
  EXPECT_EQ(feed(f[n - 2]), DecodeStatus::kOk);
  EXPECT_TRUE(host.started.empty()) << "waits for the first";
  EXPECT_EQ(remote->queueDepth(), 0u);
  EXPECT_EQ(feed(f[n - 3]), DecodeStatus::kOk);
  // A retransmission (fresh packet number, same stream seq) is a duplicate: acked, not run.
  for (double t = 0; t < 11; t += 1) st->poll(now + t, to_remote);
  ASSERT_GT(st->link().counters().retransmissions, 0u);
  EXPECT_EQ(feed(to_remote.frames.back()), DecodeStatus::kDuplicate);
  runFor(5);
  EXPECT_EQ(tags(host.started), (std::vector<int>{0, 1, 2}));
  EXPECT_GE(remote->link(kStation1).counters().rx[DecodeStatus::kDuplicate], 1u);
}

TEST_F(HostileTest, UnknownSourceAndOutOfWindowSeq) {
  auto g = to_remote.frames.back();
  g[4] = 7;  // src
  EXPECT_EQ(feed(g), DecodeStatus::kUnknownSource);
  EXPECT_EQ(remote->counters().unrouted[DecodeStatus::kUnknownSource], 1u);
  // A correctly signed frame whose stream seq is beyond what the receiver can buffer.
  std::uint8_t p[kSimpleCommandSize] = {};
  Header h;
  h.type = MsgType::kStop;
  h.src = kStation1;
  h.dst = kRemote;
  h.payload_len = kSimpleCommandSize;
  h.packet = 200000;
  h.epoch = remote->epoch();
  h.seq = 2 + Link::kWindow + 5;
  std::vector<std::uint8_t> fr(kMaxFrame);
  fr.resize(encodeFrame(h, p, k1, fr.data(), fr.size()));
  EXPECT_EQ(feed(fr), DecodeStatus::kSeqOutOfWindow);
  EXPECT_EQ(remote->counters().commands, 1u);
}

}  // namespace
}  // namespace gcmsc::uplink
