// The simulated bus: arbitration, frame durations, latency, RX overflow, fault injection.
#include <gtest/gtest.h>

#include "drivers/can/frame_timing.hpp"
#include "host_sim/can/sim_bus.hpp"

using namespace gcmsc;
using gcmsc::hostsim::FaultKind;
using gcmsc::hostsim::FaultRule;
using gcmsc::hostsim::SimBus;

namespace {
constexpr can::timing::Bitrates kRates{1000000, 5000000};

can::Frame frame(std::uint32_t id, std::uint8_t len, bool fd) {
  can::Frame f;
  f.id = id;
  f.len = len;
  f.flags = fd ? static_cast<std::uint8_t>(can::kFlagFd | can::kFlagBrs) : std::uint8_t{0};
  f.data[0] = static_cast<std::uint8_t>(id);
  return f;
}
}  // namespace

TEST(FrameTiming, KnownWorstCases) {
  // Classical 8 bytes at 1 Mbit/s: 135 bits (Davis et al. 2007).
  EXPECT_EQ(can::timing::frameNs(8, false, false, kRates), 135000);
  EXPECT_EQ(can::timing::frameNs(0, false, false, kRates), 55000);
  // FD 8 bytes with BRS: 34 nominal bits + 113 data bits at 5 Mbit/s.
  EXPECT_EQ(can::timing::fdBits(8).nominal, 34u);
  EXPECT_EQ(can::timing::fdBits(8).data, 113u);
  EXPECT_EQ(can::timing::frameNs(8, true, true, kRates), 34000 + 22600);
  // CRC-21 above 16 bytes: 64 bytes data phase = 5 + 512 + (133 - 4) + 4 + 21 + 7.
  EXPECT_EQ(can::timing::fdBits(64).data, 678u);
  // Without BRS an FD frame is all nominal rate, and longer than with it.
  EXPECT_GT(can::timing::frameNs(8, true, false, kRates),
            can::timing::frameNs(8, true, true, kRates));
}

TEST(SimBus, LowestIdentifierWinsAndEveryoneElseReceives) {
  SimBus bus(0, kRates, true);
  ASSERT_EQ(bus.port(1).send(frame(0x300, 8, false)), can::SendStatus::kOk);
  ASSERT_EQ(bus.port(2).send(frame(0x100, 8, false)), can::SendStatus::kOk);
  ASSERT_EQ(bus.port(3).send(frame(0x200, 16, true)), can::SendStatus::kOk);
  bus.advanceTo(1000000);
  can::Frame f;
  std::uint32_t order[3] = {};
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(bus.port(0).receive(f), can::RecvStatus::kFrame);
    order[i] = f.id;
  }
  EXPECT_EQ(bus.port(0).receive(f), can::RecvStatus::kNoFrame);
  EXPECT_EQ(order[0], 0x100u);
  EXPECT_EQ(order[1], 0x200u);
  EXPECT_EQ(order[2], 0x300u);
  // Ends of frames: back to back from t = 0.
  const std::int64_t d1 = can::timing::frameNs(8, false, false, kRates);
  const std::int64_t d2 = can::timing::frameNs(16, true, true, kRates);
  const std::int64_t d3 = d1;
  EXPECT_EQ(f.timestamp_ns, d1 + d2 + d3);
  EXPECT_EQ(bus.stats().worst_latency_ns[0x300], d1 + d2 + d3);
  EXPECT_EQ(bus.stats().worst_latency_ns[0x100], d1);
  EXPECT_EQ(bus.stats().busy_ns, d1 + d2 + d3);
  // The sender does not receive its own frame.
  EXPECT_EQ(bus.port(2).counters().rx_frames, 0u);
  ASSERT_EQ(bus.port(2).receive(f), can::RecvStatus::kFrame);
  EXPECT_EQ(f.id, 0x200u);
}

