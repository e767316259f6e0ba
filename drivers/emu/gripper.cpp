#include "drivers/emu/gripper.hpp"

#include <cmath>

namespace gcmsc::hostsim {

namespace p = can::protocol;
using can::Frame;

namespace {
constexpr int kMaxRxPerStep = 64;
constexpr double kDt = static_cast<double>(p::kCyclePeriodUs) * 1e-6;  // one SYNC [s]
}  // namespace

GripperEmu::GripperEmu(can::Bus& port, double width_m) noexcept
    : NodeEmu(port, p::kGripperNode),
      width_m_(std::fmax(0.0, std::fmin(p::kGripperMaxWidthM, width_m))) {}

void GripperEmu::place(double width_m) noexcept {
  width_m_ = std::fmax(0.0, std::fmin(p::kGripperMaxWidthM, width_m));
}

void GripperEmu::injectFault(std::uint16_t error_code) noexcept {
  state_ = p::kGripStateFault;
  force_n_ = 0;
  pending_emcy_ = error_code;
  emcy_pending_ = true;
}

void GripperEmu::onCommand(const can::GripperCommand& c) noexcept {
  const bool reset_edge = c.fault_reset && !prev_reset_;
  prev_reset_ = c.fault_reset;
  latest_ = c;
  have_command_ = true;
  syncs_without_command_ = 0;
  if (state_ == p::kGripStateFault && reset_edge) {
    state_ = p::kGripStateDisabled;
    pending_emcy_ = 0;  // CiA 301: EMCY 0x0000 "error reset"
    emcy_pending_ = true;
  }
}

// One SYNC of the gripper's own servo.
void GripperEmu::servo(const GripperPlant& plant) noexcept {
  if (state_ == p::kGripStateFault) return;
  const can::GripperCommand& c = latest_;
  if (!have_command_ || c.mode == p::kGripModeDisable) {
    state_ = p::kGripStateDisabled;
    force_n_ = 0;
    return;
  }
  if (++syncs_without_command_ > kRpdoTimeoutSyncs) {
    injectFault(0x8250);  // CiA 301: RPDO timeout
    return;
  }
  if (c.mode == p::kGripModeHold) {
    state_ = p::kGripStateStopped;
    return;
  }
  const double target = c.mode == p::kGripModeGrasp ? 0.0 : c.target_width_m;
  const double contact = plant.object ? plant.object_width_m : 0.0;
  const double stop = plant.object && target < contact ? contact : target;
  const double step = c.speed_m_s * kDt;
  if (std::fabs(width_m_ - stop) > step) {
    width_m_ += width_m_ < stop ? step : -step;
    force_n_ = 0;
    state_ = p::kGripStateMoving;
    return;
  }
  width_m_ = stop;
  if (plant.object && stop == contact && target < contact) {
    force_n_ = std::fmin(c.force_limit_n, force_n_ + kForceRateNPerS * kDt);
    state_ = force_n_ >= c.force_limit_n ? p::kGripStateHolding : p::kGripStateMoving;
    return;
  }
  force_n_ = 0;
  state_ = c.mode == p::kGripModeGrasp ? p::kGripStateClosedEmpty : p::kGripStateAtWidth;
}

void GripperEmu::step(std::int64_t now_ns, const GripperPlant& plant) noexcept {
  Frame f;
  for (int n = 0; n < kMaxRxPerStep && port_->receive(f) == can::RecvStatus::kFrame; ++n) {
    if (f.id == p::kGripperRpdoId) {
      can::GripperCommand c;
      if (can::decodeGripperCommand(f, c) == can::DecodeStatus::kOk) onCommand(c);
      continue;
    }
    std::uint8_t k = 0;
    if (f.id != p::kSyncId || can::decodeSync(f, k) != can::DecodeStatus::kOk) continue;
    ++syncs_;
    servo(plant);
    if (emcy_pending_) {
      sendEmcy(pending_emcy_);
      emcy_pending_ = false;
    }
    can::GripperStatus s;
    s.width_m = width_m_;
    s.finger_force_n = force_n_;
    s.state = state_;
    s.error = state_ == p::kGripStateFault || faults.invalid;
    s.sync_counter = pdoCounter(k);
    Frame out;
    if (can::encodeGripper(s, out) == can::EncodeStatus::kOk) send(out);
    break;  // one SYNC per step
  }
  heartbeat(now_ns);
}

}  // namespace gcmsc::hostsim
