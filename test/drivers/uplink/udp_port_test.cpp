// The uplink's UDP port on 127.0.0.1 (short, wall-clock): addresses, the remote's held datagrams,
// and a station and a remote site in one process, each with its own socket, the station's
// uplink through the link emulator; commands execute once, in order.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"
#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

TEST(UdpLoopbackTest, CommandsRunOnceInOrderOverRealSockets) {
  UdpSocket rs, ss;
  ASSERT_EQ(rs.open(loopbackAddress(0)), UdpStatus::kOk);
  ASSERT_EQ(ss.open(loopbackAddress(0)), UdpStatus::kOk);
  UdpRemotePort rport(rs);
  UdpStationPort sport(ss, loopbackAddress(rs.localPort()));
  SodiumMac k1(testing::fixedKey(1)), k2(testing::fixedKey(2));
  LinkConfig lc;
  lc.rto = 0.2;
  RemoteConfig rc;
  rc.link = lc;
  rc.status_period = 0.05;
  auto remote = std::make_unique<RemoteSite>(k1, k2, rc, 0x5e55);
  auto st = std::make_unique<Station>(kStation1, k1, lc);
  testing::FakeHost host;
  // The station's outgoing datagrams cross a lossy, duplicating, reordering emulated link.
  linkemu::LinkEmuConfig ec;
  ec.delay = 0.01;
  ec.jitter = 0.005;
  ec.loss = 0.1;
  ec.dup = 0.1;
  ec.reorder = 0.1;
  ec.reorder_hold = 0.03;
  ec.seed = 3;
  linkemu::LinkEmu up(ec);
  struct EmuPort final : DatagramPort {
    linkemu::LinkEmu& e;
    double now = 0;
    explicit EmuPort(linkemu::LinkEmu& x) : e(x) {}
    void send(std::uint8_t, const std::uint8_t* d, std::size_t n) override { e.push(now, d, n); }
  } eport(up);

  const double t0 = wallNow();
  auto now = [&] { return wallNow() - t0; };
  std::vector<ResultReport> results;
  std::size_t status = 0;
  std::uint8_t buf[kMaxFrame + 16];
  sockaddr_in from{};
  auto pump = [&](double for_s) {
    const double end = now() + for_s;
    std::vector<std::uint8_t> b;
    while (now() < end) {
      eport.now = now();
      while (up.pop(now(), b)) sport.send(kRemote, b.data(), b.size());
      for (long n; (n = rs.receive(buf, sizeof buf, from, 0)) >= 0;) {
        std::uint8_t src = 0;
        const DecodeStatus ds = remote->onDatagram(buf, static_cast<std::size_t>(n), now(), src);
        rport.received(ds, src, buf, static_cast<std::size_t>(n), from);
      }
      for (long n; (n = ss.receive(buf, sizeof buf, from, 0.001)) >= 0;) {
        Message m;
        bool got = false;
        if (st->onDatagram(buf, static_cast<std::size_t>(n), now(), m, got) == DecodeStatus::kOk &&
            got)
          ++status;
        while (st->popDelivered(m)) {
          ResultReport r;
          if (decode(m, r)) results.push_back(r);
        }
      }
      host.step(0.05);  // the fake primitive runs 50x faster than the wall clock
      remote->tick(now(), host, rport);
      st->poll(now(), eport);
    }
  };
  ASSERT_EQ(st->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{1, 0}, now(), eport),
            SendStatus::kOk);
  for (int k = 0; k < 6; ++k)
    ASSERT_EQ(st->sendPrimitive(k ? MsgType::kQueue : MsgType::kStart,
                                testing::taggedCommand(10 + k, k), now(), eport),
              SendStatus::kOk);
  for (int i = 0; i < 100 && results.size() < 6; ++i) pump(0.05);
  ASSERT_EQ(results.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(results[static_cast<std::size_t>(k)].command_id, static_cast<std::uint32_t>(10 + k));
    EXPECT_EQ(testing::tagOf(host.started[static_cast<std::size_t>(k)]), k);
  }
  EXPECT_EQ(host.started.size(), 6u);
  EXPECT_GT(status, 0u);
  EXPECT_GT(up.counters().dropped + up.counters().duplicated, 0u);
}

