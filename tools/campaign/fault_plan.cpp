#include "tools/campaign/fault_plan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "drivers/devices/can_master.hpp"
#include "tools/campaign/fault_run.hpp"

namespace gcmsc::campaign {

const std::vector<FaultClass>& faultClasses() {
  using I = Inject;
  using D = Device;
  static const std::vector<FaultClass> k = {
      {"encoder_mute", I::kMute, D::kEncoder, "sensor_stale", "sensor_stale"},
      {"amplifier_mute", I::kMute, D::kAmplifier, "sensor_stale", "sensor_stale"},
      {"force_mute", I::kMute, D::kForce, "sensor_stale", "sensor_stale"},
      {"hand_controller_loss", I::kMute, D::kHand, "hand_controller_lost", "hand_controller_lost",
       true},
      {"encoder_frozen", I::kFrozen, D::kEncoder, "sensor_stale", "sensor_stale"},
      {"amplifier_frozen", I::kFrozen, D::kAmplifier, "sensor_stale", "sensor_stale"},
      {"force_frozen", I::kFrozen, D::kForce, "sensor_stale", "sensor_stale"},
      {"hand_controller_frozen", I::kFrozen, D::kHand, "hand_controller_lost",
       "hand_controller_lost", true},
      {"encoder_invalid", I::kInvalid, D::kEncoder, "sensor_stale", "sensor_stale"},
      {"amplifier_fault", I::kAmplifierFault, D::kAmplifier, "amplifier_fault", "amplifier_fault"},
      {"heartbeat_missing", I::kNoHeartbeat, D::kAnyNode, "heartbeat_lost", "heartbeat_lost"},
      {"node_not_operational", I::kNotOperational, D::kAnyNode, "heartbeat_lost", "heartbeat_lost"},
      {"sensor_emcy", I::kSensorEmcy, D::kAnyNode, "sensor_fault", "task_fault"},
      {"force_spike", I::kForceSpike, D::kForce, "sensor_fault", "task_fault"},
      {"bus_off_recovery", I::kBusOff, D::kBus, "bus_off", "bus_off"},
      {"deadline_overrun", I::kOverrun, D::kNone, "deadline_missed", "deadline_missed"},
      {"joint_nan", I::kJointNan, D::kEncoder, "sensor_fault", "task_fault"},
      {"card_restart", I::kCardRestart, D::kNone, "card_restart", "none"},
      {"link_dropout", I::kLinkDropout, D::kNone, "-", "none", false, true},
      {"link_loss_return", I::kLinkLossReturn, D::kNone, "link_loss", "stop_requested"},
      {"link_loss_permanent", I::kLinkLossPermanent, D::kNone, "link_loss", "stop_requested"},
      {"station_restart", I::kStationRestart, D::kNone, "link_loss", "stop_requested"},
      {"card_restart_sequence", I::kCardRestartSequence, D::kNone, "card_restart", "none"},
  };
  return k;
}

Draw drawRun(std::uint64_t seed, std::size_t n_tasks, const std::vector<std::size_t>& teleop) {
  std::mt19937_64 rng(seed);
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  Draw d;
  d.seed = seed;
  d.klass = pick(faultClasses().size());
  const FaultClass& c = faultClasses()[d.klass];
  const bool hand = c.hand_only || c.device == Device::kAnyNode;
  d.task = hand && !teleop.empty() && pick(2) == 0 ? teleop[pick(teleop.size())] : pick(n_tasks);
  switch (c.device) {
    case Device::kEncoder:
    case Device::kAmplifier:
      d.index = static_cast<int>(pick(6));
      break;
    case Device::kAnyNode:
      // Sensor EMCYs come from the encoders, the F/T sensor and the hand controller.
      d.index = c.inject == Inject::kSensorEmcy ? std::array<int, 8>{0,
                                                                     1,
                                                                     2,
                                                                     3,
                                                                     4,
                                                                     5,
                                                                     can::kForceNodeIndex,
                                                                     can::kHandNodeIndex}[pick(8)]
                                                : static_cast<int>(pick(can::kNodeCount));
      break;
    case Device::kBus:
      d.index = static_cast<int>(pick(3));
      break;
    default:
      break;
  }
  d.u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  d.v = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  return d;
}

std::string deviceName(const FaultClass& c, int index) {
  switch (c.device) {
    case Device::kEncoder:
      return "encoder " + std::to_string(index + 1);
    case Device::kAmplifier:
      return "amplifier " + std::to_string(index + 1);
    case Device::kForce:
      return "F/T sensor";
    case Device::kHand:
      return "hand controller";
    case Device::kBus:
      return "bus " + std::to_string(index);
    case Device::kAnyNode:
      if (index < 6) return "encoder " + std::to_string(index + 1);
      if (index < 12) return "amplifier " + std::to_string(index - 5);
      return index == can::kForceNodeIndex ? "F/T sensor" : "hand controller";
    case Device::kNone:
      break;
  }
  return "-";
}

void judgeEnd(const FaultClass& c, const sim::RunResult& r, const Standalone& s, int known_tick,
              int stop_tick, double env_tol, Outcome& out, std::vector<std::string>& why) {
  if (out.concerns) {
    out.cycles = known_tick < 0 ? -1 : stop_tick - known_tick + 1;
    if (r.result != c.result) why.push_back("result " + r.result);
    if (r.stop_cause != c.stop_cause) why.push_back("stop cause " + r.stop_cause);
    if (out.cycles < 1 || out.cycles > kMaxStopCycles)
      why.push_back("stopped " + std::to_string(out.cycles) + " cycles after it was known");
    return;
  }
  if (r.result != s.r.result) why.push_back("did not carry on: result " + r.result);
  const double range = std::max(5.0, std::fabs(s.r.env_max - s.r.env_min));
  if (std::fabs(r.env_final - s.r.env_final) > env_tol * range)
    why.push_back("env_final " + std::to_string(r.env_final) + ", standalone " +
                  std::to_string(s.r.env_final));
}

}  // namespace gcmsc::campaign
