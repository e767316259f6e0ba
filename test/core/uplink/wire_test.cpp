// Wire codec: frames, MAC, replay window, payload layouts, and that every malformed, truncated,
// forged, replayed or out-of-window datagram is rejected with its own reason.
#include <gtest/gtest.h>
#include <sodium.h>

#include <cstring>
#include <vector>

#include "core/uplink/messages.hpp"
#include "core/uplink/wire.hpp"
#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::asMessage;
using testing::fixedKey;

std::vector<std::uint8_t> frame(const Header& h, const std::uint8_t* payload, const MacPort& mac) {
  std::vector<std::uint8_t> out(kMaxFrame);
  const std::size_t n = encodeFrame(h, payload, mac, out.data(), out.size());
  out.resize(n);
  return out;
}

Header statusHeader(std::uint64_t packet) {
  Header h;
  h.type = MsgType::kStatusRequest;
  h.src = kStation1;
  h.dst = kRemote;
  h.payload_len = kSimpleCommandSize;
  h.packet = packet;
  h.seq = 1;
  return h;
}

class WireTest : public ::testing::Test {
 protected:
  SodiumMac mac{fixedKey(1)};
  SodiumMac other{fixedKey(9)};
  std::uint8_t payload[kSimpleCommandSize] = {7, 0, 0, 0, 0};
  ReplayWindow rw;
  Message m;
  std::uint64_t epoch = 0;
  DecodeStatus dec(const std::vector<std::uint8_t>& f) {
    return decodeFrame(f.data(), f.size(), kRemote, kStation1, mac, epoch, rw, m);
  }
};

TEST_F(WireTest, HeaderLayoutIsLittleEndianAndRoundTrips) {
  Header h = statusHeader(0x0102030405060708ull);
  h.epoch = 0xE8E7E6E5E4E3E2E1ull;
  h.ack = 0xA1A2A3A4u;
  h.sack = 0x5u;
  const auto f = frame(h, payload, mac);
  ASSERT_EQ(f.size(), kHeaderSize + kSimpleCommandSize + kMacSize);
  EXPECT_EQ(f[0], 'G');
  EXPECT_EQ(f[1], 'U');
  EXPECT_EQ(f[2], kVersion);
  EXPECT_EQ(f[3], 5);  // kStatusRequest
  EXPECT_EQ(f[4], kStation1);
  EXPECT_EQ(f[5], kRemote);
  EXPECT_EQ(f[6], kSimpleCommandSize);
  EXPECT_EQ(f[7], 0);
  EXPECT_EQ(f[8], 0x08);  // packet number, least significant byte first
  EXPECT_EQ(f[15], 0x01);
  EXPECT_EQ(f[16], 1);  // seq
  EXPECT_EQ(f[20], 0xA4);
  EXPECT_EQ(f[24], 0x05);
  EXPECT_EQ(f[28], 0xE1);  // epoch, least significant byte first
  EXPECT_EQ(f[35], 0xE8);
  EXPECT_EQ(f[36], 7);  // payload
  epoch = h.epoch;
  ASSERT_EQ(dec(f), DecodeStatus::kOk);
  EXPECT_EQ(m.header.packet, h.packet);
  EXPECT_EQ(m.header.ack, h.ack);
  EXPECT_EQ(m.header.sack, h.sack);
  EXPECT_EQ(m.header.epoch, h.epoch);
  EXPECT_EQ(m.header.seq, 1u);
  EXPECT_EQ(m.payload[0], 7);
}

TEST_F(WireTest, AnAuthenticFrameOfAnotherEpochIsStaleAndMovesNothing) {
  Header h = statusHeader(7);
  h.epoch = 41;
  const auto f = frame(h, payload, mac);
  epoch = 42;
  EXPECT_EQ(dec(f), DecodeStatus::kStaleEpoch);
  EXPECT_EQ(m.header.packet, 7u) << "the header is reported (for the challenge)";
  EXPECT_EQ(rw.highest(), 0u) << "the replay window did not move";
  auto g = f;
  g[28] ^= 3;  // the epoch is under the MAC: 41 -> 42 is a forgery
  EXPECT_EQ(dec(g), DecodeStatus::kBadMac);
  epoch = 41;
  EXPECT_EQ(dec(f), DecodeStatus::kOk);
}

TEST_F(WireTest, MacIsHmacSha512_256OfHeaderAndPayload) {
  const auto f = frame(statusHeader(1), payload, mac);
  std::uint8_t expect[kMacSize];
  crypto_auth(expect, f.data(), kHeaderSize + kSimpleCommandSize, fixedKey(1).data());
  EXPECT_EQ(0, std::memcmp(expect, f.data() + kHeaderSize + kSimpleCommandSize, kMacSize));
}

