#include "drivers/emu/devices.hpp"

#include <cmath>
#include <limits>

#include "core/eigen.hpp"

namespace gcmsc::hostsim {

namespace p = can::protocol;
using can::Frame;

namespace {
constexpr int kMaxRxPerStep = 64;

bool isSync(const Frame& f, std::uint8_t& counter) {
  return f.id == p::kSyncId && can::decodeSync(f, counter) == can::DecodeStatus::kOk;
}
}  // namespace

// ---------------------------------------------------------------- NodeEmu
void NodeEmu::heartbeat(std::int64_t now_ns) noexcept {
  if (faults.emcy != 0 && !emcy_sent_) {
    can::Emcy e;
    e.error_code = faults.emcy;
    e.error_register = 0x01;
    Frame out;
    if (can::encodeEmcy(node_, e, out) == can::EncodeStatus::kOk) send(out);
    emcy_sent_ = true;
  }
  if (faults.mute || faults.no_heartbeat || now_ns < next_hb_ns_) return;
  Frame f;
  (void)can::encodeHeartbeat(
      node_, faults.not_operational ? p::kNmtPreOperational : p::kNmtOperational, f);
  send(f);
  next_hb_ns_ = now_ns + std::int64_t{p::kHeartbeatPeriodUs} * 1000;
}

std::int64_t NodeEmu::heartbeatDueNs() const noexcept {
  return faults.mute || faults.no_heartbeat ? std::numeric_limits<std::int64_t>::max()
                                            : next_hb_ns_;
}

std::uint8_t NodeEmu::pdoCounter(std::uint8_t sync) const noexcept {
  int c = static_cast<int>(sync) + faults.counter_offset;
  const int n = p::kSyncCounterOverflow;
  c = ((c - 1) % n + n) % n + 1;
  return static_cast<std::uint8_t>(c);
}

void NodeEmu::sendPdo(const Frame& f) noexcept {
  if (!faults.frozen) {
    have_frozen_pdo_ = false;
    send(f);
    return;
  }
  if (!have_frozen_pdo_) {
    frozen_pdo_ = f;
    have_frozen_pdo_ = true;
  }
  send(frozen_pdo_);
}

void NodeEmu::send(const Frame& f) noexcept {
  if (faults.mute) return;
  (void)port_->send(f);  // a full queue is what a real node would see too; nothing to do
}

void NodeEmu::sendEmcy(std::uint16_t code) noexcept {
  can::Emcy e;
  e.error_code = code;
  e.error_register = code != 0 ? 0x01 : 0x00;
  Frame out;
  if (can::encodeEmcy(node_, e, out) == can::EncodeStatus::kOk) send(out);
}

// ---------------------------------------------------------------- EncoderEmu
EncoderEmu::EncoderEmu(can::Bus& port, int joint) noexcept
    : NodeEmu(port, p::encoderNode(joint)), joint_(joint) {}

void EncoderEmu::step(std::int64_t now_ns, const CanPlantState& plant) noexcept {
  Frame f;
  for (int n = 0; n < kMaxRxPerStep && port_->receive(f) == can::RecvStatus::kFrame; ++n) {
    std::uint8_t k = 0;
    if (!isSync(f, k)) continue;
    ++syncs_;
    can::EncoderSample s;
    s.angle_rad = plant.q[joint_];
    s.velocity_rad_s = plant.qd[joint_];
    s.sync_counter = pdoCounter(k);
    Frame out;
    if (can::encodeEncoder(joint_, s, !faults.invalid, out) == can::EncodeStatus::kOk) sendPdo(out);
    break;  // one SYNC per step: the plant state passed in belongs to this SYNC
  }
  heartbeat(now_ns);
}

// ---------------------------------------------------------------- AmplifierEmu
AmplifierEmu::AmplifierEmu(can::Bus& port, int joint) noexcept
    : NodeEmu(port, p::amplifierNode(joint)), joint_(joint) {}

std::uint16_t AmplifierEmu::statusword() const noexcept {
  switch (state_) {
    case State::kSwitchOnDisabled:
      return 0x0040;
    case State::kReadyToSwitchOn:
      return 0x0021;
    case State::kSwitchedOn:
      return 0x0023;
    case State::kOperationEnabled:
      return 0x0027;
    case State::kFault:
      return 0x0008;
  }
  return 0x0008;
}

void AmplifierEmu::enterFault(std::uint16_t code) noexcept {
  state_ = State::kFault;
  applied_nm_ = 0;
  pending_emcy_ = code;
  emcy_pending_ = true;
}

void AmplifierEmu::injectFault(std::uint16_t error_code) noexcept {
  enterFault(error_code);
}

// CiA 402 device control: one transition per received controlword.
void AmplifierEmu::onCommand(const can::AmplifierCommand& c) noexcept {
  const std::uint16_t cw = c.controlword;
  const bool reset_edge = (cw & p::kCwFaultReset) != 0 && (prev_cw_ & p::kCwFaultReset) == 0;
  prev_cw_ = cw;
  latest_ = c;
  have_command_ = true;
  syncs_without_command_ = 0;
  ++commands_;
  if (state_ == State::kFault) {
    if (reset_edge) {
      state_ = State::kSwitchOnDisabled;
      pending_emcy_ = 0;  // CiA 301: EMCY 0x0000 "error reset"
      emcy_pending_ = true;
    }
    return;
  }
  if ((cw & 0x0002u) == 0) {
    state_ = State::kSwitchOnDisabled;
  } else if ((cw & 0x0007u) == 0x0006u) {
    state_ = State::kReadyToSwitchOn;
  } else if ((cw & 0x000Fu) == 0x0007u) {
    if (state_ == State::kReadyToSwitchOn || state_ == State::kOperationEnabled)
      state_ = State::kSwitchedOn;
  } else if ((cw & 0x000Fu) == 0x000Fu) {
    if (state_ == State::kReadyToSwitchOn) {
      state_ = State::kSwitchedOn;
    } else if (state_ == State::kSwitchedOn) {
      state_ = State::kOperationEnabled;
    }
  }
  if (state_ == State::kOperationEnabled && c.mode != p::kModeCyclicSyncTorque)
    enterFault(0x6320);  // parameter error
}

bool AmplifierEmu::watchdog(std::int64_t now_ns) noexcept {
  if (!wd_started_ || commands_ != wd_seen_) {
    wd_started_ = true;
    wd_seen_ = commands_;
    wd_last_ns_ = now_ns;
    return false;
  }
  if (wd_timeout_ns_ <= 0 || state_ != State::kOperationEnabled ||
      now_ns - wd_last_ns_ <= wd_timeout_ns_) {
    return false;
  }
  state_ = State::kSwitchOnDisabled;
  applied_nm_ = 0;
  ++wd_trips_;
  return true;
}

void AmplifierEmu::step(std::int64_t now_ns, const CanPlantState&) noexcept {
  Frame f;
  for (int n = 0; n < kMaxRxPerStep && port_->receive(f) == can::RecvStatus::kFrame; ++n) {
    if (f.id == p::amplifierRpdoId(joint_)) {
      can::AmplifierCommand c;
      if (can::decodeAmpCommand(f, *p::findMessage(f.id), c) == can::DecodeStatus::kOk)
        onCommand(c);
      continue;
    }
    std::uint8_t k = 0;
    if (!isSync(f, k)) continue;
    ++syncs_;
    // Cyclic synchronous torque: the command received in the last cycle takes effect at SYNC.
    if (state_ == State::kOperationEnabled) {
      if (++syncs_without_command_ > kRpdoTimeoutSyncs) {
        enterFault(0x8250);  // CiA 301: RPDO timeout
      } else if (have_command_) {
        applied_nm_ = std::fmax(-kTorqueLimitNm, std::fmin(kTorqueLimitNm, latest_.torque_nm));
        mode_ = latest_.mode;
      }
    } else {
      applied_nm_ = 0;
    }
    if (emcy_pending_) {
      sendEmcy(pending_emcy_);
      emcy_pending_ = false;
    }
    can::AmplifierStatus s;
    s.statusword = statusword();
    s.torque_nm = applied_nm_;
    s.current_a = applied_nm_ / kTorquePerAmp;
    s.mode = state_ == State::kOperationEnabled ? mode_ : std::int8_t{0};
    s.sync_counter = pdoCounter(k);
    Frame out;
    if (can::encodeAmpStatus(joint_, s, out) == can::EncodeStatus::kOk) sendPdo(out);
    break;  // one SYNC per step
  }
  heartbeat(now_ns);
}

// ---------------------------------------------------------------- ForceSensorEmu
ForceSensorEmu::ForceSensorEmu(can::Bus& port, const can::ForceCalibration& cal) noexcept
    : NodeEmu(port, p::kForceSensorNode) {
  Eigen::Matrix<double, 6, 6> m;
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) m(i, k) = cal.matrix[i][k];
  const Eigen::Matrix<double, 6, 6> inv = m.inverse();
  for (int i = 0; i < 6; ++i) {
    bias_[i] = cal.bias[i];
    for (int k = 0; k < 6; ++k) inv_[i][k] = inv(i, k);
  }
}