TEST(SimBus, AcceptanceFilterQueuesOnlyItsIdentifiers) {
  SimBus bus(0, kRates, true);
  const std::uint32_t ids[2] = {0x080, 0x200};
  ASSERT_TRUE(bus.port(1).setAcceptance(ids, 2));
  EXPECT_FALSE(bus.port(1).setAcceptance(ids, hostsim::kSimMaxFilterIds + 1));  // unchanged
  EXPECT_FALSE(bus.port(1).setAcceptance(nullptr, 1));
  EXPECT_TRUE(bus.port(1).accepts(0x200));
  EXPECT_FALSE(bus.port(1).accepts(0x300));
  for (std::uint32_t id : {0x300u, 0x080u, 0x200u, 0x181u})
    ASSERT_EQ(bus.port(0).send(frame(id, 8, false)), can::SendStatus::kOk);
  bus.advanceTo(1000000);
  can::Frame f;
  ASSERT_EQ(bus.port(1).receive(f), can::RecvStatus::kFrame);
  EXPECT_EQ(f.id, 0x080u);
  ASSERT_EQ(bus.port(1).receive(f), can::RecvStatus::kFrame);
  EXPECT_EQ(f.id, 0x200u);
  EXPECT_EQ(bus.port(1).receive(f), can::RecvStatus::kNoFrame);
  EXPECT_EQ(bus.port(1).counters().rx_frames, 2u);
  EXPECT_EQ(bus.port(2).rxPending(), 4);               // no filter: every frame
  ASSERT_TRUE(bus.port(1).setAcceptance(nullptr, 0));  // off again
  EXPECT_TRUE(bus.port(1).accepts(0x300));
}

TEST(SimBus, FrameInProgressIsNotPreemptedByHigherPriority) {
  SimBus bus(0, kRates, false);
  ASSERT_EQ(bus.port(1).send(frame(0x700, 8, false)), can::SendStatus::kOk);
  bus.advanceTo(10000);  // 0x700 started at 0
  ASSERT_EQ(bus.port(2).send(frame(0x080, 0, false)), can::SendStatus::kOk);
  bus.advanceTo(1000000);
  // 0x080 waited for 0x700 to finish (blocking): latency = rest of 0x700 + own duration.
  EXPECT_EQ(bus.stats().worst_latency_ns[0x080], 135000 - 10000 + 55000);
}

TEST(SimBus, RejectsFdOnClassicalBusAndBadFramesAndFullQueues) {
  SimBus bus(0, kRates, false);
  EXPECT_EQ(bus.port(1).send(frame(0x100, 16, true)), can::SendStatus::kFdDisabled);
  EXPECT_EQ(bus.port(1).send(frame(0x900, 8, false)), can::SendStatus::kBadFrame);
  int ok = 0;
  for (int i = 0; i < hostsim::kSimTxDepth + 5; ++i)
    ok += bus.port(1).send(frame(0x100, 1, false)) == can::SendStatus::kOk;
  EXPECT_EQ(ok, hostsim::kSimTxDepth);
  EXPECT_EQ(bus.port(1).counters().tx_queue_full, 5u);
  EXPECT_EQ(bus.port(1).counters().tx_rejected, 2u);
}

TEST(SimBus, RxOverflowIsCounted) {
  SimBus bus(0, kRates, true);
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < hostsim::kSimTxDepth; ++i)
      ASSERT_EQ(bus.port(1).send(frame(0x100, 1, false)), can::SendStatus::kOk);
    bus.advanceTo(bus.now() + 10000000);
  }
  EXPECT_EQ(bus.port(0).counters().rx_overflow, 3u * hostsim::kSimTxDepth - hostsim::kSimRxDepth);
}