TEST_F(WireTest, EveryTruncationIsRejected) {
  const auto f = frame(statusHeader(1), payload, mac);
  for (std::size_t n = 0; n < f.size(); ++n) {
    std::vector<std::uint8_t> t(f.begin(), f.begin() + static_cast<long>(n));
    const DecodeStatus s = dec(t);
    EXPECT_TRUE(s == DecodeStatus::kTooShort || s == DecodeStatus::kLengthMismatch) << n;
  }
  EXPECT_EQ(rw.highest(), 0u) << "a rejected frame must not move the replay window";
  EXPECT_EQ(dec(f), DecodeStatus::kOk);
}

TEST_F(WireTest, EveryBitFlipIsRejected) {
  const auto f = frame(statusHeader(1), payload, mac);
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (int b = 0; b < 8; ++b) {
      auto g = f;
      g[i] ^= static_cast<std::uint8_t>(1u << b);
      const DecodeStatus s = dec(g);
      EXPECT_NE(s, DecodeStatus::kOk) << "byte " << i << " bit " << b;
    }
  }
  EXPECT_EQ(rw.highest(), 0u);
}

TEST_F(WireTest, ReasonsAreSpecific) {
  const auto good = frame(statusHeader(1), payload, mac);
  auto g = good;
  g[0] = 'X';
  EXPECT_EQ(dec(g), DecodeStatus::kBadMagic);
  g = good;
  g[2] = 1;  // the version without the epoch
  EXPECT_EQ(dec(g), DecodeStatus::kBadVersion);
  g = good;
  g.push_back(0);
  EXPECT_EQ(dec(g), DecodeStatus::kLengthMismatch);
  EXPECT_EQ(dec(std::vector<std::uint8_t>(kMaxFrame + 1, 0)), DecodeStatus::kTooLong);
  EXPECT_EQ(dec(frame(statusHeader(1), payload, other)), DecodeStatus::kBadMac);  // forged
  g = good;
  g[kHeaderSize] ^= 1;  // corrupt payload
  EXPECT_EQ(dec(g), DecodeStatus::kBadMac);
  // Authentic but semantically wrong frames (signed with the right key).
  Header h = statusHeader(1);
  h.src = kStation2;
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kUnknownSource);
  h = statusHeader(1);
  h.type = static_cast<MsgType>(99);
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kBadType);
  h = statusHeader(1);
  h.type = MsgType::kResult;  // only the remote sends results
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kWrongDirection);
  h = statusHeader(1);
  h.dst = kStation2;
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kWrongDestination);
  h = statusHeader(1);
  h.seq = 0;
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kBadSeq);
  h = statusHeader(1);
  h.type = MsgType::kHeartbeat;  // unreliable: seq must be 0 ...
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kBadSeq);
  h.seq = 0;  // ... and a heartbeat has no payload
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kBadPayload);
  h = statusHeader(0);
  EXPECT_EQ(dec(frame(h, payload, mac)), DecodeStatus::kZeroPacket);
  EXPECT_EQ(rw.highest(), 0u);
  EXPECT_EQ(dec(good), DecodeStatus::kOk);
  EXPECT_EQ(dec(good), DecodeStatus::kReplayed);
}

TEST(ReplayWindowTest, SlidingBitmap) {
  ReplayWindow w;
  EXPECT_EQ(w.check(0), DecodeStatus::kZeroPacket);
  for (std::uint64_t p : {5u, 3u, 4u, 1u}) {
    ASSERT_EQ(w.check(p), DecodeStatus::kOk) << p;
    w.mark(p);
  }
  for (std::uint64_t p : {5u, 3u, 4u, 1u}) EXPECT_EQ(w.check(p), DecodeStatus::kReplayed) << p;
  EXPECT_EQ(w.check(2), DecodeStatus::kOk);  // reordered, never seen
  w.mark(100);
  EXPECT_EQ(w.check(2), DecodeStatus::kTooOld);
  EXPECT_EQ(w.check(36), DecodeStatus::kTooOld);  // 100 - 64
  EXPECT_EQ(w.check(37), DecodeStatus::kOk);
  w.mark(37);
  EXPECT_EQ(w.check(37), DecodeStatus::kReplayed);
  w.mark(101);  // 101 - 37 = 64: 37 slides out of the window
  EXPECT_EQ(w.check(37), DecodeStatus::kTooOld);
  EXPECT_EQ(w.check(100), DecodeStatus::kReplayed);
  w.mark(1000);  // jump beyond the window clears it
  EXPECT_EQ(w.check(999), DecodeStatus::kOk);
  EXPECT_EQ(w.check(1000), DecodeStatus::kReplayed);
}

