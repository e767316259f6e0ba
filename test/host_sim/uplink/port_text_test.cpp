// The host tools' text for the uplink's Linux port: the messages name the file, the address and
// the reason.
#include <gtest/gtest.h>

#include <string>

#include "host_sim/uplink/port_text.hpp"

namespace gcmsc::uplink::host {
namespace {

Key sampleKey() {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 7 + 5);
  return k;
}

TEST(PortTextTest, AddressParsingErrorsAreSpecific) {
  std::string err;
  EXPECT_FALSE(parseAddress("127.0.0.1:99999", err));
  EXPECT_EQ(err, "bad port in address '127.0.0.1:99999' (want host:port, port 0..65535)");
  EXPECT_FALSE(parseAddress("localhost:5000", err));
  EXPECT_EQ(err, "bad IPv4 address 'localhost' (a dotted quad, e.g. 127.0.0.1)");
  const auto a = parseAddress("4600", err);
  ASSERT_TRUE(a);
  EXPECT_EQ(toString(*a), "127.0.0.1:4600");
}

TEST(PortTextTest, SocketErrorsNameTheAddress) {
  UdpSocket a, b;
  std::string err;
  ASSERT_TRUE(openSocket(a, loopbackAddress(0), err)) << err;
  EXPECT_FALSE(openSocket(b, loopbackAddress(a.localPort()), err));
  EXPECT_EQ(err, "bind 127.0.0.1:" + std::to_string(a.localPort()) + ": Address already in use");
}

TEST(PortTextTest, HexKeysParseAndBadOnesAreNamed) {
  std::string err;
  const Key k = sampleKey();
  const auto back = parseKeyHex(toHex(k) + "\n", err);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, k);
  EXPECT_FALSE(parseKeyHex("abcd", err));
  EXPECT_EQ(err, "key must be 64 hex digits, found 4 characters");
  std::string bad = toHex(k);
  bad[10] = 'x';
  EXPECT_FALSE(parseKeyHex(bad, err));
  EXPECT_EQ(err, "not a hex digit: 'x'");
  EXPECT_FALSE(loadKeyFile("/nonexistent/key", err));
  EXPECT_EQ(err, "/nonexistent/key: cannot open key file");
}

}  // namespace
}  // namespace gcmsc::uplink::host
