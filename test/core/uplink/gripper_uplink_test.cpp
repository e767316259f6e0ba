// The gripper command over the uplink: kGripper / kGripperResult encode and decode exactly,
// malformed payloads are refused, and the remote site lets only the authority holder command
// the gripper, refuses a bad order with the field's reply code before anything moves, reports
// the result to the stations, holds on an unaccepted result and orders primitives after it.
#include <gtest/gtest.h>

#include <cstring>

#include "test/core/uplink/test_support.hpp"

namespace gcmsc::uplink {
namespace {

using testing::asMessage;
using testing::SimNet;
using testing::taggedCommand;

GripperOrder closeOrder(std::uint32_t id) {
  GripperOrder g;
  g.command_id = id;
  g.accept_mask = gripperResultBit(GripperResultCode::kClosedOnObject);
  g.op = GripperOp::kClose;
  g.force_limit_n = 20.0;
  g.speed_m_s = 0.02;
  g.timeout_s = 2.0;
  return g;
}

bool lastReply(const SimNet& net, int station, std::uint32_t id) {
  const auto& r = net.log[station].replies;
  return !r.empty() && r.back().command_id == id;
}

TEST(GripperMessages, OrderAndReportRoundTrip) {
  std::uint8_t b[64];
  GripperOrder g = closeOrder(77);
  g.op = GripperOp::kMoveTo;
  g.width_m = 0.042;
  ASSERT_EQ(encode(g, b, sizeof b), kGripperOrderSize);
  GripperOrder d;
  ASSERT_TRUE(decode(asMessage(MsgType::kGripper, b, kGripperOrderSize), d));
  EXPECT_EQ(d.command_id, 77u);
  EXPECT_EQ(d.accept_mask, g.accept_mask);
  EXPECT_EQ(d.op, GripperOp::kMoveTo);
  EXPECT_DOUBLE_EQ(d.width_m, 0.042);
  EXPECT_DOUBLE_EQ(d.force_limit_n, 20.0);
  EXPECT_DOUBLE_EQ(d.speed_m_s, 0.02);
  EXPECT_DOUBLE_EQ(d.timeout_s, 2.0);

  GripperReport r;
  r.command_id = 9;
  r.result = GripperResultCode::kFault;
  r.faults = 0x5;
  r.width_m = 0.03;
  r.force_n = 12.5;
  r.elapsed_s = 1.25;
  ASSERT_EQ(encode(r, b, sizeof b), kGripperReportSize);
  GripperReport e;
  ASSERT_TRUE(decode(asMessage(MsgType::kGripperResult, b, kGripperReportSize), e));
  EXPECT_EQ(e.command_id, 9u);
  EXPECT_EQ(e.result, GripperResultCode::kFault);
  EXPECT_EQ(e.faults, 0x5u);
  EXPECT_DOUBLE_EQ(e.width_m, 0.03);
  EXPECT_DOUBLE_EQ(e.force_n, 12.5);
  EXPECT_DOUBLE_EQ(e.elapsed_s, 1.25);
  EXPECT_STREQ(toString(GripperResultCode::kTimeout), "gripper_timeout");
  EXPECT_STREQ(toString(MsgType::kGripper), "gripper");
  EXPECT_TRUE(stationToRemote(MsgType::kGripper));
  EXPECT_FALSE(stationToRemote(MsgType::kGripperResult));
  EXPECT_TRUE(remoteToStation(MsgType::kGripperResult));
}

TEST(GripperMessages, MalformedPayloadsAreRefused) {
  std::uint8_t b[64];
  const GripperOrder g = closeOrder(1);
  ASSERT_EQ(encode(g, b, sizeof b), kGripperOrderSize);
  GripperOrder d;
  d.command_id = 1234;
  // Wrong length, wrong type, an unknown op, an accept bit that is not an end result.
  EXPECT_FALSE(decode(asMessage(MsgType::kGripper, b, kGripperOrderSize - 1), d));
  EXPECT_FALSE(decode(asMessage(MsgType::kStart, b, kGripperOrderSize), d));
  std::uint8_t bad[64];
  std::memcpy(bad, b, sizeof b);
  bad[8] = 3;  // op
  EXPECT_FALSE(decode(asMessage(MsgType::kGripper, bad, kGripperOrderSize), d));
  std::memcpy(bad, b, sizeof b);
  bad[4] = static_cast<std::uint8_t>(gripperResultBit(GripperResultCode::kRunning));
  EXPECT_FALSE(decode(asMessage(MsgType::kGripper, bad, kGripperOrderSize), d));
  std::memcpy(bad, b, sizeof b);
  bad[5] = 0x02;  // bit 9: above kAborted
  EXPECT_FALSE(decode(asMessage(MsgType::kGripper, bad, kGripperOrderSize), d));
  EXPECT_EQ(d.command_id, 1234u) << "a refused decode changes nothing";
  GripperReport r;
  ASSERT_EQ(encode(r, b, sizeof b), kGripperReportSize);
  b[4] = 9;  // result beyond kAborted
  EXPECT_FALSE(decode(asMessage(MsgType::kGripperResult, b, kGripperReportSize), r));
}

TEST(GripperRemote, OnlyTheHolderCommandsAndBadOrdersNameTheirField) {
  SimNet net(linkemu::LinkEmuConfig{});
  // No gripper fitted: refused.
  ASSERT_TRUE(net.grant(0));
  ASSERT_EQ(net.st1->sendGripper(closeOrder(3), net.now, net.stationPort(0)), SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return lastReply(net, 0, 3); }, 5));
  EXPECT_EQ(net.log[0].replies.back().code, ReplyCode::kNoGripper);
  EXPECT_EQ(net.log[0].replies.back().command, MsgType::kGripper);

