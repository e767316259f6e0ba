// gcmsc-sim's engine: one task in lockstep simulated time through the whole stack,
//   task file -> GcmscParams -> Gcmsc::step every Cartesian period -> joint setpoints ->
//   JointServo every 1 ms -> amplifiers -> MuJoCo arm + environment -> encoders, F/T sensor ->
//   CAN path (default) or direct path -> GcmscInputs.
// CAN path: every 1 ms the plant state goes through the device emulators and the simulated
// buses of host_sim/can (CanRig) to the drivers (CanMaster); the servo and the primitive read
// the decoded samples, the torque commands go back over the bus to the amplifier emulators,
// whose applied torques drive the plant (CiA 402 cyclic synchronous torque: a command sent in
// cycle k is applied from SYNC k+1, one servo period later than on the direct path). Typed
// faults of CanSupervisor go to the cyclic executive (executive/, one 1 ms frame per servo
// tick), whose stop ends the primitive with the fault's own code (bus_off, amplifier_fault,
// heartbeat_lost, sensor_stale, hand_controller_lost; a frame overrun: deadline_missed). Direct
// path (--direct): the plant's outputs are copied into the core's inputs and the servo torques
// straight to the plant.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/gcmsc/gcmsc.hpp"
#include "core/uplink/messages.hpp"
#include "executive/gripper_command.hpp"
#include "host_sim/plant/arm_plant.hpp"
#include "host_sim/sim/report.hpp"
#include "host_sim/sim/sim_task.hpp"

namespace gcmsc::hostsim {
class CanRig;
}
namespace gcmsc::board {
class Executive;
}

