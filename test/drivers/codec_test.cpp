// Codec round trips and strict validation of malformed frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "drivers/devices/codec.hpp"

namespace p = gcmsc::can::protocol;
using namespace gcmsc::can;

TEST(FrameFormat, FdLengthsAndDlc) {
  EXPECT_TRUE(isValidFdLen(12));
  EXPECT_FALSE(isValidFdLen(13));
  EXPECT_EQ(lenToDlc(16), 10);
  EXPECT_EQ(dlcToLen(10), 16);
  EXPECT_EQ(dlcToLen(15), 64);
  Frame f;
  f.len = 9;
  EXPECT_FALSE(isWellFormed(f));  // classical > 8
  f.flags = kFlagFd;
  EXPECT_FALSE(isWellFormed(f));  // 9 is not an FD length
  f.len = 12;
  EXPECT_TRUE(isWellFormed(f));
  f.id = 0x800;
  EXPECT_FALSE(isWellFormed(f));
  Frame c;
  c.flags = kFlagBrs;  // BRS without FD
  EXPECT_FALSE(isWellFormed(c));
}

TEST(Codec, EncoderRoundTripQuantisedToOneCount) {
  for (int j = 0; j < 6; ++j) {
    EncoderSample s;
    s.angle_rad = 0.3 * j - 1.1;
    s.velocity_rad_s = -0.25 * j;
    s.warning = j == 2;
    s.sync_counter = static_cast<std::uint8_t>(10 + j);
    Frame f;
    ASSERT_EQ(encodeEncoder(j, s, true, f), EncodeStatus::kOk);
    EXPECT_EQ(f.id, 0x191u + static_cast<unsigned>(j));
    EXPECT_TRUE(f.isFd());
    f.timestamp_ns = 123;
    EncoderSample d;
    ASSERT_EQ(decodeEncoder(f, *p::findMessage(f.id), d), DecodeStatus::kOk);
    EXPECT_NEAR(d.angle_rad, s.angle_rad, 0.5 * p::kEncoderScale + 1e-15);
    EXPECT_NEAR(d.velocity_rad_s, s.velocity_rad_s, 0.0005 + 1e-12);
    EXPECT_EQ(d.warning, s.warning);
    EXPECT_EQ(d.sync_counter, s.sync_counter);
    EXPECT_EQ(d.t_ns, 123);
  }
}

TEST(Codec, AmplifierAndHandRoundTrip) {
  AmplifierStatus a;
  a.statusword = 0x0027;
  a.torque_nm = -123.45;
  a.current_a = 61.72;
  a.mode = 10;
  a.sync_counter = 200;
  Frame f;
  ASSERT_EQ(encodeAmpStatus(0, a, f), EncodeStatus::kOk);
  AmplifierStatus ad;
  ASSERT_EQ(decodeAmpStatus(f, *p::findMessage(f.id), ad), DecodeStatus::kOk);
  EXPECT_EQ(ad.statusword, 0x0027);
  EXPECT_NEAR(ad.torque_nm, -123.45, 0.005);
  EXPECT_TRUE(ad.enabled());
  EXPECT_FALSE(ad.fault());
  EXPECT_EQ(ad.mode, 10);

  HandCommand hc;
  for (int i = 0; i < 6; ++i) hc.torques_nm[i] = 0.1 * i - 0.2;
  hc.enable = true;
  hc.sync_counter = 7;
  ASSERT_EQ(encodeHandCommand(hc, f), EncodeStatus::kOk);
  HandCommand hd;
  ASSERT_EQ(decodeHandCommand(f, hd), DecodeStatus::kOk);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(hd.torques_nm[i], hc.torques_nm[i], 0.0005);
  EXPECT_TRUE(hd.enable);
}