GcmscParams distinctiveParams() {
  // Every field different from its default, so a swapped or dropped field shows.
  GcmscParams p;
  double v = 0.125;
  auto next = [&v] { return v += 0.0625; };
  auto tr = [&] {
    Transform t = Transform::Identity();
    t.linear() = Eigen::AngleAxisd(next(), Vec3(1, 2, 3).normalized()).toRotationMatrix();
    t.translation() = Vec3(next(), next(), next());
    return t;
  };
  auto v6 = [&] {
    Vec6 x;
    for (int i = 0; i < 6; ++i) x(i) = next();
    return x;
  };
  p.system.trBase = tr();
  p.system.cartesianPeriod = 0.002;
  p.system.trTool = tr();
  p.system.trSensor = tr();
  p.system.maxSensorAge = next();
  p.trajectory.trNom = tr();
  p.trajectory.trTnDest = tr();
  p.trajectory.destIsRelative = false;
  p.trajectory.timeVelSel = TimeVelSel::kVelocity;
  p.trajectory.timeVelVal = next();
  p.trajectory.timeVelAngVal = next();
  p.trajectory.accTime = next();
  p.fusion = FusionParams{false, true, true, false, true, true};
  p.force.massProp.mass = 4.87;
  p.force.massProp.com = Vec3(-0.0903, -0.0045, 0.3366);
  p.force.trSense = tr();
  p.force.trForce = tr();
  p.force.deadZone = v6();
  p.force.selVectFc = {true, true, false, false, true, true};
  p.force.forceSetpoints = v6();
  p.force.forceGains = v6();
  p.force.maxForceVel = v6();
  p.dither.trDither = tr();
  p.dither.ditherMag = v6();
  p.dither.ditherPeriod = v6();
  p.dither.ditherWave = DitherWave::kSquare;
  p.teleop.teleMode = TeleMode::kCamera;
  p.teleop.trTeleop = tr();
  p.teleop.trCamera = tr();
  p.teleop.selVectTp = {false, true, false, true, false, true};
  p.teleop.teleGains = v6();
  p.teleop.maxTelVel = v6();
  p.teleop.forceReflection = true;
  p.teleop.reflectGains = v6();
  p.teleop.maxReflectTorque = v6();
  p.jointSensor.jointSensorGain = v6();
  p.jointSensor.jointSensorZone = v6();
  p.jointSensor.maxJointSensorVel = v6();
  p.jointSensor.singularities = false;
  p.springs.selVectSp = {true, false, true, false, true, false};
  p.springs.springGains = Vec4(0.007, 0.006, 0.005, 0.015);
  p.springs.maxSpringVel = Vec4(next(), next(), next(), next());
  auto& m = p.monitor;
  m.posMonitor = true;
  m.posThreshold = 0.16;
  m.orientMonitor = true;
  m.orientThreshold = 1.5707963267948966;
  m.forceMonitor = true;
  m.forceThreshold = next();
  m.torqueMonitor = true;
  m.torqueThreshold = next();
  m.jSafetyMonitor = true;
  m.jSafetyLimit = v6();
  m.select = 0xA5;
  m.endTime = next();
  m.testTime = 1.4;
  m.endTransErr = next();
  m.endAngErr = next();
  m.endTransVel = next();
  m.endAngVel = next();
  m.endForceErr = next();
  m.endTorqueErr = next();
  m.endForceVel = next();
  m.endTorqueVel = next();
  return p;
}

bool sameTransform(const Transform& a, const Transform& b) {
  return (a.matrix().array() == b.matrix().array()).all();
}