  net.remote->setGripper(&net.gripper);
  // Station 2 does not hold authority.
  ASSERT_EQ(net.st2->sendGripper(closeOrder(4), net.now, net.stationPort(1)), SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return !net.log[1].replies.empty(); }, 5));
  EXPECT_EQ(net.log[1].replies.back().code, ReplyCode::kNoAuthority);

  struct Bad {
    void (*edit)(GripperOrder&);
    ReplyCode code;
  };
  const Bad bad[] = {
      {[](GripperOrder& g) { g.width_m = 0.5; }, ReplyCode::kBadGripperWidth},
      {[](GripperOrder& g) { g.force_limit_n = 0; }, ReplyCode::kBadGripperForceLimit},
      {[](GripperOrder& g) { g.speed_m_s = -1; }, ReplyCode::kBadGripperSpeed},
      {[](GripperOrder& g) { g.timeout_s = 0; }, ReplyCode::kBadGripperTimeout},
  };
  std::uint32_t id = 10;
  for (const Bad& b : bad) {
    GripperOrder g = closeOrder(id);
    b.edit(g);
    ASSERT_EQ(net.st1->sendGripper(g, net.now, net.stationPort(0)), SendStatus::kOk);
    ASSERT_TRUE(net.runUntil([&] { return lastReply(net, 0, id); }, 5));
    EXPECT_EQ(net.log[0].replies.back().code, b.code) << id;
    ++id;
  }
  net.run(1);
  EXPECT_TRUE(net.gripper.started.empty()) << "nothing moved";
  EXPECT_TRUE(net.log[0].gripper.empty());
  EXPECT_EQ(net.remote->state(), RemoteState::kIdle);
}

