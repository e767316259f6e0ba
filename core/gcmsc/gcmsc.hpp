// The GCMSC task primitive (paper Sec. III-VI): one object, started with a validated parameter
// set, stepped once per Cartesian cycle, ending with exactly one result code.
//
// Interface stability: the executive, host_sim, gcmsc-replay and the uplink code against this
// header. Changes are additive only (further result codes are appended, result.hpp).
//
// Use:
//   static gcmsc::Gcmsc prim{gcmsc::puma560::model()};        // the PUMA 560
//   static gcmsc::GcmscT<gcmsc::GeneralArm<7>> arm7{model7};  // any DH arm (arm_interface.hpp)
//   if (auto e = prim.start(params, q_now); !e.ok()) { report(e); }   // nothing moved
//   every cartesianPeriod:  GcmscResult r = prim.step(in, out);       // out.q_cmd -> servo
//                           if (r != GcmscResult::kRunning) { ... prim.status() ... }
// No heap, no exceptions, no clock: time advances by params.system.cartesianPeriod per step().
#pragma once

#include <cstdint>

#include "core/arm/arm_interface.hpp"
#include "core/arm/arm_model.hpp"
#include "core/config.hpp"
#include "core/eigen.hpp"
#include "core/gcmsc/params.hpp"
#include "core/gcmsc/result.hpp"

namespace gcmsc {

/// One Cartesian cycle's inputs (N: the arm's joints).
template <int N>
struct GcmscInputsT {
  JointVec<N> q = JointVec<N>::Zero();  ///< measured joint angles [rad]
  /// Wrist F/T reading in SENSOR: wrench the load exerts on the sensor [N, N m].
  Vec6 wrench = Vec6::Zero();
  bool wrench_valid = false;
  double wrench_age = 0.0;                 ///< age of the F/T sample [s]
  JointVec<6> hand = JointVec<6>::Zero();  ///< hand-controller joint angles [rad]
  bool hand_valid = false;
  double hand_age = 0.0;  ///< [s]
  bool operator_stop = false;
  /// The operator ends the motion (the hand controller's end button): a teleoperating primitive
  /// stops with kOperatorEnd, a normal end; ignored when teleoperation is off.
  bool operator_end = false;
  bool sensor_fault = false;  ///< any driver-reported fault of a sensor the primitive uses
};

/// One Cartesian cycle's outputs. While stopped the setpoints hold their last value.
template <int N>
struct GcmscOutputsT {
  JointVec<N> q_cmd = JointVec<N>::Zero();  ///< joint setpoints [rad] (to the joint servo)
  Transform trTn = Transform::Identity();   ///< commanded BASE -> TN
  Transform trDel = Transform::Identity();  ///< accumulated sensor-based motion
  Transform trDrive = Transform::Identity();
  /// Contact wrench (load weight removed) at FORCE, in FORCE, by rigid-body transformation
  /// [N, N m]; what forceThreshold/torqueThreshold monitor.
  Vec6 contact_force = Vec6::Zero();
  /// Contact wrench in SENSE after the dead zone: what force control compares with
  /// forceSetpoints in FORCE's DOFs (paper IV.B) [N, N m].
  Vec6 sense_force = Vec6::Zero();
  /// Bit i: maxForceVel(i) limited force control's perturbation along FORCE DOF i this cycle
  /// (0 when force control is off): shows where a velocity limit shapes the motion.
  std::uint8_t force_vel_limited = 0;
  /// Force reflection: hand-controller joint torques [N m] (zero when off).
  JointVec<6> hand_torque = JointVec<6>::Zero();
  GcmscSegment segment = GcmscSegment::kIdle;
  double segment_time = 0.0;  ///< time since the segment began [s]
};

/// Status report, refreshed every step() (paper V: "contact forces and joint angles").
template <int N>
struct GcmscStatusT {
  GcmscSegment segment = GcmscSegment::kIdle;
  GcmscResult result = GcmscResult::kIdle;
  std::uint32_t cycle = 0;    ///< steps since start()
  double time = 0.0;          ///< since start() [s]
  double segment_time = 0.0;  ///< since the segment began [s]
  Transform trDel = Transform::Identity();
  Transform trTn = Transform::Identity();  ///< commanded
  Vec6 contact_force = Vec6::Zero();       ///< in FORCE, as GcmscOutputs::contact_force
  JointVec<N> q = JointVec<N>::Zero();     ///< measured
  JointVec<N> q_cmd = JointVec<N>::Zero();
  GcmscMonitor nearest_monitor = GcmscMonitor::kNone;
  double nearest_ratio = 0.0;  ///< its value / threshold (>= 1 fires); 0 if none enabled
  /// Termination conditions currently satisfied (select_bit), valid once the window is full.
  std::uint8_t conditions_met = 0;
  bool window_full = false;
  /// Virtual force field (when on or monitored): the tool's nearest distance to an obstacle
  /// [m] (1e6 when none is computed) and the field's push this cycle, in BASE [m/s].
  double obstacle_distance = 1e6;
  Vec3 field_vel = Vec3::Zero();
};

using GcmscInputs = GcmscInputsT<config::kArmJoints>;
using GcmscOutputs = GcmscOutputsT<config::kArmJoints>;
using GcmscStatus = GcmscStatusT<config::kArmJoints>;

}  // namespace gcmsc