TEST(ParamsCodecTest, RoundTripIsBitExact) {
  const GcmscParams p = distinctiveParams();
  std::vector<std::uint8_t> buf(kParamsWireSize + 10);
  ASSERT_EQ(encodeParams(p, buf.data(), buf.size()), kParamsWireSize);
  EXPECT_EQ(encodeParams(p, buf.data(), kParamsWireSize - 1), 0u) << "short buffer";
  ByteReader r(buf.data(), kParamsWireSize);
  GcmscParams q;
  ASSERT_TRUE(decodeParams(r, q));
  EXPECT_TRUE(r.atEnd());
  std::vector<std::uint8_t> again(kParamsWireSize);
  ASSERT_EQ(encodeParams(q, again.data(), again.size()), kParamsWireSize);
  EXPECT_EQ(0, std::memcmp(buf.data(), again.data(), kParamsWireSize));
  // Spot checks by field (the re-encoding alone would not notice a symmetric swap).
  EXPECT_TRUE(sameTransform(q.system.trBase, p.system.trBase));
  EXPECT_TRUE(sameTransform(q.teleop.trCamera, p.teleop.trCamera));
  EXPECT_EQ(q.system.cartesianPeriod, 0.002);
  EXPECT_EQ(q.force.massProp.mass, 4.87);
  EXPECT_EQ(q.force.massProp.com, p.force.massProp.com);
  EXPECT_EQ(q.force.forceGains, p.force.forceGains);
  EXPECT_EQ(q.force.selVectFc, p.force.selVectFc);
  EXPECT_EQ(q.teleop.selVectTp, p.teleop.selVectTp);
  EXPECT_EQ(q.springs.springGains, p.springs.springGains);
  EXPECT_EQ(q.trajectory.timeVelSel, TimeVelSel::kVelocity);
  EXPECT_EQ(q.dither.ditherWave, DitherWave::kSquare);
  EXPECT_EQ(q.teleop.teleMode, TeleMode::kCamera);
  EXPECT_FALSE(q.fusion.trajectory);
  EXPECT_TRUE(q.fusion.springs);
  EXPECT_FALSE(q.jointSensor.singularities);
  EXPECT_EQ(q.monitor.select, 0xA5);
  EXPECT_EQ(q.monitor.testTime, 1.4);
  EXPECT_EQ(q.monitor.endTorqueVel, p.monitor.endTorqueVel);
  EXPECT_EQ(q.monitor.jSafetyLimit, p.monitor.jSafetyLimit);
}

TEST(ParamsCodecTest, LayoutIsFieldByFieldLittleEndian) {
  GcmscParams p;
  p.system.trBase.translation() = Vec3(1.0, 2.0, 3.0);
  std::vector<std::uint8_t> buf(kParamsWireSize);
  ASSERT_EQ(encodeParams(p, buf.data(), buf.size()), kParamsWireSize);
  // trBase: 9 rotation values (identity, column-major) then x, y, z.
  ByteReader r(buf.data(), buf.size());
  for (int i = 0; i < 9; ++i) EXPECT_EQ(r.f64(), (i % 4 == 0) ? 1.0 : 0.0) << i;
  EXPECT_EQ(r.f64(), 1.0);
  EXPECT_EQ(r.f64(), 2.0);
  EXPECT_EQ(r.f64(), 3.0);
  EXPECT_EQ(r.f64(), p.system.cartesianPeriod);
  // 1.0 as binary64 little-endian: 00 00 00 00 00 00 f0 3f
  EXPECT_EQ(buf[9 * 8 + 7], 0x3f);
  EXPECT_EQ(buf[9 * 8 + 6], 0xf0);
}

TEST(MessagesTest, CommandRoundTripAndStrictness) {
  PrimitiveCommand c;
  c.command_id = 42;
  c.accept_mask = resultBit(GcmscResult::kPosThreshold);
  c.params = distinctiveParams();
  std::vector<std::uint8_t> b(kMaxPayload);
  const std::size_t n = encode(c, b.data(), b.size());
  ASSERT_EQ(n, kPrimitiveCommandSize);
  PrimitiveCommand d;
  ASSERT_TRUE(decode(asMessage(MsgType::kQueue, b.data(), n), d));
  EXPECT_EQ(d.command_id, 42u);
  EXPECT_EQ(d.accept_mask, c.accept_mask);
  EXPECT_EQ(d.params.monitor.posThreshold, 0.16);
  EXPECT_FALSE(decode(asMessage(MsgType::kQueue, b.data(), n - 1), d)) << "short";
  EXPECT_FALSE(decode(asMessage(MsgType::kStop, b.data(), n), d)) << "wrong type";
  // A bool that is neither 0 nor 1: destIsRelative is at 8 + 3*96 + 8 + 8 + 2*96.
  const std::size_t dest_is_rel = 8 + 3 * 96 + 16 + 2 * 96;
  auto bad = b;
  ASSERT_LE(bad[dest_is_rel], 1);
  bad[dest_is_rel] = 2;
  EXPECT_FALSE(decode(asMessage(MsgType::kQueue, bad.data(), n), d));
  // Reserved accept-mask bits.
  bad = b;
  bad[7] = 0x80;
  EXPECT_FALSE(decode(asMessage(MsgType::kQueue, bad.data(), n), d));
  EXPECT_EQ(d.command_id, 42u) << "a failed decode leaves the output untouched";
}

