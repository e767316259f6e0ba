// The amplifier emulator's command watchdog in time (drivers/emu AmplifierEmu::watchdog): a master
// that dies mid-motion sends neither SYNC nor RPDO, so the SYNC-counted RPDO timeout never runs
// out; the time-based watchdog disables the amplifier, with zero torque and no latched fault.
#include <gtest/gtest.h>

#include "drivers/devices/codec.hpp"
#include "drivers/emu/devices.hpp"
#include "test/drivers/fake_can_net.hpp"

namespace p = gcmsc::can::protocol;
using gcmsc::hostsim::AmplifierEmu;

namespace {

constexpr std::int64_t kMs = 1000000;

struct Rig {
  gcmsc::test::FakeCanNet net;
  AmplifierEmu amp{net.port(1), 0};
  std::uint8_t counter = 0;

  // The master's cycle: the RPDO, then SYNC; the amplifier takes both in one step.
  void cycle(std::uint16_t cw, double torque_nm, std::int64_t now_ns) {
    gcmsc::can::AmplifierCommand c;
    c.controlword = cw;
    c.torque_nm = torque_nm;
    counter = static_cast<std::uint8_t>(counter % p::kSyncCounterOverflow + 1);
    c.sync_counter = counter;
    gcmsc::can::Frame f;
    ASSERT_EQ(gcmsc::can::encodeAmpCommand(0, c, f), gcmsc::can::EncodeStatus::kOk);
    ASSERT_EQ(net.port(0).send(f), gcmsc::can::SendStatus::kOk);
    ASSERT_EQ(gcmsc::can::encodeSync(counter, f), gcmsc::can::EncodeStatus::kOk);
    ASSERT_EQ(net.port(0).send(f), gcmsc::can::SendStatus::kOk);
    net.now_ns = now_ns;
    amp.step(now_ns, gcmsc::hostsim::CanPlantState{});  // the RPDO, then the SYNC
    (void)amp.watchdog(now_ns);
  }
  // The CiA 402 enable sequence, then `cycles` cycles commanding torque_nm, 1 ms apart from t0;
  // returns the time of the last one.
  std::int64_t enable(double torque_nm, std::int64_t t0 = 0, int cycles = 10) {
    std::int64_t t = t0;
    for (const std::uint16_t cw : {p::kCwShutdown, p::kCwSwitchOn, p::kCwEnableOperation}) {
      cycle(cw, 0.0, t);
      t += kMs;
    }
    for (int i = 0; i < cycles; ++i, t += kMs) cycle(p::kCwEnableOperation, torque_nm, t);
    return t - kMs;
  }
};

void expectApplying(const AmplifierEmu& amp, AmplifierEmu::State st, double torque_nm) {
  EXPECT_EQ(amp.state(), st);
  EXPECT_DOUBLE_EQ(amp.appliedTorque(), torque_nm);
}

TEST(AmplifierWatchdog, DisarmedADeadMastersAmplifierHoldsItsTorque) {
  Rig r;
  const std::int64_t t = r.enable(12.0);
  expectApplying(r.amp, AmplifierEmu::State::kOperationEnabled, 12.0);
  EXPECT_FALSE(r.amp.watchdog(t + 10000 * kMs));  // no SYNC, no RPDO: nothing times out
  expectApplying(r.amp, AmplifierEmu::State::kOperationEnabled, 12.0);
}

TEST(AmplifierWatchdog, ArmedItDisablesAfterTheTimeoutWithoutACommand) {
  Rig r;
  r.amp.setCommandWatchdog(20 * kMs);
  const std::int64_t t = r.enable(12.0);
  // Commands every 1 ms kept it enabled throughout.
  ASSERT_EQ(r.amp.state(), AmplifierEmu::State::kOperationEnabled);
  EXPECT_EQ(r.amp.watchdogTrips(), 0u);
  EXPECT_EQ(r.amp.lastCommandNs(), t);
  // The master dies: no SYNC, no RPDO. Within the timeout nothing changes ...
  EXPECT_FALSE(r.amp.watchdog(t + 20 * kMs));
  expectApplying(r.amp, AmplifierEmu::State::kOperationEnabled, 12.0);
  // ... past it the amplifier disables itself, once.
  EXPECT_TRUE(r.amp.watchdog(t + 20 * kMs + 1));
  expectApplying(r.amp, AmplifierEmu::State::kSwitchOnDisabled, 0.0);
  EXPECT_EQ(r.amp.statusword(), 0x0040);  // Switch on disabled, no fault bit
  EXPECT_FALSE(r.amp.watchdog(t + 40 * kMs));
  EXPECT_EQ(r.amp.watchdogTrips(), 1u);
  // A master that comes back enables it again from there with the CiA 402 sequence.
  (void)r.enable(5.0, t + 100 * kMs, 1);
  expectApplying(r.amp, AmplifierEmu::State::kOperationEnabled, 5.0);
}

TEST(AmplifierWatchdog, OnlyAnEnabledAmplifierTimesOut) {
  Rig r;
  r.amp.setCommandWatchdog(20 * kMs);
  const std::int64_t t = r.enable(12.0);
  r.cycle(p::kCwShutdown, 0.0, t + kMs);  // the master's orderly stop: Ready to switch on
  ASSERT_EQ(r.amp.state(), AmplifierEmu::State::kReadyToSwitchOn);
  EXPECT_FALSE(r.amp.watchdog(t + 1000 * kMs));
  EXPECT_EQ(r.amp.state(), AmplifierEmu::State::kReadyToSwitchOn);
  EXPECT_EQ(r.amp.watchdogTrips(), 0u);
}

}  // namespace
