// Real UDP on 127.0.0.1 (short, wall-clock): a station and a remote site in one process, each
// with its own socket, optionally through the link emulator; commands execute once, in order.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "host_sim/uplink/udp.hpp"
#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

double wallNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

TEST(UdpLoopbackTest, CommandsRunOnceInOrderOverRealSockets) {
  std::string err;
  const auto any = host::parseAddress("127.0.0.1:0", err);
  ASSERT_TRUE(any) << err;
  host::UdpSocket rs, ss;
  ASSERT_TRUE(rs.open(*any, err)) << err;
  ASSERT_TRUE(ss.open(*any, err)) << err;
  auto remote_addr = *any;
  remote_addr.sin_port = htons(rs.localPort());
  host::UdpRemotePort rport(rs);
  host::UdpStationPort sport(ss, remote_addr);
  host::SodiumMac k1(testing::fixedKey(1)), k2(testing::fixedKey(2));
  LinkConfig lc;
  lc.rto = 0.2;
  RemoteConfig rc;
  rc.link = lc;
  rc.status_period = 0.05;
  auto remote = std::make_unique<RemoteSite>(k1, k2, rc);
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
      for (long n; (n = rs.recvFrom(buf, sizeof buf, from, 0)) >= 0;) {
        std::uint8_t src = 0;
        (void)remote->onDatagram(buf, static_cast<std::size_t>(n), now(), src);
        if (src) rport.learn(src, from);
      }
      for (long n; (n = ss.recvFrom(buf, sizeof buf, from, 0.001)) >= 0;) {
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

TEST(UdpLoopbackTest, AddressParsingErrorsAreSpecific) {
  std::string err;
  EXPECT_FALSE(host::parseAddress("127.0.0.1:99999", err));
  EXPECT_NE(err.find("bad port"), std::string::npos);
  EXPECT_FALSE(host::parseAddress("localhost:5000", err));
  EXPECT_NE(err.find("bad IPv4"), std::string::npos);
  const auto a = host::parseAddress("4600", err);
  ASSERT_TRUE(a);
  EXPECT_EQ(host::toString(*a), "127.0.0.1:4600");
}

TEST(KeyFileTest, HexKeysParseAndBadOnesAreNamed) {
  std::string err;
  const host::Key k = testing::fixedKey(5);
  const auto back = host::parseKeyHex(host::toHex(k) + "\n", err);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, k);
  EXPECT_FALSE(host::parseKeyHex("abcd", err));
  EXPECT_NE(err.find("64 hex digits"), std::string::npos);
  std::string bad = host::toHex(k);
  bad[10] = 'x';
  EXPECT_FALSE(host::parseKeyHex(bad, err));
  EXPECT_NE(err.find("not a hex digit"), std::string::npos);
  EXPECT_FALSE(host::loadKeyFile("/nonexistent/key", err));
}

}  // namespace
}  // namespace gcmsc::uplink