TEST(GripperRemote, ResultComesBackAndPrimitivesQueuedBehindItRunAfter) {
  SimNet net(linkemu::LinkEmuConfig{});
  net.remote->setGripper(&net.gripper);
  ASSERT_TRUE(net.grant(0));
  ASSERT_TRUE(net.grant(1) == false);  // station 2 is refused; it still hears the results
  ASSERT_EQ(net.st1->sendGripper(closeOrder(20), net.now, net.stationPort(0)), SendStatus::kOk);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kQueue, taggedCommand(21, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.gripper.running(); }, 5));
  EXPECT_EQ(net.remote->state(), RemoteState::kRunning);
  EXPECT_EQ(net.remote->currentCommand(), 20u);
  // A start while the gripper runs is busy; the queued primitive waits for the gripper.
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kStart, taggedCommand(22, 2), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return lastReply(net, 0, 22); }, 5));
  EXPECT_EQ(net.log[0].replies.back().code, ReplyCode::kBusy);
  EXPECT_TRUE(net.host.started.empty());
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 1; }, 10));
  ASSERT_EQ(net.log[0].gripper.size(), 1u);
  const GripperReport& g = net.log[0].gripper[0];
  EXPECT_EQ(g.command_id, 20u);
  EXPECT_EQ(g.result, GripperResultCode::kClosedOnObject);
  EXPECT_DOUBLE_EQ(g.force_n, 20.0);
  EXPECT_NEAR(g.elapsed_s, 1.0, 0.02);
  ASSERT_EQ(net.log[1].gripper.size(), 1u) << "both stations hear the result";
  EXPECT_EQ(net.log[0].results[0].command_id, 21u);
  EXPECT_EQ(net.host.started.size(), 1u);
  EXPECT_EQ(net.remote->counters().gripper_results, 1u);
}

TEST(GripperRemote, UnacceptedResultFlushesAndHoldsStopAbortsTheGripper) {
  SimNet net(linkemu::LinkEmuConfig{});
  net.remote->setGripper(&net.gripper);
  ASSERT_TRUE(net.grant(0));
  net.gripper.end = GripperResultCode::kClosedEmpty;  // nothing between the fingers
  ASSERT_EQ(net.st1->sendGripper(closeOrder(30), net.now, net.stationPort(0)), SendStatus::kOk);
  ASSERT_EQ(
      net.st1->sendPrimitive(MsgType::kQueue, taggedCommand(31, 1), net.now, net.stationPort(0)),
      SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].results.size() == 1; }, 10));
  EXPECT_EQ(net.log[0].gripper.at(0).result, GripperResultCode::kClosedEmpty);
  EXPECT_EQ(net.log[0].results[0].command_id, 31u);
  EXPECT_EQ(net.log[0].results[0].kind, ResultKind::kFlushed);
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
  EXPECT_TRUE(net.host.started.empty());

  // A gripper command clears the hold like a start; a stop ends it with gripper_aborted.
  GripperOrder open = closeOrder(32);
  open.op = GripperOp::kOpen;
  open.force_limit_n = 0;
  open.timeout_s = 50;
  ASSERT_EQ(net.st1->sendGripper(open, net.now, net.stationPort(0)), SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.gripper.running(); }, 5));
  SimpleCommand stop{33, 0};
  ASSERT_EQ(net.st1->sendSimple(MsgType::kStop, stop, net.now, net.stationPort(0)),
            SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.log[0].gripper.size() == 2; }, 5));
  EXPECT_EQ(net.log[0].gripper[1].command_id, 32u);
  EXPECT_EQ(net.log[0].gripper[1].result, GripperResultCode::kAborted);
  EXPECT_FALSE(net.gripper.running());
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
}

TEST(GripperRemote, LinkLossAbortsARunningGripperCommand) {
  SimNet net(linkemu::LinkEmuConfig{});
  net.remote->setGripper(&net.gripper);
  ASSERT_TRUE(net.grant(0));
  GripperOrder g = closeOrder(40);
  g.timeout_s = 200;
  ASSERT_EQ(net.st1->sendGripper(g, net.now, net.stationPort(0)), SendStatus::kOk);
  ASSERT_TRUE(net.runUntil([&] { return net.gripper.running(); }, 5));
  net.mute[0] = true;
  ASSERT_TRUE(net.runUntil([&] { return !net.gripper.running(); }, 60));
  EXPECT_EQ(net.remote->counters().link_loss_stops, 1u);
  EXPECT_EQ(net.remote->authority(), 0);
  EXPECT_EQ(net.remote->state(), RemoteState::kHolding);
  EXPECT_EQ(net.remote->counters().gripper_results, 1u);
}

}  // namespace
}  // namespace gcmsc::uplink