TEST(Codec, EncodeOutOfRangeLeavesFrameUnchanged) {
  Frame f;
  f.id = 0x123;
  f.data[0] = 0xAB;
  AmplifierCommand c;
  c.torque_nm = 400.0;  // beyond +-327.67 N m
  EXPECT_EQ(encodeAmpCommand(0, c, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.data[0], 0xAB);
  c.torque_nm = std::nan("");
  EXPECT_EQ(encodeAmpCommand(0, c, f), EncodeStatus::kOutOfRange);
  EncoderSample s;
  s.angle_rad = 13.0;  // beyond two turns
  EXPECT_EQ(encodeEncoder(0, s, true, f), EncodeStatus::kOutOfRange);
  s.angle_rad = 0;
  s.sync_counter = 0;  // SYNC counter runs 1..240
  EXPECT_EQ(encodeEncoder(0, s, true, f), EncodeStatus::kOutOfRange);
}

TEST(Codec, MalformedFramesAreRejectedAndOutputUntouched) {
  EncoderSample s;
  s.angle_rad = 0.5;
  s.sync_counter = 3;
  Frame good;
  ASSERT_EQ(encodeEncoder(1, s, true, good), EncodeStatus::kOk);
  const p::Message& m = *p::findMessage(good.id);
  EncoderSample out;
  out.angle_rad = 99.0;

  Frame f = good;
  f.len = 7;
  EXPECT_EQ(decodeEncoder(f, m, out), DecodeStatus::kWrongLength);
  f = good;
  f.flags = 0;
  EXPECT_EQ(decodeEncoder(f, m, out), DecodeStatus::kWrongFormat);
  f = good;
  f.id = 0x193;
  EXPECT_EQ(decodeEncoder(f, m, out), DecodeStatus::kWrongId);
  f = good;
  const std::int32_t far = 5 * 1048576;  // five turns: outside +-2 turns
  std::memcpy(f.data, &far, 4);
  EXPECT_EQ(decodeEncoder(f, m, out), DecodeStatus::kOutOfRange);
  f = good;
  f.data[7] = 0;  // SYNC counter 0 is not a valid counter
  EXPECT_EQ(decodeEncoder(f, m, out), DecodeStatus::kOutOfRange);
  ASSERT_EQ(encodeEncoder(1, s, false, f), EncodeStatus::kOk);
  EXPECT_EQ(decodeEncoder(f, m, out), DecodeStatus::kInvalid);
  EXPECT_EQ(out.angle_rad, 99.0);
  EXPECT_EQ(decodeEncoder(good, m, out), DecodeStatus::kOk);
}

TEST(Codec, ForceSaturationAndErrorFlag) {
  ForceRaw r;
  r.gauges[3] = 32767;
  r.saturation = 0x08;
  r.sync_counter = 1;
  Frame f;
  ASSERT_EQ(encodeForce(r, f), EncodeStatus::kOk);
  ForceRaw d;
  ASSERT_EQ(decodeForce(f, d), DecodeStatus::kOk);
  EXPECT_EQ(d.saturation, 0x08);
  EXPECT_EQ(d.gauges[3], 32767);
  r.error = true;
  ASSERT_EQ(encodeForce(r, f), EncodeStatus::kOk);
  EXPECT_EQ(decodeForce(f, d), DecodeStatus::kInvalid);
}

TEST(Codec, SyncCounterWrapsAt240AndEnableSequence) {
  EXPECT_EQ(nextSyncCounter(0), 1);
  EXPECT_EQ(nextSyncCounter(239), 240);
  EXPECT_EQ(nextSyncCounter(240), 1);
  EXPECT_EQ(enableControlword(0x0040), p::kCwShutdown);
  EXPECT_EQ(enableControlword(0x0021), p::kCwSwitchOn);
  EXPECT_EQ(enableControlword(0x0023), p::kCwEnableOperation);
  EXPECT_EQ(enableControlword(0x0008), p::kCwDisableVoltage);
}

TEST(Codec, DecoderGivenAnotherMessagesEntryRejectsIt) {
  // A decoder handed a table entry of another kind returns a clear status, not an assert (a
  // case the fuzzer finds).
  Frame f;
  ASSERT_EQ(encodeSync(5, f), EncodeStatus::kOk);
  const p::Message& sync = *p::findMessage(p::kSyncId);
  Emcy e;
  EncoderSample s;
  EXPECT_EQ(decodeEmcy(f, sync, e), DecodeStatus::kWrongId);
  EXPECT_EQ(decodeEncoder(f, sync, s), DecodeStatus::kWrongId);
}

// findMessage's index table gives what a search of kMessages gives, for every identifier.
TEST(Protocol, FindMessageAgreesWithASearch) {
  for (std::uint32_t id = 0; id < 0x900u; ++id) {
    const p::Message* want = nullptr;
    for (const p::Message& m : p::kMessages) {
      if (m.id == id) {
        want = &m;
        break;
      }
    }
    ASSERT_EQ(p::findMessage(id), want) << id;
  }
  EXPECT_EQ(p::findMessage(0xFFFFFFFFu), nullptr);
}

// extractRaw / insertRaw work a byte at a time: they must agree bit for bit with the plain
// definition (bit i of the value is payload bit start_bit + i) for every placement and length.
TEST(RawBits, ByteWiseAccessAgreesWithBitByBit) {
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  auto next = [&seed]() {
    seed ^= seed << 13;
    seed ^= seed >> 7;
    seed ^= seed << 17;
    return seed;
  };
  for (std::uint16_t start = 0; start < 72; ++start) {
    for (std::uint8_t len = 1; len <= 64; ++len) {
      const p::Signal s{"x", start, len, false, 1.0, 0.0, 0.0, 1.0, ""};
      std::uint8_t data[kMaxFdLen];
      for (auto& b : data) b = static_cast<std::uint8_t>(next());
      std::uint64_t want = 0;
      for (std::uint32_t i = 0; i < len; ++i) {
        const std::uint32_t bit = start + i;
        if ((data[bit / 8] >> (bit % 8)) & 1u) want |= std::uint64_t{1} << i;
      }
      ASSERT_EQ(extractRaw(data, s), want) << start << " " << int(len);
      const std::uint64_t v = next();
      std::uint8_t ref[kMaxFdLen];
      std::memcpy(ref, data, sizeof data);
      for (std::uint32_t i = 0; i < len; ++i) {
        const std::uint32_t bit = start + i;
        const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
        ref[bit / 8] = ((v >> i) & 1u) ? static_cast<std::uint8_t>(ref[bit / 8] | mask)
                                       : static_cast<std::uint8_t>(ref[bit / 8] & ~mask);
      }
      insertRaw(data, s, v);
      ASSERT_EQ(0, std::memcmp(data, ref, sizeof data)) << start << " " << int(len);
    }
  }
}
