// The fault campaign's classes (gcmsc-faults, README.md): what each injects, where, and which
// result code and executive stop cause a controls engineer expects of it; a run's draw (task,
// class, device, time) from its seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gcmsc::campaign {

enum class Inject : std::uint8_t {
  kMute,            ///< a node sends nothing
  kFrozen,          ///< a node repeats one PDO (value and SYNC counter)
  kInvalid,         ///< the encoder flags its position invalid
  kAmplifierFault,  ///< an amplifier enters its fault state (EMCY 0x2310)
  kNoHeartbeat,     ///< a node's heartbeat stops (its PDOs go on)
  kNotOperational,  ///< a node's heartbeat reports pre-operational
  kSensorEmcy,      ///< a sensor node sends an EMCY
  kForceSpike,      ///< one F/T sample far beyond the gauges' range (saturated)
  kBusOff,          ///< the controller's port goes bus-off; restarted 10 cycles after the stop
  kOverrun,         ///< one frame's task takes 1.5 ms of a 1 ms frame
  kJointNan,        ///< one decoded joint angle is not finite
  kCardRestart,     ///< the card restarts (SimRunner::restartCard)
  // The uplink classes: the task's primitive is a station's sequence over the link.
  kLinkDropout,         ///< the link drops every datagram for less than the link timeout
  kLinkLossReturn,      ///< ... for longer than the link timeout, then comes back
  kLinkLossPermanent,   ///< ... from then on
  kStationRestart,      ///< the station's process dies; a new run starts a moment later
  kCardRestartSequence  ///< the card and its remote site restart during the station's sequence
};

/// The classes run through a station and the card's RemoteSite (uplink_faults.cpp).
constexpr bool isUplink(Inject i) {
  return i == Inject::kLinkDropout || i == Inject::kLinkLossReturn ||
         i == Inject::kLinkLossPermanent || i == Inject::kStationRestart ||
         i == Inject::kCardRestartSequence;
}

/// Which device a fault hits.
enum class Device : std::uint8_t { kNone, kEncoder, kAmplifier, kForce, kHand, kAnyNode, kBus };

struct FaultClass {
  const char* name;
  Inject inject;
  Device device;
  const char* result;      ///< the primitive's result (or the runner's "card_restart")
  const char* stop_cause;  ///< the executive's latched stop cause
  /// A hand-controller fault: it concerns the task only while it teleoperates; otherwise the
  /// task must carry on to its standalone result.
  bool hand_only = false;
  /// It never concerns the task: the task must carry on (a link dropout shorter than the link
  /// timeout).
  bool carry_on = false;
};

const std::vector<FaultClass>& faultClasses();

/// One run's draw.
struct Draw {
  std::uint64_t seed = 0;
  std::size_t task = 0;   ///< index into the task list
  std::size_t klass = 0;  ///< index into faultClasses()
  int index = 0;          ///< joint 0-5, node index 0-13 (can_master.hpp), or bus 0-2
  double u = 0.0;         ///< where in the task the fault comes, 0..1
  double v = 0.0;         ///< uplink classes: how long the outage or the station's restart, 0..1
};

/// The draw of seed: the class uniformly; a hand-controller class on a teleoperating task (teleop
/// lists them) half of the time; any task otherwise; the device index and u uniformly.
Draw drawRun(std::uint64_t seed, std::size_t n_tasks, const std::vector<std::size_t>& teleop);

/// "encoder 3", "bus 1", "node 13 (hand controller)", ...
std::string deviceName(const FaultClass& c, int index);

}  // namespace gcmsc::campaign