TEST(UdpPortTest, AddressesParseAndBadOnesAreClassified) {
  sockaddr_in a{};
  ASSERT_EQ(parseAddress("4600", a), AddressStatus::kOk);  // the host defaults to 127.0.0.1
  char text[kAddressTextSize];
  formatAddress(a, text, sizeof text);
  EXPECT_STREQ(text, "127.0.0.1:4600");
  ASSERT_EQ(parseAddress("10.1.2.3:0", a), AddressStatus::kOk);
  formatAddress(a, text, sizeof text);
  EXPECT_STREQ(text, "10.1.2.3:0");
  formatAddress(loopbackAddress(65535), text, sizeof text);
  EXPECT_STREQ(text, "127.0.0.1:65535");
  const sockaddr_in before = a;
  EXPECT_EQ(parseAddress("127.0.0.1:99999", a), AddressStatus::kBadPort);
  EXPECT_EQ(parseAddress("127.0.0.1:", a), AddressStatus::kBadPort);
  EXPECT_EQ(parseAddress("127.0.0.1:46x", a), AddressStatus::kBadPort);
  EXPECT_EQ(parseAddress("localhost:99999", a), AddressStatus::kBadPort);  // port first
  EXPECT_EQ(parseAddress("localhost:5000", a), AddressStatus::kBadHost);
  EXPECT_EQ(parseAddress(":5000", a), AddressStatus::kBadHost);
  EXPECT_EQ(parseAddress("1.2.3.4.5:5000", a), AddressStatus::kBadHost);
  EXPECT_EQ(parseAddress(nullptr, a), AddressStatus::kBadPort);
  EXPECT_EQ(a.sin_port, before.sin_port);  // untouched on failure
  EXPECT_EQ(a.sin_addr.s_addr, before.sin_addr.s_addr);
}

TEST(UdpPortTest, OpenReportsTheFailedCall) {
  UdpSocket a, b;
  ASSERT_EQ(a.open(loopbackAddress(0)), UdpStatus::kOk);
  ASSERT_NE(a.localPort(), 0u);
  EXPECT_EQ(a.open(loopbackAddress(0)), UdpStatus::kAlreadyOpen);
  EXPECT_EQ(b.open(loopbackAddress(a.localPort())), UdpStatus::kBindFailed);
  EXPECT_EQ(b.error(), EADDRINUSE);
  EXPECT_EQ(b.localPort(), 0u);
}

// The remote learns a station's address only when told (a frame of it authenticated); what it
// sends before that is held, kHeld datagrams at most, and sent on learning, in order.
TEST(UdpPortTest, RemotePortHoldsUntilTheStationIsLearned) {
  UdpSocket remote, station;
  ASSERT_EQ(remote.open(loopbackAddress(0)), UdpStatus::kOk);
  ASSERT_EQ(station.open(loopbackAddress(0)), UdpStatus::kOk);
  UdpRemotePort port(remote);
  for (std::uint8_t i = 0; i < UdpRemotePort::kHeld + 2; ++i) {
    const std::uint8_t d[3] = {i, 1, 2};
    port.send(kStation1, d, sizeof d);
  }
  const std::uint8_t x = 9;
  port.send(kRemote, &x, 1);
  port.send(kMaxStations + 1, &x, 1);
  EXPECT_EQ(port.unroutable(), 4u);  // two beyond kHeld, two to no station
  std::uint8_t buf[16];
  sockaddr_in from{};
  EXPECT_LT(station.receive(buf, sizeof buf, from, 0.05), 0);  // nothing went out yet
  port.learn(kStation1, loopbackAddress(station.localPort()));
  for (std::uint8_t i = 0; i < UdpRemotePort::kHeld; ++i) {
    ASSERT_EQ(station.receive(buf, sizeof buf, from, 1.0), 3);
    EXPECT_EQ(buf[0], i);
    EXPECT_EQ(from.sin_port, htons(remote.localPort()));
  }
  port.send(kStation1, &x, 1);  // known now: straight out
  ASSERT_EQ(station.receive(buf, sizeof buf, from, 1.0), 1);
  EXPECT_EQ(buf[0], 9);
  EXPECT_LT(station.receive(buf, sizeof buf, from, 0.0), 0);
  EXPECT_EQ(port.unroutable(), 4u);
}

}  // namespace
}  // namespace gcmsc::uplink