void ForceSensorEmu::step(std::int64_t now_ns, const CanPlantState& plant) noexcept {
  Frame f;
  for (int n = 0; n < kMaxRxPerStep && port_->receive(f) == can::RecvStatus::kFrame; ++n) {
    std::uint8_t k = 0;
    if (!isSync(f, k)) continue;
    ++syncs_;
    can::ForceRaw r;
    for (int i = 0; i < 6; ++i) {
      double g = bias_[i];
      for (int c = 0; c < 6; ++c) g += inv_[i][c] * (plant.wrench_sensor[c] + spike[c]);
      g = std::nearbyint(g);
      if (g >= 32767.0 || g <= -32768.0)
        r.saturation = static_cast<std::uint8_t>(r.saturation | (1u << i));
      r.gauges[i] = static_cast<std::int16_t>(std::fmax(-32768.0, std::fmin(32767.0, g)));
    }
    r.error = faults.invalid;
    r.sync_counter = pdoCounter(k);
    Frame out;
    if (can::encodeForce(r, out) == can::EncodeStatus::kOk) sendPdo(out);
    break;  // one SYNC per step
  }
  heartbeat(now_ns);
}

// ---------------------------------------------------------------- HandControllerEmu
HandControllerEmu::HandControllerEmu(can::Bus& port) noexcept
    : NodeEmu(port, p::kHandControllerNode) {}

