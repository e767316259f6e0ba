// The remote site under attack, in simulated time: what an attacker on the path can send
// (forged floods, the other station's traffic) changes nothing the remote does for the
// legitimate holder (docs/uplink.md, "Threat model").
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::SimNet;
using testing::taggedCommand;

linkemu::LinkEmuConfig loopback() {
  linkemu::LinkEmuConfig e;
  e.delay = 0.005;
  e.seed = 7;
  return e;
}

/// A 2 KB datagram with a well-formed header claiming station 1, a start type and a random MAC.
std::vector<std::uint8_t> forgedStart(std::uint64_t packet) {
  const std::size_t n = kPrimitiveCommandSize;
  std::vector<std::uint8_t> f(kHeaderSize + n + kMacSize, 0xA5);
  ByteWriter w(f.data(), kHeaderSize);
  w.u8(kMagic0);
  w.u8(kMagic1);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(MsgType::kStart));
  w.u8(kStation1);
  w.u8(kRemote);
  w.u16(static_cast<std::uint16_t>(n));
  w.u64(packet);
  w.u32(1);
  w.u32(0);
  w.u32(0);
  return f;
}

/// Virtual seconds from sending a start to its reply arriving at station 1, with `rate` forged
/// 2 KB frames a second claiming station 1 hitting the remote meanwhile.
double startReplyTime(double rate, std::uint32_t& bad_mac) {
  SimNet net(loopback());
  EXPECT_TRUE(net.grant(0));
  net.run(0.5);
  const double t0 = net.now;
  EXPECT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(10, 0), net.now, net.stationPort(0)),
      SendStatus::kOk);
  double next_forged = net.now;
  std::uint64_t packet = 1;
  const auto replied = [&] {
    for (const auto& r : net.log[0].replies)
      if (r.command_id == 10) return true;
    return false;
  };
  while (!replied() && net.now < t0 + 5.0) {
    while (rate > 0 && next_forged <= net.now) {
      const auto f = forgedStart(packet++);
      std::uint8_t src = 0;
      EXPECT_EQ(net.remote->onDatagram(f.data(), f.size(), net.now, src), DecodeStatus::kBadMac);
      EXPECT_EQ(src, 0) << "a forged datagram teaches nothing about a station";
      next_forged += 1.0 / rate;
    }
    net.step(0.01);
  }
  bad_mac = net.remote->link(kStation1).counters().rx[DecodeStatus::kBadMac];
  EXPECT_TRUE(replied());
  EXPECT_EQ(net.host.started.size(), replied() ? 1u : 0u);
  return net.now - t0;
}

TEST(UplinkAttackTest, ForgedLongFloodDoesNotDelayALegitimateStart) {
  std::uint32_t quiet_bad = 0, flood_bad = 0;
  const double quiet = startReplyTime(0, quiet_bad);
  const double flood = startReplyTime(120, flood_bad);  // 2 KB frames: 2 Mbit/s
  EXPECT_EQ(quiet_bad, 0u);
  EXPECT_GT(flood_bad, 1u) << "the flood reached the remote and was rejected";
  EXPECT_NEAR(flood, quiet, 1e-9) << "the start is answered in its normal time";
  EXPECT_LT(quiet, 0.1);
}

// Station 2 asks for authority over and over while station 1 holds it and runs a sequence over
// the 8 s round trip (its acknowledgements in flight): station 1 gets every reply and result;
// the "requested" notices are coalesced; nothing is dropped.
TEST(UplinkAttackTest, TheOtherStationCannotStarveTheHolder) {
  linkemu::LinkEmuConfig e;
  e.delay = 4.0;
  e.seed = 3;
  SimNet net(e);
  ASSERT_TRUE(net.grant(0));
  const int n = 12;
  for (int k = 0; k < n; ++k) {
    const MsgType t = k == 0 ? MsgType::kStart : MsgType::kQueue;
    ASSERT_EQ(net.st1->sendPrimitive(t, taggedCommand(100 + k, k), net.now, net.stationPort(0)),
              SendStatus::kOk);
  }
  std::uint32_t asked = 0;
  const double end = net.now + 120;
  while (net.now < end) {
    // as fast as station 2's window lets it
    if (net.st2->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{5000 + asked, 0}, net.now,
                            net.stationPort(1)) == SendStatus::kOk)
      ++asked;
    net.step(0.01);
  }
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == n; }, 120));
  EXPECT_GT(asked, 100u);
  std::size_t accepted = 0;
  for (const auto& r : net.log[0].replies) accepted += r.code == ReplyCode::kAccepted;
  EXPECT_EQ(accepted, static_cast<std::size_t>(n)) << "every reply to the holder arrived";
  for (int k = 0; k < n; ++k)
    EXPECT_EQ(net.log[0].results[static_cast<std::size_t>(k)].command_id,
              static_cast<std::uint32_t>(100 + k));
  const RemoteCounters& c = net.remote->counters();
  EXPECT_EQ(c.outboxOverflow(kStation1), 0u) << "nothing for the holder was dropped";
  EXPECT_GT(c.notices_coalesced, 0u);
  // The holder still hears that station 2 asked (the coalesced notice).
  std::size_t requested = 0;
  for (const auto& a : net.log[0].authority)
    requested += a.event == AuthorityEvent::kRequested && a.by == kStation2;
  EXPECT_GE(requested, 1u);
  EXPECT_LT(requested, asked);
}

