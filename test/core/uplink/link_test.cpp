// Reliable link under loss, duplication, reordering and an 8 s round trip, in simulated time:
// every message delivered exactly once and in order.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/uplink/link.hpp"
#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::fixedKey;

struct Pipe final : DatagramPort {
  linkemu::LinkEmu emu;
  const double* now;
  Pipe(const linkemu::LinkEmuConfig& c, const double* t) : emu(c), now(t) {}
  void send(std::uint8_t, const std::uint8_t* d, std::size_t n) override { emu.push(*now, d, n); }
};

struct Outcome {
  std::vector<std::uint32_t> received;  // payload counters in delivery order
  double finished_at = -1;
  LinkCounters a, b;
  std::uint64_t dropped = 0, duplicated = 0, reordered = 0;
  double srtt = 0, rto = 0;  // sender's round-trip estimate and timeout at the end
};

/// Station-like endpoint A sends `count` reliable messages to B as fast as the window allows.
Outcome exchange(const linkemu::LinkEmuConfig& emu, int count, double limit, double dt = 0.01) {
  SodiumMac mac(fixedKey(3));
  LinkConfig cfg;
  cfg.rto = 9.0;
  double now = 0;
  linkemu::LinkEmuConfig back = emu;
  back.seed = emu.seed + 1000;
  Pipe ab(emu, &now), ba(back, &now);
  auto a = std::make_unique<Link>(kStation1, kRemote, mac, cfg, 1, 7);
  auto b = std::make_unique<Link>(kRemote, kStation1, mac, cfg, 1, 7);
  Outcome o;
  std::uint32_t next = 0;
  Message m;
  std::vector<std::uint8_t> buf;
  while (now < limit) {
    now += dt;
    while (next < static_cast<std::uint32_t>(count) && !a->windowFull()) {
      std::uint8_t p[4];
      ByteWriter w(p, 4);
      w.u32(next);
      if (a->sendReliable(MsgType::kStatusRequest, p, 4, now, ab) != SendStatus::kOk) break;
      ++next;
    }
    bool got = false;
    while (ab.emu.pop(now, buf)) (void)b->onDatagram(buf.data(), buf.size(), now, m, got);
    while (b->popDelivered(m)) {
      ByteReader r(m.payload.data(), m.size());
      o.received.push_back(r.u32());
    }
    while (ba.emu.pop(now, buf)) (void)a->onDatagram(buf.data(), buf.size(), now, m, got);
    a->poll(now, ab);
    b->poll(now, ba);
    if (o.finished_at < 0 && o.received.size() == static_cast<std::size_t>(count) &&
        a->unacked() == 0) {
      o.finished_at = now;
      break;
    }
  }
  o.srtt = a->srtt();
  o.rto = a->rto();
  o.a = a->counters();
  o.b = b->counters();
  o.dropped = ab.emu.counters().dropped + ba.emu.counters().dropped;
  o.duplicated = ab.emu.counters().duplicated + ba.emu.counters().duplicated;
  o.reordered = ab.emu.counters().reordered + ba.emu.counters().reordered;
  return o;
}

void expectExactlyOnceInOrder(const Outcome& o, int count) {
  ASSERT_EQ(o.received.size(), static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
    ASSERT_EQ(o.received[static_cast<std::size_t>(i)], static_cast<std::uint32_t>(i));
}

TEST(LinkTest, PerfectLinkNoRetransmissions) {
  linkemu::LinkEmuConfig e;
  e.delay = 4.0;
  const Outcome o = exchange(e, 40, 200);
  expectExactlyOnceInOrder(o, 40);
  EXPECT_EQ(o.a.retransmissions, 0u);
  EXPECT_EQ(o.b.rx[DecodeStatus::kDuplicate], 0u);
  // 40 messages, 16 in flight per round trip: three round trips and a bit.
  EXPECT_GT(o.finished_at, 16.0);
  EXPECT_LT(o.finished_at, 33.0);
  EXPECT_GT(o.srtt, 7.95);  // 8 s round trip plus at most a few 10 ms steps
  EXPECT_LT(o.srtt, 8.1);
}

TEST(LinkTest, EightSecondRoundTripFivePercentLossDupReorder) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    linkemu::LinkEmuConfig e;
    e.delay = 4.0;  // 8 s round trip
    e.jitter = 0.5;
    e.loss = 0.05;
    e.dup = 0.05;
    e.reorder = 0.1;
    e.reorder_hold = 2.0;
    e.seed = seed;
    const Outcome o = exchange(e, 200, 2000);
    SCOPED_TRACE(seed);
    expectExactlyOnceInOrder(o, 200);
    EXPECT_GT(o.dropped, 0u) << "the emulator must actually lose datagrams";
    EXPECT_GT(o.duplicated, 0u);
    EXPECT_GT(o.a.retransmissions, 0u);
    EXPECT_EQ(o.b.delivered, 200u);
    // Network duplicates reuse a packet number: the replay window drops them.
    EXPECT_GT(o.b.rx[DecodeStatus::kReplayed] + o.a.rx[DecodeStatus::kReplayed], 0u);
  }
}