namespace gcmsc::sim {

class SimRunner;

struct RunOptions {
  double cartesian_period_s = 0.0;  ///< 0: the task file's cartesianPeriod
  std::string out_dir;              ///< "" : no files
  bool progress = false;            ///< progress line on stderr
  double settle_s = 0.5;            ///< servo hold + sensor bias before start()
  double max_sim_time_s = 300.0;    ///< safety net: stops with "sim_timeout"
  /// Test hook: called every servo tick before the plant steps (e.g. to inject a fault).
  std::function<void(ArmPlant&, double t)> on_tick;
  bool direct = false;  ///< true: bypass the CAN layer (gcmsc-sim --direct)
  std::string can_log;  ///< CAN path: candump log of every frame ("" : none)
  /// Test hook, CAN path: called every servo tick before the SYNC (e.g. to inject a bus fault
  /// with SimBus::addFault). t = plant time [s], settle included.
  std::function<void(hostsim::CanRig&, double t)> on_can_tick;
  /// Test hook: simulated execution time [ns] the frame's task takes at plant time t (0 when
  /// unset: lockstep). More than the 1 ms frame is a deadline overrun for the executive.
  std::function<std::uint32_t(double t)> extra_task_ns;
  /// Recording hooks (the firmware's door-task self-test records with them): the parameter set
  /// and joints each start() passes to Gcmsc::start, and every Cartesian cycle's inputs,
  /// outputs and result.
  std::function<void(const GcmscParams&, const JointVec<6>& q_start)> on_start;
  std::function<void(const GcmscInputs&, const GcmscOutputs&, GcmscResult)> on_cartesian;
  /// An arm carried over from another scene (a world's scene change, world.hpp): the arm starts
  /// at these joints [rad] instead of the scene's start posture, and the scene's world bodies
  /// are placed relative to the arm's T6 there exactly as they are to T6 at the scene's own
  /// start posture (a simulation convenience: host_sim/envs/worlds.md). Refused
  /// (env_unavailable) for a scene that is not TaskEnv::placeableAtArm().
  std::optional<JointVec<6>> start_q;
  /// Seed of the F/T sensor's white noise (host_sim/plant FtSensorSpec::seed).
  std::uint32_t noise_seed = 1;
  /// The wrist F/T sensor's bias, noise, gain and range (absent: defaultPlantSpec's); its seed
  /// is noise_seed's.
  std::optional<FtSensorSpec> ft;
  /// A payload and joint friction the plant has beyond every model (PlantSpec::arm; the
  /// defaults change nothing).
  ArmVariation arm;
  /// Test hook: called every servo tick with the joint angles the drivers decoded [rad], before
  /// anything reads them (e.g. to make one not finite, as a corrupted sample would be).
  std::function<void(JointVec<6>& q, double t)> on_sensed;
  /// runTask's observer: called after every servo tick with the runner (read-only), outside the
  /// executive's frame and its simulated-time accounting (a view renders from here, a recorder
  /// samples states.csv). Returning false ends the running primitive with operator_stop.
  std::function<bool(const SimRunner&)> observe;
  /// runTask: called after every tick() while the primitive still runs, with whether the tick
  /// was a Cartesian cycle: a live operator's moment (host_sim/live: wall-clock pacing, the
  /// input device sampled at the cycle boundary into SimRunner::operatorScript()).
  std::function<void(SimRunner& r, bool cartesian_cycle)> between_ticks;
};

struct RunResult {
  bool started = false;  ///< false: the task could not start (see error)
  std::string error;     ///< why it did not start, or the simulator fault text
  std::string result;    ///< GcmscResult name, or "sim_diverged", "sim_timeout"
  GcmscResult code = GcmscResult::kIdle;
  double t_end_s = 0.0;  ///< primitive time at the stop
  double env_final = 0.0, env_max = 0.0, env_min = 0.0, env_start = 0.0;
  std::string env_unit;
  double max_force_vel_mm_s = 0.0;
  /// Cycles in which maxForceVel limited force control, per FORCE DOF (x, y, z, rx, ry, rz).
  std::array<std::uint32_t, 6> force_vel_limited_cycles{};
  double max_abs_force_z_n = 0.0;  ///< largest |contact force z| in FORCE seen
  double final_force_z_n = 0.0;
  GcmscStatus status;  ///< final status (monitors)
  double trdel_p_mm = 0.0, trdel_angle_deg = 0.0;
  std::uint32_t cycles = 0;
  double wall_s = 0.0;               ///< wall-clock time of the loop (reported, never asserted)
  double sim_s = 0.0;                ///< simulated time of the loop, settle included
  std::string path = "direct";       ///< "can" or "direct"
  std::string can_fault;             ///< CAN path: names of the typed faults that stopped the run
  std::uint32_t can_fault_bits = 0;  ///< can::FaultSet::bits of that cycle
  unsigned long can_frames = 0;      ///< frames written to the candump log
  std::uint32_t can_cycles = 0;      ///< CAN path: servo cycles on the bus (one SYNC per bus each)
  std::string exec_state = "init";   ///< the executive's state at the end (idle, running, ...)
  std::string stop_cause = "none";   ///< the executive's latched stop cause (bus_off, ...)
  std::uint64_t stop_frame = 0;      ///< executive frames run when the primitive ended (0: none)
  std::string gripper_result;        ///< the last gripper command's result ("": none ran)
  double gripper_width_mm = 0.0;     ///< its final opening
  double gripper_force_n = 0.0;      ///< its final grip force
  /// Virtual force field (reported when it is on or monitored): the tool's smallest and last
  /// distance to an obstacle [mm] and the field's fastest push [mm/s].
  bool field = false;
  double obstacle_min_mm = 1e9, obstacle_final_mm = 1e9, max_field_vel_mm_s = 0.0;
};

/// The simulated arm of gcmsc-sim, stepped one servo period (1 ms) at a time: the scene, the
/// MuJoCo plant, the CAN rig (or the direct path), the joint servo and one gcmsc::Gcmsc. Several
/// primitives may run one after the other on the same plant (gcmsc-sim --remote, gcmsc-umi
/// simulate); between them the servo holds the last setpoint. runTask() is setup(), start(),
/// tick() until !running(), finish().
/// The executive's gripper request of an uplink gripper order (same SI fields).
inline board::GripperRequest gripperRequestOf(const uplink::GripperOrder& o) {
  board::GripperRequest q;
  q.op = o.op == uplink::GripperOp::kClose    ? board::GripperOp::kClose
         : o.op == uplink::GripperOp::kMoveTo ? board::GripperOp::kMoveTo
                                              : board::GripperOp::kOpen;
  q.width_m = o.width_m;
  q.force_limit_n = o.force_limit_n;
  q.speed_m_s = o.speed_m_s;
  q.timeout_s = o.timeout_s;
  return q;
}
/// The uplink's gripper result of the executive's (the same values, in the same order).
inline uplink::GripperResultCode gripperResultCodeOf(board::GripperResult r) {
  static_assert(static_cast<int>(board::GripperResult::kNone) == 0 &&
                    static_cast<int>(board::GripperResult::kRunning) == 1 &&
                    static_cast<int>(board::GripperResult::kReachedWidth) == 2 &&
                    static_cast<int>(board::GripperResult::kClosedOnObject) == 3 &&
                    static_cast<int>(board::GripperResult::kClosedEmpty) == 4 &&
                    static_cast<int>(board::GripperResult::kBlocked) == 5 &&
                    static_cast<int>(board::GripperResult::kTimeout) == 6 &&
                    static_cast<int>(board::GripperResult::kFault) == 7 &&
                    static_cast<int>(board::GripperResult::kAborted) ==
                        static_cast<int>(uplink::kLastGripperResult),
                "the uplink's gripper results follow board::GripperResult");
  return static_cast<uplink::GripperResultCode>(r);
}

class SimRunner {
 public:
  /// scene: the task file whose scene (env, [scene], gripper and [operator] script) the plant
  /// uses (kept by the caller for the runner's lifetime); its parameter set only names the
  /// period of the Cartesian cycles before the first start() (opt.cartesian_period_s overrides
  /// it).
  SimRunner(const SimTask& scene, const RunOptions& opt);
  ~SimRunner();
  SimRunner(const SimRunner&) = delete;
  SimRunner& operator=(const SimRunner&) = delete;

