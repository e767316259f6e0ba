// candump log format: format/parse round trip, bad lines, and a simulated run logged and
// replayed through the drivers by gcmsc-canreplay.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "host_sim/can/can_rig.hpp"
#include "host_sim/can/candump_log.hpp"

using namespace gcmsc;
using namespace gcmsc::hostsim;

TEST(Candump, FormatsLikeCandump) {
  can::Frame f;
  f.id = 0x191;
  f.len = 2;
  f.data[0] = 0xDE;
  f.data[1] = 0x0A;
  f.timestamp_ns = 1234567891000;
  char line[200];
  ASSERT_GT(formatCandumpLine(line, sizeof line, f, "can0"), 0);
  EXPECT_STREQ(line, "(1234.567891) can0 191#DE0A");
  f.flags = can::kFlagFd | can::kFlagBrs;
  f.len = 12;
  ASSERT_GT(formatCandumpLine(line, sizeof line, f, "vcan2"), 0);
  EXPECT_STREQ(line, "(1234.567891) vcan2 191##1DE0A00000000000000000000");
  char tiny[10];
  EXPECT_EQ(formatCandumpLine(tiny, sizeof tiny, f, "vcan2"), 0);
}

TEST(Candump, ParsesBackAndRejectsMalformedLines) {
  can::Frame f;
  int bus = -1;
  ASSERT_TRUE(
      parseCandumpLine("(1234.567891) vcan2 1B0##1000102030405060708090A0B0C0D0E0F\n", f, bus));
  EXPECT_EQ(bus, 2);
  EXPECT_EQ(f.id, 0x1B0u);
  EXPECT_EQ(f.len, 16);
  EXPECT_TRUE(f.isFd());
  EXPECT_EQ(f.data[15], 0x0F);
  EXPECT_EQ(f.timestamp_ns, 1234567891000);
  ASSERT_TRUE(parseCandumpLine("(9223372035.999999) can0 080#01", f, bus));
  EXPECT_EQ(f.timestamp_ns, 9223372035999999000);
  ASSERT_TRUE(parseCandumpLine("(0.000001) can1 080#01", f, bus));
  EXPECT_EQ(bus, 1);
  EXPECT_FALSE(f.isFd());
  const char* bad[] = {
      "", "1234.567891 can0 080#01", "(1234.56789) can0 080#01", "(1.000000) can0 80#01",
      "(1.000000) can0 080#0", "(1.000000) can0 080#010203040506070809", "(1.000000) can 080#01",
      "(1.000000) can0 080##1"
      "0102030405060708090A0B0C0D",
      "(1.000000) can0 080#R", "(1.000000) can0 080#01zz",
      // times whose nanoseconds overflow an int64, signs, and a bus number
      // beyond int (found by canreplay_fuzz)
      "(9223372036854775807.000000) can0 080#01", "(9223372036.000000) can0 080#01",
      "(-1.000000) can0 080#01", "(1.-00001) can0 080#01", "(+1.000000) can0 080#01",
      "(1.000000) can99999999999 080#01"};
  for (const char* b : bad) EXPECT_FALSE(parseCandumpLine(b, f, bus)) << b;
}

TEST(Candump, SimulatedRunLoggedAndReplayedThroughTheDrivers) {
  const std::string log = ::testing::TempDir() + "gcmsc_can_replay_test.log";
  std::FILE* out = std::fopen(log.c_str(), "w");
  ASSERT_NE(out, nullptr);
  CandumpLogger logger(out);
  CanRig rig(exampleForceCalibration());
  rig.setSink(&logger);
  CanPlantState plant;
  can::AmplifierCommand amps[6];
  can::HandCommand hand;
  const int cycles = 40;
  for (int k = 0; k < cycles; ++k) {
    if (k == 20) rig.devices().encoder(1).faults.mute = true;  // two faulty cycles in the log
    if (k == 22) rig.devices().encoder(1).faults.mute = false;
    rig.beginCycle(k * CanRig::kPeriodNs, plant);
    for (int j = 0; j < 6; ++j)
      amps[j].controlword = can::enableControlword(rig.master().amplifier(j).statusword);
    rig.endCycle(amps, hand);
  }
  std::fclose(out);
  EXPECT_GT(logger.lines(), 40u * 20u);
  const std::string cmd = std::string(GCMSC_CANREPLAY_BIN) + " --quiet " + log;
  std::FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, p);
  buf[n] = 0;
  EXPECT_EQ(pclose(p), 0) << buf;
  const std::string text(buf);
  EXPECT_NE(text.find("replayed " + std::to_string(logger.lines()) + " frames"), std::string::npos)
      << text;
  EXPECT_NE(text.find(std::to_string(cycles) + " cycles, 2 cycles with faults"), std::string::npos)
      << text;
  EXPECT_NE(text.find("unknown_id 0 wrong_length 0"), std::string::npos) << text;
  std::remove(log.c_str());
}

TEST(Candump, ReplayRejectsBadInputWithTheLineNumber) {
  const std::string log = ::testing::TempDir() + "gcmsc_can_replay_bad.log";
  std::FILE* out = std::fopen(log.c_str(), "w");
  ASSERT_NE(out, nullptr);
  std::fputs("(0.000100) can0 080#01\n(0.000200) can0 garbage\n", out);
  std::fclose(out);
  const std::string cmd = std::string(GCMSC_CANREPLAY_BIN) + " " + log + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[1024] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, p);
  buf[n] = 0;
  EXPECT_NE(pclose(p), 0);
  EXPECT_NE(std::string(buf).find(":2: not a candump log line"), std::string::npos) << buf;
  std::remove(log.c_str());
}