TEST(LinkTest, HeavyLossStillExactlyOnce) {
  linkemu::LinkEmuConfig e;
  e.delay = 0.2;
  e.jitter = 0.2;
  e.loss = 0.3;
  e.dup = 0.2;
  e.reorder = 0.3;
  e.seed = 77;
  const Outcome o = exchange(e, 100, 5000);
  expectExactlyOnceInOrder(o, 100);
  // The timeout adapted from its 9 s start to the ~0.4 s round trip.
  EXPECT_LT(o.rto, 3.0);
  EXPECT_GE(o.rto, 0.2);
}

TEST(LinkTest, WindowBoundsOutstandingMessages) {
  SodiumMac mac(fixedKey(3));
  struct Sink final : DatagramPort {
    int n = 0;
    void send(std::uint8_t, const std::uint8_t*, std::size_t) override { ++n; }
  } sink;
  Link a(kStation1, kRemote, mac, LinkConfig{});
  std::uint8_t p[5] = {};
  for (std::uint32_t i = 0; i < Link::kWindow; ++i)
    ASSERT_EQ(a.sendReliable(MsgType::kStop, p, 5, 0, sink), SendStatus::kOk);
  EXPECT_EQ(a.sendReliable(MsgType::kStop, p, 5, 0, sink), SendStatus::kWindowFull);
  EXPECT_EQ(a.sendUnreliable(MsgType::kStop, p, 5, 0, sink), SendStatus::kNotReliable);
  EXPECT_EQ(a.sendReliable(MsgType::kHeartbeat, p, 0, 0, sink), SendStatus::kNotReliable);
  EXPECT_EQ(sink.n, static_cast<int>(Link::kWindow));
  EXPECT_EQ(a.unacked(), Link::kWindow);
}

TEST(LinkTest, LinkLossAfterTimeoutAndHeartbeatsKeepItAlive) {
  SodiumMac mac(fixedKey(3));
  LinkConfig cfg;
  cfg.heartbeat_period = 1.0;
  cfg.link_timeout = 5.0;
  double now = 0;
  linkemu::LinkEmuConfig e;
  e.delay = 0.5;
  Pipe ab(e, &now);
  Link a(kStation1, kRemote, mac, cfg, 1, 7);
  Link b(kRemote, kStation1, mac, cfg, 1, 7);
  Message m;
  bool got = false;
  std::vector<std::uint8_t> buf;
  EXPECT_FALSE(b.alive(0));
  for (; now < 20; now += 0.1) {
    a.poll(now, ab);
    while (ab.emu.pop(now, buf)) (void)b.onDatagram(buf.data(), buf.size(), now, m, got);
    if (now > 2) {
      ASSERT_TRUE(b.alive(now)) << now;
    }
  }
  EXPECT_GE(a.counters().heartbeats_sent, 19u);
  const double silent_from = now;
  for (; now < 40; now += 0.1) {  // a is silent
    while (ab.emu.pop(now, buf)) (void)b.onDatagram(buf.data(), buf.size(), now, m, got);
    if (now > silent_from + 5.6) {
      ASSERT_FALSE(b.alive(now)) << now;
    }
  }
}

TEST(LinkEmuTest, OutageDropsWhatEntersDuringItOnly) {
  // A loss of signal from 3 s for 3 s with 0.5 s of delay: datagrams sent at 3, 4 and 5 s are
  // lost; the one sent at 2.8 s (in flight when the outage starts) and those from 6 s arrive.
  linkemu::LinkEmuConfig e;
  e.delay = 0.5;
  e.outage_start = 3.0;
  e.outage_length = 3.0;
  ASSERT_EQ(linkemu::check(e), "");
  linkemu::LinkEmu emu(e);
  const double sent[] = {0, 1, 2, 2.8, 3, 4, 5, 5.99, 6, 7};
  for (double t : sent) {
    const auto b = static_cast<std::uint8_t>(t * 10);
    emu.push(t, &b, 1);
  }
  std::vector<std::uint8_t> out, got;
  while (emu.pop(100, out)) got.push_back(out[0]);
  EXPECT_EQ(got, (std::vector<std::uint8_t>{0, 10, 20, 28, 60, 70}));
  EXPECT_EQ(emu.counters().outage, 4u);
  EXPECT_EQ(emu.counters().dropped, 4u);
  linkemu::LinkEmuConfig bad = e;
  bad.outage_length = -1;
  EXPECT_EQ(linkemu::check(bad), "outage length must be >= 0 s");
  bad = e;
  bad.outage_start = std::nan("");
  EXPECT_EQ(linkemu::check(bad), "outage start must be >= 0 s");
}

}  // namespace
}  // namespace gcmsc::uplink
