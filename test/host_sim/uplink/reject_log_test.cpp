// The remotes' log of rejected datagrams is rate-limited and summarised: a flood gives one line
// a second with the counts per reason, and every datagram is counted in some line.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "host_sim/uplink/reject_log.hpp"

namespace gcmsc::uplink::host {
namespace {

// The counts a summary line gives per reason ("bad_mac 118, replayed 2").
std::uint64_t countsIn(const std::string& line) {
  if (line.find("rejected datagram from") != std::string::npos) return 1;
  const std::size_t from = line.find("line:"), to = line.find(" (the last");
  if (from == std::string::npos || to == std::string::npos) return 0;
  const std::string counts = line.substr(from, to - from);
  std::uint64_t n = 0;
  const std::regex re("([a-z_]+) ([0-9]+)");
  for (std::sregex_iterator it(counts.begin(), counts.end(), re), end; it != end; ++it)
    n += std::stoull((*it)[2]);
  return n;
}

TEST(RejectLogTest, AFloodIsOneLineASecondAndEveryDatagramIsCounted) {
  RejectLog log(1.0);
  std::vector<std::string> lines;
  const int n = 20000;  // 2 s at 10,000 datagrams a second
  for (int i = 0; i < n; ++i) {
    const double now = 10.0 + i * 1e-4;
    const DecodeStatus s = i % 10 == 0 ? DecodeStatus::kReplayed : DecodeStatus::kBadMac;
    const std::string l = log.add(now, s, "127.0.0.1:9");
    if (!l.empty()) lines.push_back(l);
  }
  const std::string last = log.due(12.0, true);
  if (!last.empty()) lines.push_back(last);
  EXPECT_LE(lines.size(), 4u) << "one line a second, not one a datagram";
  EXPECT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0], "[   10.00 s] rejected datagram from 127.0.0.1:9: replayed");
  std::uint64_t counted = 0;
  for (const auto& l : lines) counted += countsIn(l);
  EXPECT_EQ(counted, static_cast<std::uint64_t>(n));
  EXPECT_NE(lines[1].find(
                "rejected 10000 more datagrams since the last line: bad_mac 9000, replayed 1000"),
            std::string::npos)
      << lines[1];
  EXPECT_NE(lines[1].find("(the last from 127.0.0.1:9)"), std::string::npos);
  EXPECT_EQ(log.total(), static_cast<std::uint64_t>(n));
}

TEST(RejectLogTest, ASingleRejectionAfterQuietIsPrintedAtOnce) {
  RejectLog log(1.0);
  EXPECT_EQ(log.add(1.0, DecodeStatus::kBadMac, "a"),
            "[    1.00 s] rejected datagram from a: bad_mac");
  EXPECT_EQ(log.add(1.5, DecodeStatus::kTooShort, "b"), "");
  EXPECT_EQ(log.due(1.9), "");
  EXPECT_EQ(
      log.due(2.0),
      "[    2.00 s] rejected 1 more datagram since the last line: too_short 1 (the last from b)");
  EXPECT_EQ(log.due(5.0, true), "") << "nothing pending";
  EXPECT_EQ(log.add(5.0, DecodeStatus::kReplayed, "c"),
            "[    5.00 s] rejected datagram from c: replayed");
}

}  // namespace
}  // namespace gcmsc::uplink::host
