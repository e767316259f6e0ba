#include "board/linux/can_arm.hpp"

#include <cstdio>

namespace gcmsc::board {

namespace p = can::protocol;

CanArm::CanArm() noexcept
    : ports_{&buses_[0], &buses_[1], &buses_[2]},
      master_(ports_, cardForceCalibration(), 0),
      gripper_(master_, 0) {}

bool CanArm::open(const char* const (&ifnames)[p::kBusCount]) noexcept {
  for (int b = 0; b < p::kBusCount; ++b) {
    can::SocketCanConfig c;
    c.ifname = ifnames[b];
    c.fd = true;
    const can::OpenStatus s = buses_[b].open(c);
    if (s != can::OpenStatus::kOk) {
      std::fprintf(stderr, "gcmsc-board: CAN bus %d on %s: open failed (status %u)\n", b,
                   ifnames[b], static_cast<unsigned>(s));
      return false;
    }
  }
  open_ = true;
  return true;
}

void CanArm::sync(std::int64_t t_ns) noexcept {
  master_.beginCycle(t_ns);
  ++counters_.cycles;
}

const can::FaultSet& CanArm::sense(std::int64_t t_ns) noexcept {
  master_.poll(t_ns);
  faults_ = supervisor_.check(master_, t_ns);
  if (faults_.any()) {
    if (counters_.fault_cycles == 0) counters_.first_fault = faults_.bits;
    ++counters_.fault_cycles;
  }
  if (allEnabled()) ++counters_.enabled_cycles;
  grip_faults_ = gripper_.check(t_ns);
  (void)grip_cmd_.step(gripper_.status(), grip_faults_,
                       static_cast<double>(p::kCyclePeriodUs) * 1e-6);
  gripper_.command(grip_cmd_.output());
  return faults_;
}

JointVec<6> CanArm::jointAngles() const noexcept {
  JointVec<6> q;
  for (int j = 0; j < 6; ++j) q(j) = master_.encoder(j).angle_rad;
  return q;
}

Vec6 CanArm::wrench() const noexcept {
  Vec6 w;
  for (int i = 0; i < 6; ++i) w(i) = master_.force().wrench[i];
  return w;
}

bool CanArm::wrenchValid() const noexcept {
  return !faults_.has(can::kFaultForceStale) && !master_.force().saturated() &&
         !master_.force().raw.error;
}

void CanArm::command(const JointVec<6>& tau, bool enable) noexcept {
  can::AmplifierCommand amps[p::kJoints];
  for (int j = 0; j < p::kJoints; ++j) {
    amps[j] =
        can::amplifierCommand(master_.amplifier(j).statusword, tau(j), enable, kTorqueLimitNm);
  }
  can::HandCommand hand;  // no force reflection on the card's tasks yet: disabled, zero torques
  master_.sendCommands(amps, hand);
  gripper_.send();
}

bool CanArm::allEnabled() const noexcept {
  for (int j = 0; j < p::kJoints; ++j) {
    if (!master_.amplifier(j).enabled()) return false;
  }
  return true;
}

bool CanArm::allDisabledNoFault() const noexcept {
  for (int j = 0; j < p::kJoints; ++j) {
    const can::AmplifierStatus& a = master_.amplifier(j);
    if (a.fault() || a.enabled()) return false;
  }
  return true;
}

std::uint32_t CanArm::txFrames() const noexcept {
  std::uint32_t n = 0;
  for (const can::SocketCanBus& b : buses_) n += b.counters().tx_frames;
  return n;
}

std::uint32_t CanArm::rxFrames() const noexcept {
  std::uint32_t n = 0;
  for (const can::SocketCanBus& b : buses_) n += b.counters().rx_frames;
  return n;
}

}  // namespace gcmsc::board