TEST(SimBus, DropDelayCorrupt) {
  SimBus bus(0, kRates, true);
  FaultRule drop;
  drop.kind = FaultKind::kDrop;
  drop.id = 0x181;
  ASSERT_TRUE(bus.addFault(drop));
  FaultRule delay;
  delay.kind = FaultKind::kDelay;
  delay.id = 0x182;
  delay.delay_ns = 300000;
  ASSERT_TRUE(bus.addFault(delay));
  ASSERT_EQ(bus.port(1).send(frame(0x181, 8, true)), can::SendStatus::kOk);
  ASSERT_EQ(bus.port(1).send(frame(0x182, 8, true)), can::SendStatus::kOk);
  bus.advanceTo(2000000);
  can::Frame f;
  ASSERT_EQ(bus.port(0).receive(f), can::RecvStatus::kFrame);
  EXPECT_EQ(f.id, 0x182u);
  EXPECT_EQ(f.timestamp_ns, 300000 + can::timing::frameNs(8, true, true, kRates));
  EXPECT_EQ(bus.port(0).receive(f), can::RecvStatus::kNoFrame);
  EXPECT_EQ(bus.stats().dropped, 1u);
  // Rules were one-shot: the next frames pass.
  ASSERT_EQ(bus.port(1).send(frame(0x181, 8, true)), can::SendStatus::kOk);
  bus.advanceTo(3000000);
  ASSERT_EQ(bus.port(0).receive(f), can::RecvStatus::kFrame);

  FaultRule corrupt;
  corrupt.kind = FaultKind::kCorrupt;
  corrupt.id = 0x183;
  corrupt.count = 2;
  ASSERT_TRUE(bus.addFault(corrupt));
  ASSERT_EQ(bus.port(1).send(frame(0x183, 8, true)), can::SendStatus::kOk);
  bus.advanceTo(4000000);
  ASSERT_EQ(bus.port(0).receive(f), can::RecvStatus::kFrame);  // retransmitted, third try
  EXPECT_EQ(f.id, 0x183u);
  EXPECT_EQ(bus.stats().error_frames, 2u);
  EXPECT_EQ(bus.port(0).counters().error_frames, 2u);
  EXPECT_EQ(bus.port(1).state(), can::BusState::kErrorActive);
}

TEST(SimBus, PersistentCorruptionDrivesTheSenderBusOffAndRestartRecovers) {
  SimBus bus(0, kRates, true);
  FaultRule corrupt;
  corrupt.kind = FaultKind::kCorrupt;
  corrupt.port = 1;
  corrupt.count = 0;  // forever
  ASSERT_TRUE(bus.addFault(corrupt));
  ASSERT_EQ(bus.port(1).send(frame(0x100, 8, true)), can::SendStatus::kOk);
  bus.advanceTo(10000000);
  EXPECT_EQ(bus.port(1).state(), can::BusState::kBusOff);
  EXPECT_EQ(bus.stats().error_frames, 32u);  // TEC 0 -> 256 in steps of 8
  EXPECT_EQ(bus.port(1).send(frame(0x100, 8, true)), can::SendStatus::kBusOff);
  bus.clearFaults();
  EXPECT_EQ(bus.port(1).restart(), can::RestartStatus::kOk);
  EXPECT_EQ(bus.port(1).restart(), can::RestartStatus::kNotBusOff);
  EXPECT_EQ(bus.port(1).send(frame(0x100, 8, true)), can::SendStatus::kOk);
  bus.advanceTo(11000000);
  can::Frame f;
  EXPECT_EQ(bus.port(0).receive(f), can::RecvStatus::kFrame);
}

TEST(SimBus, ForcedBusOff) {
  SimBus bus(0, kRates, true);
  FaultRule off;
  off.kind = FaultKind::kBusOff;
  off.port = 2;
  ASSERT_TRUE(bus.addFault(off));
  EXPECT_EQ(bus.port(2).state(), can::BusState::kBusOff);
  EXPECT_EQ(bus.port(2).counters().bus_off_events, 1u);
}

TEST(SimBus, BabblingNodeStarvesLowerPriorities) {
  SimBus bus(0, kRates, true);
  FaultRule babble;
  babble.kind = FaultKind::kBabble;
  babble.port = 3;
  babble.id = 0x001;
  babble.count = 0;
  ASSERT_TRUE(bus.addFault(babble));
  ASSERT_EQ(bus.port(1).send(frame(0x181, 8, true)), can::SendStatus::kOk);
  bus.advanceTo(1000000);
  EXPECT_EQ(bus.stats().count[0x181], 0u);                  // never won arbitration
  EXPECT_EQ(bus.stats().count[0x001], 1000000u / 135000u);  // back-to-back 8-byte classical frames
  EXPECT_GT(bus.stats().load(), 0.99);
  bus.clearFaults();
  bus.advanceTo(2000000);
  EXPECT_EQ(bus.stats().count[0x181], 1u);
}
