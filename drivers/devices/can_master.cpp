#include "drivers/devices/can_master.hpp"

#include "core/assert.hpp"

namespace gcmsc::can {

using protocol::Kind;
using protocol::Message;

namespace {

int nodeIndexOf(const Message& m) {
  if (m.axis >= 0)
    return m.sender[0] == 'E' ? encoderNodeIndex(m.axis) : amplifierNodeIndex(m.axis);
  if (m.sender[0] == 'F') return kForceNodeIndex;
  if (m.sender[0] == 'H') return kHandNodeIndex;
  return -1;  // the master's own messages
}

}  // namespace

CanMaster::CanMaster(BusArray& buses, const ForceCalibration& cal, std::int64_t now_ns) noexcept
    : buses_{}, cal_(cal), next_heartbeat_ns_(now_ns) {
  for (int b = 0; b < protocol::kBusCount; ++b) {
    GCMSC_ASSERT(buses[b] != nullptr);
    buses_[b] = buses[b];
  }
  for (int i = 0; i < kNodeCount; ++i) last_heartbeat_ns_[i] = now_ns;
}

const EncoderSample& CanMaster::encoder(int j) const noexcept {
  GCMSC_ASSERT(j >= 0 && j < protocol::kJoints);
  return enc_[j];
}

const AmplifierStatus& CanMaster::amplifier(int j) const noexcept {
  GCMSC_ASSERT(j >= 0 && j < protocol::kJoints);
  return amp_[j];
}

Bus& CanMaster::bus(int b) const noexcept {
  GCMSC_ASSERT(b >= 0 && b < protocol::kBusCount);
  return *buses_[b];
}

void CanMaster::beginCycle(std::int64_t now_ns) noexcept {
  sync_counter_ = nextSyncCounter(sync_counter_);
  Frame sync;
  (void)encodeSync(sync_counter_, sync);  // 1..240 always in range
  const bool heartbeat_due = now_ns >= next_heartbeat_ns_;
  Frame hb;
  (void)encodeHeartbeat(protocol::kMasterNode, protocol::kNmtOperational, hb);
  for (int b = 0; b < protocol::kBusCount; ++b) {
    if (buses_[b]->send(sync) != SendStatus::kOk) ++rx_.tx_failures;
    if (heartbeat_due && buses_[b]->send(hb) != SendStatus::kOk) ++rx_.tx_failures;
  }
  if (heartbeat_due)
    next_heartbeat_ns_ = now_ns + std::int64_t{protocol::kHeartbeatPeriodUs} * 1000;
}

void CanMaster::poll(std::int64_t now_ns) noexcept {
  for (int b = 0; b < protocol::kBusCount; ++b) {
    int n = 0;
    Frame f;
    for (; n < kMaxRxPerPoll; ++n) {
      if (buses_[b]->receive(f) != RecvStatus::kFrame) break;
      dispatch(b, f, now_ns);
    }
    if (n == kMaxRxPerPoll) ++rx_.rx_limit_hits;
  }
}

void CanMaster::count(DecodeStatus st) noexcept {
  switch (st) {
    case DecodeStatus::kOk:
      break;
    case DecodeStatus::kWrongLength:
      ++rx_.wrong_length;
      break;
    case DecodeStatus::kWrongFormat:
      ++rx_.wrong_format;
      break;
    case DecodeStatus::kWrongId:
      ++rx_.unknown_id;
      break;
    case DecodeStatus::kOutOfRange:
      ++rx_.out_of_range;
      break;
    case DecodeStatus::kInvalid:
      ++rx_.invalid;
      break;
  }
}

bool CanMaster::acceptCounter(std::uint8_t counter, std::uint8_t& last_counter) noexcept {
  if (counter != sync_counter_) {
    ++rx_.stale;
    return false;
  }
  if (last_counter == counter) {
    ++rx_.duplicate;
    return false;
  }
  last_counter = counter;
  return true;
}

void CanMaster::dispatch(int bus_index, const Frame& f, std::int64_t now_ns) noexcept {
  const Message* mp = protocol::findMessage(f.id);
  if (mp == nullptr) {
    ++rx_.unknown_id;
    return;
  }
  const Message& m = *mp;
  if (m.sender[0] == 'G') {  // the gripper's TPDO, EMCY and heartbeat
    if (protocol::busOf(m) != bus_index) {
      ++rx_.wrong_bus;
      return;
    }
    bool accepted = false;
    count(dispatchGripper(f, m, now_ns, accepted));
    if (accepted) ++rx_.accepted;
    return;
  }
  const int node = nodeIndexOf(m);
  if (node < 0 || m.kind == Kind::kAmpRpdo || m.kind == Kind::kHandRpdo) {
    ++rx_.unknown_id;  // SYNC, RPDOs, master heartbeat: the master sends these, never consumes them
    return;
  }
  if (protocol::busOf(m) != bus_index) {
    ++rx_.wrong_bus;
    return;
  }
  DecodeStatus st = DecodeStatus::kOk;
  bool accepted = false;
  switch (m.kind) {
    case Kind::kEncoderTpdo: {
      EncoderSample s;
      st = decodeEncoder(f, m, s);
      if (st == DecodeStatus::kOk && acceptCounter(s.sync_counter, enc_counter_[m.axis])) {
        enc_[m.axis] = s;
        accepted = true;
      }
      break;
    }
    case Kind::kAmpTpdo: {
      AmplifierStatus s;
      st = decodeAmpStatus(f, m, s);
      if (st == DecodeStatus::kOk && acceptCounter(s.sync_counter, amp_counter_[m.axis])) {
        amp_[m.axis] = s;
        accepted = true;
      }
      break;
    }
    case Kind::kForceTpdo: {
      ForceRaw r;
      st = decodeForce(f, r);
      if (st == DecodeStatus::kOk && acceptCounter(r.sync_counter, force_counter_)) {
        ForceSample s;
        s.raw = r;
        for (int i = 0; i < 6; ++i) {
          double acc = 0.0;
          for (int k = 0; k < 6; ++k)
            acc += cal_.matrix[i][k] * (static_cast<double>(r.gauges[k]) - cal_.bias[k]);
          s.wrench[i] = acc;
        }
        force_ = s;
        accepted = true;
      }
      break;
    }
    case Kind::kHandTpdo: {
      HandSample s;
      st = decodeHand(f, s);
      if (st == DecodeStatus::kOk && acceptCounter(s.sync_counter, hand_counter_)) {
        hand_ = s;
        accepted = true;
      }
      break;
    }
    case Kind::kEmcy: {
      Emcy e;
      st = decodeEmcy(f, m, e);
      if (st == DecodeStatus::kOk) {
        if (node >= amplifierNodeIndex(0) && node <= amplifierNodeIndex(5)) {
          amp_emcy_[m.axis] = e.error_code;
        } else {
          sensor_emcy_[node] = e.error_code;
        }
        accepted = true;
      }
      break;
    }
    case Kind::kHeartbeat: {
      std::uint8_t state = 0;
      st = decodeHeartbeat(f, m, state);
      if (st == DecodeStatus::kOk) {
        last_heartbeat_ns_[node] = now_ns;
        nmt_state_[node] = state;
        accepted = true;
      }
      break;
    }
    case Kind::kSync:
    case Kind::kAmpRpdo:
    case Kind::kHandRpdo:
    case Kind::kGripperTpdo:  // dispatchGripper
    case Kind::kGripperRpdo:
      break;
  }
  count(st);
  if (accepted) ++rx_.accepted;
}

void CanMaster::sendCommands(const AmplifierCommand (&amps)[protocol::kJoints],
                             const HandCommand& hand) noexcept {
  Frame f;
  for (int j = 0; j < protocol::kJoints; ++j) {
    AmplifierCommand c = amps[j];
    c.sync_counter = sync_counter_;
    if (encodeAmpCommand(j, c, f) != EncodeStatus::kOk ||
        buses_[protocol::kAmplifierBus[j]]->send(f) != SendStatus::kOk) {
      ++rx_.tx_failures;
    }
  }
  HandCommand h = hand;
  h.sync_counter = sync_counter_;
  if (encodeHandCommand(h, f) != EncodeStatus::kOk ||
      buses_[protocol::kHandControllerBus]->send(f) != SendStatus::kOk) {
    ++rx_.tx_failures;
  }
}

DecodeStatus CanMaster::dispatchGripper(const Frame& f, const Message& m, std::int64_t now_ns,
                                        bool& accepted) noexcept {
  DecodeStatus st = DecodeStatus::kWrongId;
  if (m.kind == Kind::kGripperTpdo) {
    GripperStatus s;
    st = decodeGripper(f, s);
    if (st == DecodeStatus::kOk && acceptCounter(s.sync_counter, grip_.counter)) {
      grip_.status = s;
      accepted = true;
    }
  } else if (m.kind == Kind::kEmcy) {
    Emcy e;
    st = decodeEmcy(f, m, e);
    if (st == DecodeStatus::kOk) {
      grip_.emcy = e.error_code;
      accepted = true;
    }
  } else if (m.kind == Kind::kHeartbeat) {
    std::uint8_t state = 0;
    st = decodeHeartbeat(f, m, state);
    if (st == DecodeStatus::kOk) {
      grip_.last_heartbeat_ns = now_ns;
      grip_.nmt_state = state;
      grip_.heard = true;
      accepted = true;
    }
  }
  return st;
}

void CanMaster::sendGripper(const GripperCommand& c) noexcept {
  GripperCommand g = c;
  g.sync_counter = sync_counter_;
  Frame f;
  if (encodeGripperCommand(g, f) != EncodeStatus::kOk ||
      buses_[protocol::kGripperBus]->send(f) != SendStatus::kOk) {
    ++rx_.tx_failures;
  }
}

FaultSet CanSupervisor::check(const CanMaster& m, std::int64_t now_ns) noexcept {
  FaultSet fs;
  const std::uint8_t k = m.sync_counter_;
  for (int b = 0; b < protocol::kBusCount; ++b) {
    if (m.buses_[b]->state() == BusState::kBusOff)
      fs.bus_off = static_cast<std::uint8_t>(fs.bus_off | (1u << b));
  }
  if (fs.bus_off != 0) fs.bits |= kFaultBusOff;
  for (int j = 0; j < protocol::kJoints; ++j) {
    const auto bit = static_cast<std::uint8_t>(1u << j);
    if (m.enc_counter_[j] != k)
      fs.encoder_stale = static_cast<std::uint8_t>(fs.encoder_stale | bit);
    if (m.amp_counter_[j] != k)
      fs.amplifier_stale = static_cast<std::uint8_t>(fs.amplifier_stale | bit);
    if (m.amp_[j].fault() || m.amp_emcy_[j] != 0)
      fs.amplifier_fault = static_cast<std::uint8_t>(fs.amplifier_fault | bit);
    fs.amplifier_emcy[j] = m.amp_emcy_[j];
    if (m.enc_counter_[j] == k && m.sensor_emcy_[encoderNodeIndex(j)] != 0)
      fs.sensor_emcy = static_cast<std::uint16_t>(fs.sensor_emcy | (1u << encoderNodeIndex(j)));
  }
  if (fs.encoder_stale != 0) fs.bits |= kFaultEncoderStale;
  if (fs.amplifier_stale != 0) fs.bits |= kFaultAmplifierStale;
  if (fs.amplifier_fault != 0) fs.bits |= kFaultAmplifierFault;
  if (m.force_counter_ != k) {
    fs.bits |= kFaultForceStale;
  } else if (m.force_.saturated()) {
    fs.bits |= kFaultForceSaturated;
  }
  if (m.sensor_emcy_[kForceNodeIndex] != 0)
    fs.sensor_emcy = static_cast<std::uint16_t>(fs.sensor_emcy | (1u << kForceNodeIndex));
  if (m.sensor_emcy_[kHandNodeIndex] != 0)
    fs.sensor_emcy = static_cast<std::uint16_t>(fs.sensor_emcy | (1u << kHandNodeIndex));
  if (fs.sensor_emcy != 0) fs.bits |= kFaultDeviceEmcy;
  if (m.hand_counter_ != k) {
    fs.bits |= kFaultHandControllerStale;
    if (hand_missing_ < CanMaster::kHandLossCycles) ++hand_missing_;
  } else {
    hand_missing_ = 0;
  }
  if (hand_missing_ >= CanMaster::kHandLossCycles) fs.bits |= kFaultHandControllerLost;
  const std::int64_t timeout_ns = std::int64_t{protocol::kHeartbeatTimeoutUs} * 1000;
  for (int i = 0; i < kNodeCount; ++i) {
    const auto bit = static_cast<std::uint16_t>(1u << i);
    if (now_ns - m.last_heartbeat_ns_[i] > timeout_ns)
      fs.heartbeat_missing = static_cast<std::uint16_t>(fs.heartbeat_missing | bit);
    // Boot-up (0) is the state before the first heartbeat; anything else but operational is a
    // fault.
    if (m.nmt_state_[i] != protocol::kNmtOperational && m.nmt_state_[i] != protocol::kNmtBootUp) {
      fs.not_operational = static_cast<std::uint16_t>(fs.not_operational | bit);
    }
  }
  if (fs.heartbeat_missing != 0) fs.bits |= kFaultHeartbeatMissing;
  if (fs.not_operational != 0) fs.bits |= kFaultNodeNotOperational;
  return fs;
}

ForceCalibration exampleForceCalibration() noexcept {
  ForceCalibration c;
  const double diag[6] = {1.0 / 32, 1.0 / 32, 1.0 / 24, 1.0 / 2000, 1.0 / 2000, 1.0 / 2500};
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 6; ++k) {
      const double coupling = i == k ? 1.0 : 0.03 * (((i + k) % 2 == 0) ? 1.0 : -1.0);
      c.matrix[i][k] = diag[i] * coupling;
    }
    c.bias[i] = 100.0 * (i + 1) - 350.0;
  }
  return c;
}

}  // namespace gcmsc::can