TEST(MessagesTest, SelectionReservedBitsRejected) {
  GcmscParams p;
  std::vector<std::uint8_t> b(kParamsWireSize);
  ASSERT_EQ(encodeParams(p, b.data(), b.size()), kParamsWireSize);
  // selVectFc follows system (304), trajectory (218), fusion (6), mass+com (32), 2 transforms,
  // deadZone.
  const std::size_t sel = 304 + 218 + 6 + 32 + 192 + 48;
  b[sel] = 0x40;
  ByteReader r(b.data(), b.size());
  GcmscParams q;
  EXPECT_FALSE(decodeParams(r, q));
}

TEST(MessagesTest, RemoteMessagesRoundTrip) {
  std::vector<std::uint8_t> b(kMaxPayload);
  CommandReply cr;
  cr.command_id = 7;
  cr.command = MsgType::kQueue;
  cr.code = ReplyCode::kInvalidParameters;
  cr.error = ValidationError{ParamField::kForceGains, ParamReason::kNegative, 3};
  cr.queue_depth = 4;
  std::size_t n = encode(cr, b.data(), b.size());
  ASSERT_EQ(n, kCommandReplySize);
  CommandReply cr2;
  ASSERT_TRUE(decode(asMessage(MsgType::kCommandReply, b.data(), n), cr2));
  EXPECT_EQ(cr2.code, ReplyCode::kInvalidParameters);
  EXPECT_EQ(cr2.error.field, ParamField::kForceGains);
  EXPECT_EQ(cr2.error.index, 3);
  b[5] = static_cast<std::uint8_t>(ReplyCode::kCount);
  EXPECT_FALSE(decode(asMessage(MsgType::kCommandReply, b.data(), n), cr2));

  ResultReport rr;
  rr.command_id = 9;
  rr.result = GcmscResult::kLinkLoss;
  rr.status.q(2) = -1.25;
  rr.status.contact_force(5) = 6.0;
  rr.status.cycle = 1234;
  n = encode(rr, b.data(), b.size());
  ASSERT_EQ(n, kResultReportSize);
  ResultReport rr2;
  ASSERT_TRUE(decode(asMessage(MsgType::kResult, b.data(), n), rr2));
  EXPECT_EQ(rr2.result, GcmscResult::kLinkLoss);
  EXPECT_EQ(rr2.status.q(2), -1.25);
  EXPECT_EQ(rr2.status.contact_force(5), 6.0);
  EXPECT_EQ(rr2.status.cycle, 1234u);
  b[5] = 200;  // result code out of range
  EXPECT_FALSE(decode(asMessage(MsgType::kResult, b.data(), n), rr2));

  StatusReport sr;
  sr.command_id = 3;
  sr.state = RemoteState::kHolding;
  sr.authority = 2;
  sr.links_alive = 3;
  sr.status.nearest_monitor = GcmscMonitor::kForceThreshold;
  sr.status.nearest_ratio = 0.5;
  n = encode(sr, b.data(), b.size());
  ASSERT_EQ(n, kStatusReportSize);
  StatusReport sr2;
  ASSERT_TRUE(decode(asMessage(MsgType::kStatus, b.data(), n), sr2));
  EXPECT_EQ(sr2.state, RemoteState::kHolding);
  EXPECT_EQ(sr2.status.nearest_monitor, GcmscMonitor::kForceThreshold);
  b[7] = 4;  // links_alive bit for a third station
  EXPECT_FALSE(decode(asMessage(MsgType::kStatus, b.data(), n), sr2));

  AuthorityNotice a{2, AuthorityEvent::kHandedOver, 1};
  n = encode(a, b.data(), b.size());
  AuthorityNotice a2;
  ASSERT_TRUE(decode(asMessage(MsgType::kAuthority, b.data(), n), a2));
  EXPECT_EQ(a2.holder, 2);
  EXPECT_EQ(a2.event, AuthorityEvent::kHandedOver);
  b[0] = 3;
  EXPECT_FALSE(decode(asMessage(MsgType::kAuthority, b.data(), n), a2));

  SimpleCommand s{5, 2};
  n = encode(s, b.data(), b.size());
  SimpleCommand s2;
  EXPECT_TRUE(decode(asMessage(MsgType::kAuthorityRelease, b.data(), n), s2));
  EXPECT_FALSE(decode(asMessage(MsgType::kStop, b.data(), n), s2)) << "handover only on release";
}

}  // namespace
}  // namespace gcmsc::uplink