#include "core/gcmsc/gcmsc_state.hpp"

namespace gcmsc {

/// The primitive over an arm (core/arm/arm_interface.hpp: PumaArm, GeneralArm<N>). Instantiated
/// in gcmsc.cpp for PumaArm, GeneralArm<6> and GeneralArm<7>.
template <class Arm>
class GcmscT {
 public:
  static constexpr int kJoints = Arm::kJoints;
  static constexpr int N = kJoints;
  using Inputs = GcmscInputsT<N>;
  using Outputs = GcmscOutputsT<N>;
  using Status = GcmscStatusT<N>;
  using Params = GcmscParamsT<N>;

  /// @param arm the manipulator (PUMA 560: puma560::model()); copied.
  explicit GcmscT(const ArmModel<N>& arm);

  /// Validates p and the start configuration, then arms the nominal segment. On error returns
  /// the failing field and reason and changes nothing (a running motion keeps running).
  /// @param q_now current measured joint angles [rad]
  [[nodiscard]] ValidationError start(const Params& p, const JointArg<N>& q_now);

  /// One Cartesian cycle. Returns kRunning while active, else the (sticky) stopping cause.
  /// When not running, out holds the last setpoints.
  [[nodiscard]] GcmscResult step(const Inputs& in, Outputs& out);

  /// Operator stop: the next step() returns kOperatorStop (immediately effective).
  void stop() { abort(GcmscResult::kOperatorStop); }
  /// External stop with the given cause (kDeadlineMissed, kLinkLoss, kAborted, ...). Ignored
  /// when not running. A non-stopping code (kIdle/kRunning) is turned into kAborted.
  void abort(GcmscResult cause);

  [[nodiscard]] bool running() const { return status_.result == GcmscResult::kRunning; }
  [[nodiscard]] GcmscResult result() const { return status_.result; }
  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] const Params& params() const { return params_; }
  [[nodiscard]] const ArmModel<N>& arm() const { return arm_.model(); }

 private:
  struct StartPoses;  // the poses start() checks (gcmsc.cpp)
  struct Cycle;       // one cycle's intermediate values (gcmsc.cpp)

  [[nodiscard]] ValidationError checkStart(const Params& p, const JointArg<N>& q_now,
                                           StartPoses& poses) const;
  void armState(const JointArg<N>& q_now, const StartPoses& poses);

  // The steps of one running cycle, in order; a step that stops the primitive returns false.
  void stepRunning(const Inputs& in, Outputs& out);
  [[nodiscard]] bool checkInputs(const Inputs& in);
  void advanceClock(const Inputs& in, Cycle& c);
  void measure(const Inputs& in, Cycle& c, Outputs& out);
  void fuseSources(const Inputs& in, Cycle& c);
  void teleopMotion(const Inputs& in, Cycle& c, Vec6& d_sum);
  void fieldMotion(Cycle& c, Vec6& d_sum);
  [[nodiscard]] bool applyThresholdMonitors(Cycle& c);
  [[nodiscard]] bool commandJoints(const Cycle& c, Outputs& out);
  void stepSegment(const Cycle& c);

  [[nodiscard]] JointVec<N> nullSpaceSeed(const Cycle& c) const;

  Arm arm_;
  Params params_;
  GcmscStateT<N> state_;
  Status status_;
};

/// The PUMA 560 primitive of the paper.
using Gcmsc = GcmscT<PumaArm>;

}  // namespace gcmsc