void HandControllerEmu::step(std::int64_t now_ns, const CanPlantState& plant) noexcept {
  Frame f;
  for (int n = 0; n < kMaxRxPerStep && port_->receive(f) == can::RecvStatus::kFrame; ++n) {
    if (f.id == p::kHandRpdoId) {
      can::HandCommand c;
      if (can::decodeHandCommand(f, c) == can::DecodeStatus::kOk) {
        latest_ = c;
        have_command_ = true;
        syncs_without_command_ = 0;
      }
      continue;
    }
    std::uint8_t k = 0;
    if (!isSync(f, k)) continue;
    ++syncs_;
    // Force reflection only while commanded, fresh and the operator holds the dead-man switch.
    const bool fresh = have_command_ && ++syncs_without_command_ <= kRpdoTimeoutSyncs;
    enabled_ = fresh && latest_.enable && plant.hc_dead_man;
    for (int i = 0; i < 6; ++i) applied_[i] = enabled_ ? latest_.torques_nm[i] : 0.0;
    can::HandSample s;
    for (int i = 0; i < 6; ++i) s.angles_rad[i] = plant.hc_q[i];
    s.dead_man = plant.hc_dead_man;
    s.buttons = plant.hc_buttons;
    s.error = faults.invalid;
    s.sync_counter = pdoCounter(k);
    Frame out;
    if (can::encodeHand(s, out) == can::EncodeStatus::kOk) sendPdo(out);
    break;  // one SYNC per step
  }
  heartbeat(now_ns);
}

// ---------------------------------------------------------------- DeviceEmulators
DeviceEmulators::DeviceEmulators(can::Bus* const (&e)[6], can::Bus* const (&a)[6],
                                 can::Bus& fts_port, can::Bus& hc_port,
                                 const can::ForceCalibration& cal) noexcept
    : enc_{{*e[0], 0}, {*e[1], 1}, {*e[2], 2}, {*e[3], 3}, {*e[4], 4}, {*e[5], 5}},
      amp_{{*a[0], 0}, {*a[1], 1}, {*a[2], 2}, {*a[3], 3}, {*a[4], 4}, {*a[5], 5}},
      fts_(fts_port, cal),
      hc_(hc_port) {}

void DeviceEmulators::step(std::int64_t now_ns, const CanPlantState& plant) noexcept {
  for (auto& x : enc_) x.step(now_ns, plant);
  for (auto& x : amp_) x.step(now_ns, plant);
  fts_.step(now_ns, plant);
  hc_.step(now_ns, plant);
}

std::int64_t DeviceEmulators::heartbeatDueNs() const noexcept {
  std::int64_t t = fts_.heartbeatDueNs();
  if (hc_.heartbeatDueNs() < t) t = hc_.heartbeatDueNs();
  for (const auto& x : enc_) t = x.heartbeatDueNs() < t ? x.heartbeatDueNs() : t;
  for (const auto& x : amp_) t = x.heartbeatDueNs() < t ? x.heartbeatDueNs() : t;
  return t;
}

void DeviceEmulators::stepNode(int i, std::int64_t now_ns, const CanPlantState& plant) noexcept {
  if (i < 6) {
    enc_[i].step(now_ns, plant);
  } else if (i < 12) {
    amp_[i - 6].step(now_ns, plant);
  } else if (i == 12) {
    fts_.step(now_ns, plant);
  } else {
    hc_.step(now_ns, plant);
  }
}

std::int64_t DeviceEmulators::heartbeatDueNs(int i) const noexcept {
  if (i < 6) return enc_[i].heartbeatDueNs();
  if (i < 12) return amp_[i - 6].heartbeatDueNs();
  return i == 12 ? fts_.heartbeatDueNs() : hc_.heartbeatDueNs();
}

CanActuation DeviceEmulators::actuation() const noexcept {
  CanActuation a;
  for (int j = 0; j < 6; ++j) {
    a.joint_torque_nm[j] = amp_[j].appliedTorque();
    a.amp_enabled[j] = amp_[j].state() == AmplifierEmu::State::kOperationEnabled;
  }
  for (int i = 0; i < 6; ++i) a.hc_torque_nm[i] = hc_.torques()[i];
  a.hc_enabled = hc_.enabled();
  return a;
}

}  // namespace gcmsc::hostsim