bool hasReply(const SimNet& net, int i, std::uint32_t id, ReplyCode code) {
  for (const auto& r : net.log[i].replies)
    if (r.command_id == id && r.code == code) return true;
  return false;
}

// An eavesdropper records a whole session (authority, a start, its stop); the remote restarts;
// every recorded frame replayed to it is stale and does nothing; the station learns the new
// epoch, says the remote restarted, and the operator's next real commands run, once each.
TEST(UplinkAttackTest, FramesCapturedBeforeARestartDoNothingAfterIt) {
  linkemu::LinkEmuConfig e;
  e.delay = 0.05;
  e.seed = 5;
  SimNet net(e);
  net.capture = true;
  ASSERT_TRUE(net.grant(0));
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(10, 0), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 1; }, 10));
  net.run(1);
  net.capture = false;
  const auto recorded = net.captured[0];
  ASSERT_GT(recorded.size(), 4u);
  const std::uint64_t old_epoch = net.remote->epoch();
  ASSERT_EQ(net.host.started.size(), 1u);

  net.restartRemote(old_epoch ^ 0x9e3779b97f4a7c15ull);
  for (const auto& f : recorded) {
    std::uint8_t src = 0;
    EXPECT_EQ(net.remote->onDatagram(f.data(), f.size(), net.now, src), DecodeStatus::kStaleEpoch);
    EXPECT_EQ(src, 0) << "a stale frame teaches no address";
    net.step(0.01);
  }
  net.run(1);
  EXPECT_EQ(net.host.started.size(), 1u) << "nothing replayed ran";
  EXPECT_EQ(net.remote->authority(), 0) << "nothing replayed took authority";
  EXPECT_EQ(net.remote->counters().commands, 0u);
  EXPECT_GE(net.remote->link(kStation1).counters().rx[DecodeStatus::kStaleEpoch], recorded.size());

  // The station sees the restart (from the remote's challenges or its own next frame).
  ASSERT_TRUE(net.runUntil([&] { return net.st1->link().restarts() == 1; }, 5));
  EXPECT_EQ(net.st1->link().epoch(), net.remote->epoch());
  // The operator's next commands: not dropped as duplicates, run once.
  ASSERT_EQ(net.st1->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{20, 0}, net.now,
                                net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(21, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 2; }, 10));
  EXPECT_TRUE(hasReply(net, 0, 20, ReplyCode::kAuthorityGranted));
  EXPECT_TRUE(hasReply(net, 0, 21, ReplyCode::kAccepted));
  EXPECT_EQ(net.log[0].results[1].command_id, 21u);
  ASSERT_EQ(net.host.started.size(), 2u);
  EXPECT_EQ(testing::tagOf(net.host.started[1]), 1);
  EXPECT_EQ(net.remote->link(kStation1).counters().rx[DecodeStatus::kDuplicate], 0u);

  // And the recorded frames replayed once more, now that the new session runs: still nothing.
  for (const auto& f : recorded) {
    std::uint8_t src = 0;
    EXPECT_EQ(net.remote->onDatagram(f.data(), f.size(), net.now, src), DecodeStatus::kStaleEpoch);
  }
  net.run(1);
  EXPECT_EQ(net.host.started.size(), 2u);
  EXPECT_EQ(net.st1->link().restarts(), 1u) << "a replayed frame's challenge is no restart";
  EXPECT_EQ(net.remote->authority(), kStation1);
}

// A station learns the epoch from the remote's challenge, one round trip, before its first
// command is accepted; a challenge recorded earlier and replayed to it is refused.
TEST(UplinkAttackTest, AnOldChallengeReplayedToTheStationIsRefused) {
  linkemu::LinkEmuConfig e;
  e.delay = 0.05;
  SimNet net(e);
  std::vector<std::vector<std::uint8_t>> challenges;
  ASSERT_TRUE(net.grant(0));
  EXPECT_NE(net.st1->link().epoch(), 0u);
  EXPECT_EQ(net.st1->link().epoch(), net.remote->epoch());
  EXPECT_EQ(net.st1->link().restarts(), 0u);
  EXPECT_GE(net.remote->link(kStation1).counters().rx[DecodeStatus::kStaleEpoch], 1u)
      << "the first request (epoch 0) was stale";
  // A challenge of this remote answering a packet from before the station's session: made by
  // hand with the remote's key, as a recording of an earlier session would be.
  Header h;
  h.type = MsgType::kSession;
  h.src = kRemote;
  h.dst = kStation1;
  h.payload_len = kSessionPayloadSize;
  h.packet = 1u << 30;
  h.epoch = 0x1234;
  std::uint8_t p[kSessionPayloadSize] = {1, 0, 0, 0, 0, 0, 0, 0};  // packet 1: long ago
  std::vector<std::uint8_t> f(kMaxFrame);
  f.resize(encodeFrame(h, p, net.mac1_, f.data(), f.size()));
  Message m;
  bool got = false;
  EXPECT_EQ(net.st1->onDatagram(f.data(), f.size(), net.now, m, got), DecodeStatus::kStaleEpoch);
  EXPECT_EQ(net.st1->link().epoch(), net.remote->epoch());
  EXPECT_EQ(net.st1->link().restarts(), 0u);
}

}  // namespace
}  // namespace gcmsc::uplink
