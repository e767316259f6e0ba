#include "host_sim/can/can_rig.hpp"

#include "core/assert.hpp"

namespace gcmsc::hostsim {

namespace p = can::protocol;

namespace {
constexpr can::timing::Bitrates kRates{p::kNominalBitrate, p::kDataBitrate};
}

int encoderPortOf(int joint) noexcept {
  return 1 + joint % 3;
}
int amplifierPortOf(int joint) noexcept {
  return 4 + joint % 3;
}

CanRig::CanRig(const can::ForceCalibration& cal) noexcept
    : buses_{{0, kRates, true}, {1, kRates, true}, {2, kRates, true}},
      master_ports_{&buses_[0].port(0), &buses_[1].port(0), &buses_[2].port(0)},
      enc_ports_{&buses_[p::kEncoderBus[0]].port(encoderPortOf(0)),
                 &buses_[p::kEncoderBus[1]].port(encoderPortOf(1)),
                 &buses_[p::kEncoderBus[2]].port(encoderPortOf(2)),
                 &buses_[p::kEncoderBus[3]].port(encoderPortOf(3)),
                 &buses_[p::kEncoderBus[4]].port(encoderPortOf(4)),
                 &buses_[p::kEncoderBus[5]].port(encoderPortOf(5))},
      amp_ports_{&buses_[p::kAmplifierBus[0]].port(amplifierPortOf(0)),
                 &buses_[p::kAmplifierBus[1]].port(amplifierPortOf(1)),
                 &buses_[p::kAmplifierBus[2]].port(amplifierPortOf(2)),
                 &buses_[p::kAmplifierBus[3]].port(amplifierPortOf(3)),
                 &buses_[p::kAmplifierBus[4]].port(amplifierPortOf(4)),
                 &buses_[p::kAmplifierBus[5]].port(amplifierPortOf(5))},
      device_ports_{&buses_[p::kEncoderBus[0]].port(encoderPortOf(0)),
                    &buses_[p::kEncoderBus[1]].port(encoderPortOf(1)),
                    &buses_[p::kEncoderBus[2]].port(encoderPortOf(2)),
                    &buses_[p::kEncoderBus[3]].port(encoderPortOf(3)),
                    &buses_[p::kEncoderBus[4]].port(encoderPortOf(4)),
                    &buses_[p::kEncoderBus[5]].port(encoderPortOf(5)),
                    &buses_[p::kAmplifierBus[0]].port(amplifierPortOf(0)),
                    &buses_[p::kAmplifierBus[1]].port(amplifierPortOf(1)),
                    &buses_[p::kAmplifierBus[2]].port(amplifierPortOf(2)),
                    &buses_[p::kAmplifierBus[3]].port(amplifierPortOf(3)),
                    &buses_[p::kAmplifierBus[4]].port(amplifierPortOf(4)),
                    &buses_[p::kAmplifierBus[5]].port(amplifierPortOf(5)),
                    &buses_[p::kForceSensorBus].port(kForcePort),
                    &buses_[p::kHandControllerBus].port(kHandPort)},
      devices_(enc_ports_, amp_ports_, buses_[p::kForceSensorBus].port(kForcePort),
               buses_[p::kHandControllerBus].port(kHandPort), cal),
      gripper_emu_(buses_[p::kGripperBus].port(kGripperPort), kGripperStartWidthM),
      master_(master_ports_, cal, 0),
      gripper_(master_, 0) {
  static_assert(p::kBusCount == 3, "the rig wires the three-bus layout");
  setDeviceFilters(true);
}

void CanRig::setDeviceFilters(bool on) noexcept {
  // Each device's controller takes only the frames its emulator acts on (devices.cpp: the
  // encoders and the F/T sensor the SYNC, an amplifier the SYNC and its own RPDO, the hand
  // controller the SYNC and the HC RPDO); the emulators skipped every other frame anyway, so the
  // frames sent and their times are the same, without queueing each frame on every port.
  const int n1 = on ? 1 : 0;
  const int n2 = on ? 2 : 0;
  for (int j = 0; j < 6; ++j) {
    const std::uint32_t enc_ids[1] = {p::kSyncId};
    const std::uint32_t amp_ids[2] = {p::kSyncId, p::amplifierRpdoId(j)};
    (void)buses_[p::kEncoderBus[j]].port(encoderPortOf(j)).setAcceptance(enc_ids, n1);
    (void)buses_[p::kAmplifierBus[j]].port(amplifierPortOf(j)).setAcceptance(amp_ids, n2);
  }
  const std::uint32_t fts_ids[1] = {p::kSyncId};
  const std::uint32_t hc_ids[2] = {p::kSyncId, p::kHandRpdoId};
  (void)buses_[p::kForceSensorBus].port(kForcePort).setAcceptance(fts_ids, n1);
  (void)buses_[p::kHandControllerBus].port(kHandPort).setAcceptance(hc_ids, n2);
  const std::uint32_t grip_ids[2] = {p::kSyncId, p::kGripperRpdoId};
  (void)buses_[p::kGripperBus].port(kGripperPort).setAcceptance(grip_ids, n2);
}

SimBus& CanRig::bus(int b) noexcept {
  GCMSC_ASSERT(b >= 0 && b < p::kBusCount);
  return buses_[b];
}

void CanRig::setSink(FrameSink* sink) noexcept {
  for (auto& b : buses_) b.setSink(sink);
}

void CanRig::runTo(std::int64_t t_ns) noexcept {
  // Bounded: at most one iteration per kStepNs of simulated time.
  while (now_ < t_ns) {
    std::int64_t next = now_ + kStepNs < t_ns ? now_ + kStepNs : t_ns;
    // Skip to the first step of the grid (now_ + k kStepNs, capped at t_ns) at which a device
    // can act: a frame completes (lower bound: SimBus::nextEventNs) or a heartbeat is due. The
    // steps in between would find every RX queue empty and no heartbeat due.
    bool rx_pending = !skip_idle_;
    for (const SimPort* port : device_ports_) rx_pending = rx_pending || port->rxPending() > 0;
    SimPort& grip_port = buses_[p::kGripperBus].port(kGripperPort);
    rx_pending = rx_pending || grip_port.rxPending() > 0;
    // The nodes' earliest heartbeat: stepping a node moves only its own heartbeat, and later.
    const std::int64_t hb_due = devices_.heartbeatDueNs();
    if (!rx_pending) {
      std::int64_t wake = hb_due;
      if (gripper_emu_.heartbeatDueNs() < wake) wake = gripper_emu_.heartbeatDueNs();
      for (const auto& b : buses_) {
        const std::int64_t t = b.nextEventNs();
        if (t < wake) wake = t;
      }
      if (wake > next) {
        if (wake >= t_ns) {
          next = t_ns;
        } else {
          const std::int64_t k = (wake - now_ + kStepNs - 1) / kStepNs;
          next = now_ + k * kStepNs;
          if (next > t_ns) next = t_ns;
        }
      }
    }
    for (auto& b : buses_) b.advanceTo(next);
    now_ = next;
    if (!skip_idle_) {
      devices_.step(now_, plant_);
      gripper_emu_.step(now_, gripper_plant_);
    } else {
      // Only the nodes with a frame waiting or a heartbeat due: the others' steps do nothing
      // (same order among those stepped as in DeviceEmulators::step).
      const bool any_hb = hb_due <= now_;
      for (int i = 0; i < DeviceEmulators::kNodes; ++i) {
        if (device_ports_[i]->rxPending() > 0 || (any_hb && devices_.heartbeatDueNs(i) <= now_))
          devices_.stepNode(i, now_, plant_);
      }
      if (grip_port.rxPending() > 0 || gripper_emu_.heartbeatDueNs() <= now_)
        gripper_emu_.step(now_, gripper_plant_);
    }
  }
}

void CanRig::beginCycle(std::int64_t t_ns, const CanPlantState& plant) noexcept {
  GCMSC_ASSERT(t_ns >= now_);
  runTo(t_ns);
  plant_ = plant;
  cycle_start_ = t_ns;
  master_.beginCycle(t_ns);
  runTo(t_ns + kSensorWindowNs);
  master_.poll(now_);
  faults_ = supervisor_.check(master_, now_);
  gripper_faults_ = gripper_.check(now_);
}

void CanRig::endCycle(const can::AmplifierCommand (&amps)[6],
                      const can::HandCommand& hand) noexcept {
  master_.sendCommands(amps, hand);
  gripper_.send();
  runTo(cycle_start_ + kPeriodNs);
}

}  // namespace gcmsc::hostsim
