// A station that restarts during a sequence (docs/uplink.md, "A station restarted"): its new
// run's first frame ends the old session at the remote at once, the primitive the old session
// supervised stops with link_loss, nothing of the old session reaches the new one, the new run
// takes the session back (authority, a start with a command id the old one used), and frames of
// the old session replayed afterwards do nothing.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::SimNet;
using testing::taggedCommand;
using testing::tagOf;

bool hasReply(const SimNet& net, int i, std::uint32_t id, ReplyCode code) {
  for (const auto& r : net.log[i].replies)
    if (r.command_id == id && r.code == code) return true;
  return false;
}

struct Restarted {
  double stop_after = -1;  ///< [s] from the new run's first frame at the remote to the abort
  std::vector<std::vector<std::uint8_t>> old_frames;  ///< the old session's frames
};

// Station 1 holds authority and runs a 300 s primitive with one queued behind it; it dies (its
// last frames, a stop among them, captured but never delivered) and a new run starts gap
// packet numbers above the old one's next.
Restarted restartDuringPrimitive(SimNet& net, std::uint64_t gap) {
  Restarted out;
  EXPECT_TRUE(net.grant(0));
  PrimitiveCommand c = taggedCommand(1, 0);
  c.params.trajectory.timeVelVal = 300;
  EXPECT_EQ(net.st1->sendPrimitive(MsgType::kStart, c, net.now, net.stationPort(0)),
            SendStatus::kOk);
  EXPECT_EQ(
      net.st1->sendPrimitive(MsgType::kQueue, taggedCommand(2, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  EXPECT_TRUE(
      net.runUntil([&] { return net.host.running() && net.remote->queueDepth() == 1; }, 10));
  net.capture = true;
  net.run(0.5);
  net.mute[0] = true;  // the old run's last frames are lost with it
  EXPECT_EQ(net.st1->sendSimple(MsgType::kStop, SimpleCommand{3, 0}, net.now, net.stationPort(0)),
            SendStatus::kOk);
  net.run(0.2);
  net.capture = false;
  out.old_frames = net.captured[0];
  const std::uint64_t next = net.st1->link().nextPacket();
  net.st1 = std::make_unique<Station>(kStation1, net.mac1_, LinkConfig{}, next + gap);
  net.log[0] = testing::StationLog{};
  net.mute[0] = false;
  // The new run's first frame: its authority request (epoch 0, stale to the remote).
  EXPECT_EQ(net.st1->sendSimple(MsgType::kAuthorityRequest, SimpleCommand{1, 0}, net.now,
                                net.stationPort(0)),
            SendStatus::kOk);
  const double sent = net.now;
  double arrived = -1;
  while (net.host.running() && net.now < sent + 5) {
    net.step(0.01);
    if (arrived < 0 && net.remote->counters().station_restarts > 0) arrived = net.now;
  }
  if (arrived >= 0 && !net.host.running()) out.stop_after = net.now - arrived;
  return out;
}

TEST(StationRestartTest, TheOldSessionEndsAtOnceTheNewRunTakesTheSessionBack) {
  linkemu::LinkEmuConfig e;
  e.delay = 0.05;
  e.seed = 7;
  RemoteConfig rc;
  rc.link.link_timeout = 20.0;  // the stop must not wait for it
  SimNet net(e, rc);
  const Restarted r = restartDuringPrimitive(net, 10);
  // The stop: in the tick that follows the new run's first frame, with link_loss.
  ASSERT_GE(r.stop_after, 0) << "the primitive was not stopped within 5 s of the restart";
  EXPECT_LE(r.stop_after, 0.0 + 1e-9) << "stopped in a later tick";
  EXPECT_EQ(net.host.aborts, (std::vector<GcmscResult>{GcmscResult::kLinkLoss}));
  EXPECT_EQ(net.remote->counters().station_restarts, 1u);
  EXPECT_EQ(net.remote->counters().link_loss_stops, 1u);
  EXPECT_EQ(net.remote->queueDepth(), 0u) << "the queued step is flushed";
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
  // The new run takes authority back and starts command 1 again (the old run's id).
  ASSERT_TRUE(net.runUntil([&] { return hasReply(net, 0, 1, ReplyCode::kAuthorityGranted); }, 5));
  EXPECT_EQ(net.remote->authority(), kStation1);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(1, 5), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 1; }, 10));
  // Only the new command's result: the old session's link_loss and flushed results are not
  // the new run's.
  EXPECT_EQ(net.log[0].results[0].command_id, 1u);
  EXPECT_EQ(net.log[0].results[0].result, GcmscResult::kEndConditionsMet);
  ASSERT_EQ(net.host.started.size(), 2u);
  EXPECT_EQ(tagOf(net.host.started[1]), 5);
  EXPECT_EQ(net.remote->link(kStation1).counters().rx[DecodeStatus::kDuplicate], 0u);
  // The old session's frames replayed (the undelivered stop among them): nothing happens.
  const std::uint32_t cmds = net.remote->counters().commands;
  for (const auto& f : r.old_frames) {
    std::uint8_t src = 0;
    const DecodeStatus st = net.remote->onDatagram(f.data(), f.size(), net.now, src);
    EXPECT_TRUE(st == DecodeStatus::kReplayed || st == DecodeStatus::kTooOld) << toString(st);
    net.step(0.01);
  }
  net.run(1);
  EXPECT_EQ(net.remote->counters().commands, cmds);
  EXPECT_EQ(net.remote->counters().station_restarts, 1u) << "a replay is no restart";
  EXPECT_EQ(net.remote->authority(), kStation1);
  EXPECT_EQ(net.host.started.size(), 2u);
}

// The other station keeps its session and hears the stop; a station restart that supervised
// nothing (the monitor) changes nothing the remote does.
TEST(StationRestartTest, AMonitorRestartingStopsNothing) {
  linkemu::LinkEmuConfig e;
  e.delay = 0.05;
  e.seed = 9;
  SimNet net(e);
  ASSERT_TRUE(net.grant(0));
  ASSERT_EQ(net.st2->sendSimple(MsgType::kStatusRequest, SimpleCommand{7, 0}, net.now,
                                net.stationPort(1)),
            SendStatus::kOk);
  PrimitiveCommand c = taggedCommand(1, 0);
  c.params.trajectory.timeVelVal = 3;
  ASSERT_EQ(net.st1->sendPrimitive(MsgType::kStart, c, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.host.running(); }, 5));
  const std::uint64_t next = net.st2->link().nextPacket();
  net.st2 = std::make_unique<Station>(kStation2, net.mac2_, LinkConfig{}, next + 1000);
  ASSERT_EQ(net.st2->sendSimple(MsgType::kStatusRequest, SimpleCommand{8, 0}, net.now,
                                net.stationPort(1)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return !net.host.running(); }, 10));
  EXPECT_EQ(net.remote->counters().station_restarts, 1u);
  EXPECT_TRUE(net.host.aborts.empty());
  EXPECT_EQ(net.host.status().result, GcmscResult::kEndConditionsMet);
  EXPECT_EQ(net.remote->authority(), kStation1);
  ASSERT_TRUE(net.runUntil([&] { return hasReply(net, 1, 8, ReplyCode::kAccepted); }, 5));
}

}  // namespace
}  // namespace gcmsc::uplink