  /// Builds the scene and plant, enables the CAN devices, settles the arm 0.5 s. False: the
  /// reason is in progress().error / .result (env_unavailable, io_error, sensor_fault).
  bool setup();
  /// Starts p from the current measured joints (Gcmsc::start; trSensor from the plant). The
  /// first successful start biases the F/T sensor with p's massProp. Error: nothing moved.
  [[nodiscard]] ValidationError start(const GcmscParams& p);
  /// The hand-controller script of the primitives started from now on (the scene task's
  /// [operator] until then): what the scripted operator does at the simulated hand controller,
  /// offsets at the primitive's own time.
  void setOperator(const taskfile::OperatorScript& script);
  /// The hand-controller script the running primitive reads, for an operator who writes it as
  /// the primitive runs (gcmsc-sim --live, host_sim/live): a change made between tick()s takes
  /// effect at the next Cartesian cycle whose primitive time it covers.
  taskfile::OperatorScript& operatorScript();
  /// The force-reflection torques the hand controller applies now [N m] (zero unless the
  /// running primitive has teleop.forceReflection; CAN path: sent in the hand controller's
  /// RPDO, applied by its emulator while fresh and the dead-man switch is held).
  [[nodiscard]] JointVec<6> handTorques() const;
  /// The gripper action ("none", "close", "open") of the primitives started from now on
  /// (TaskEnv::setGripper; the scene task's [task] gripper until then).
  void setGripper(const std::string& action);
  /// A gripper command on the CAN gripper (a remote site's kGripper), beside the primitive:
  /// checked whole first (an error moves nothing); kBusy while one runs. No gripper fitted
  /// (direct path, a scene without fingers): false, nothing started.
  [[nodiscard]] bool gripperFitted() const;
  [[nodiscard]] board::GripperRequestError startGripper(const board::GripperRequest& r);
  void abortGripper();
  [[nodiscard]] const board::GripperCommand& gripper() const;
  /// The arm's joint angles now [rad] (the plant's true state: what a scene change carries
  /// over).
  [[nodiscard]] JointVec<6> armJoints() const;
  /// Ends the running primitive with cause (Gcmsc::abort).
  void abort(GcmscResult cause);
  /// Ends the running primitive with cause and stops the executive as the card's uplink host
  /// does (board::BoardPrimitiveHost::abort): an orderly stop from the next frame, the servo
  /// holding the measured joints, the torque ramped down, the amplifiers disabled, then idle.
  void stopArm(GcmscResult cause);
  /// One servo period. True if it was a Cartesian cycle (the primitive stepped, or would
  /// have while none runs): the moment for a remote site's tick().
  bool tick();
  /// A primitive is running (and the plant has not diverged, nor hit max_sim_time_s).
  [[nodiscard]] bool running() const;
  /// The plant diverged (sim_diverged): nothing more can run.
  [[nodiscard]] bool faulted() const;
  /// Plant time [s], settle included.
  [[nodiscard]] double time() const;
  /// The environment's coordinate now (door angle [deg], ...; progress().env_unit).
  [[nodiscard]] double envValue() const;
  [[nodiscard]] const Gcmsc& primitive() const;
  [[nodiscard]] const GcmscStatus& status() const;
  /// The plant (nullptr before setup()): its model text and state, read-only (host_sim/view).
  [[nodiscard]] const ArmPlant* plant() const;
  /// The joint servo's current reference [rad] (what it holds after a stop).
  [[nodiscard]] const JointVec<6>& servoReference() const;
  /// The card restarts (power loss, reset): the primitive and the executive lose their state and
  /// come back as at boot (executive idle, amplifiers disabled, no primitive), the servo holding
  /// the measured joints. A primitive that was running is cut short: progress().result is
  /// "card_restart".
  void restartCard();
  /// The cyclic executive (its state, stop cause and task accounting).
  [[nodiscard]] const board::Executive& executive() const;
  /// Executive frames (servo ticks) run since setup.
  [[nodiscard]] std::uint64_t frames() const;
  /// The statistics so far (of the current or last primitive), and the setup failure.
  [[nodiscard]] const RunResult& progress() const;
  /// Closes the files and returns the result of the last primitive (result.json written).
  RunResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend RunResult runTask(const SimTask& task, const RunOptions& opt);
};

/// Runs a loaded task. Files are written to opt.out_dir when it is set (log.csv as the loop
/// goes, result.json at the end, also after a simulator fault).
RunResult runTask(const SimTask& task, const RunOptions& opt);

}  // namespace gcmsc::sim
