#include "host_sim/sim/runner.hpp"

#include <filesystem>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "core/geometry/geometry.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/servo/joint_servo.hpp"
#include "executive/driver_faults.hpp"
#include "executive/executive.hpp"
#include "executive/primitive_stop.hpp"
#include "drivers/devices/can_master.hpp"
#include "host_sim/can/can_rig.hpp"
#include "host_sim/can/candump_log.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/envs/scene_util.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kServoPeriod = 0.001;  // [s] paper Sec. VII
// Joint servo bandwidth: stiff enough that Coulomb friction (joint 1: 26 N m at the joint) leaves
// sub-millimetre tracking errors, slow enough for the 1 ms servo (w dt = 0.13).
constexpr double kServoBandwidthHz = 30.0;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
// CAN path: cycles allowed for the CiA 402 enable sequence (with the brakes on, plant frozen).
constexpr int kEnableCycles = 200;
// The executive's minor frame = one servo tick; the sim's one task (sense, primitive, servo,
// plant) must finish within it. Lockstep: the task takes no simulated time unless a test adds
// some (RunOptions::extra_task_ns), so only a forced overrun misses the deadline.
constexpr std::uint32_t kFrameNs = 1'000'000;

/// One servo cycle's sensor samples, from the plant (direct) or the drivers (CAN).
struct Sample {
  JointVec<6> q = JointVec<6>::Zero();
  Vec6 ft = Vec6::Zero();
  bool ft_ok = false;
  double ft_age = 0.0;
  JointVec<6> hand = JointVec<6>::Zero();
  bool hand_ok = false;
  double hand_age = 0.0;
};

/// The wrench a load of mass m with centre of mass com (TN) exerts on the sensor through its
/// weight, in SENSOR axes at the SENSOR origin (the core's F/T convention).
Vec6 loadWeightOnSensor(double m, const Vec3& com_tn, const Transform& world_sensor,
                        const Transform& tr_sensor) {
  const Vec3 f_world(0.0, 0.0, -puma560::kGravity * m);
  const Vec3 f = world_sensor.linear().transpose() * f_world;
  const Vec3 c = tr_sensor.inverse() * com_tn;
  Vec6 w;
  w << f, c.cross(f);
  return w;
}

void writePose(std::FILE* f, const Transform& t) {
  const Vec3 p = t.translation() * 1000.0;
  const Vec3 r = rotationVector(t.linear()) * kRadToDeg;
  std::fprintf(f, ",%.4f,%.4f,%.4f,%.5f,%.5f,%.5f", p.x(), p.y(), p.z(), r.x(), r.y(), r.z());
}

bool makeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return std::filesystem::is_directory(dir, ec);
}

void writeResult(const std::string& dir, const std::string& json) {
  if (dir.empty()) return;
  std::FILE* f = std::fopen((dir + "/result.json").c_str(), "w");
  if (f) {
    std::fputs(json.c_str(), f);
    std::fclose(f);
  }
}

/// A scene built around an arm carried over from another scene (RunOptions::start_q): the arm
/// starts at q, and the scene's world bodies sit in a body at D = T6(q) T6(q_scene)^-1, so they
/// are placed relative to T6(q) as the scene places them relative to T6 at its own start
/// posture. Everything else is the scene's own.
class AnchoredEnv final : public TaskEnv {
 public:
  AnchoredEnv(std::unique_ptr<TaskEnv> in, const ArmModel<6>& arm, const JointVec<6>& q)
      : in_(std::move(in)), q_(q) {
    d_ = forwardKinematics(arm, q) * forwardKinematics(arm, in_->startJoints()).inverse();
  }
  const char* name() const override { return in_->name(); }
  JointVec<6> startJoints() const override { return q_; }
  SceneSpec scene(const ArmModel<6>& arm) const override {
    SceneSpec s = in_->scene(arm);
    if (!s.worldbody_xml.empty()) {
      s.worldbody_xml = "    <body name=\"world_anchor\" " + posQuat(d_) + ">\n" + s.worldbody_xml +
                        "    </body>\n";
    }
    return s;
  }
  bool bind(MujocoSim& sim, std::string* error) override { return in_->bind(sim, error); }
  void setInitialState(MujocoSim& sim) override { in_->setInitialState(sim); }
  void beginHold(MujocoSim& sim) override { in_->beginHold(sim); }
  void hold(MujocoSim& sim) override { in_->hold(sim); }
  void start(MujocoSim& sim) override { in_->start(sim); }
  void setGripper(const std::string& action) override { in_->setGripper(action); }
  bool placeableAtArm() const override { return in_->placeableAtArm(); }
  double settleSeconds() const override { return in_->settleSeconds(); }
  void applyForces(MujocoSim& sim) override { in_->applyForces(sim); }
  double env(const MujocoSim& sim) const override { return in_->env(sim); }
  const char* envUnit() const override { return in_->envUnit(); }
  double loadMass(const ArmModel<6>& arm) const override { return in_->loadMass(arm); }
  Vec3 loadCom(const ArmModel<6>& arm) const override { return in_->loadCom(arm); }

 private:
  std::unique_ptr<TaskEnv> in_;
  JointVec<6> q_;
  Transform d_ = Transform::Identity();
};

}  // namespace

std::string canFaultNames(std::uint32_t bits) {
  static constexpr struct {
    std::uint32_t bit;
    const char* name;
  } kNames[] = {{can::kFaultEncoderStale, "encoder_stale"},
                {can::kFaultAmplifierStale, "amplifier_stale"},
                {can::kFaultAmplifierFault, "amplifier_fault"},
                {can::kFaultForceStale, "force_stale"},
                {can::kFaultForceSaturated, "force_saturated"},
                {can::kFaultHeartbeatMissing, "heartbeat_missing"},
                {can::kFaultNodeNotOperational, "node_not_operational"},
                {can::kFaultBusOff, "bus_off"},
                {can::kFaultHandControllerLost, "hand_controller_lost"},
                {can::kFaultHandControllerStale, "hand_controller_stale"},
                {can::kFaultDeviceEmcy, "device_emcy"}};
  std::string out;
  for (const auto& n : kNames) {
    if ((bits & n.bit) == 0) continue;
    if (!out.empty()) out += '+';
    out += n.name;
  }
  return out;
}

std::string resultJson(const taskfile::Task& task, const RunResult& r, double period_s) {
  char b[4096];
  const GcmscStatus& s = r.status;
  std::snprintf(
      b, sizeof b,
      "{\n  \"task\": \"%s\",\n  \"env\": \"%s\",\n  \"result\": \"%s\",\n"
      "  \"started\": %s,\n  \"error\": \"%s\",\n  \"path\": \"%s\",\n"
      "  \"can_fault\": \"%s\",\n  \"can_fault_bits\": %u,\n  \"can_frames\": %lu,\n"
      "  \"can_cycles\": %u,\n  \"exec_state\": \"%s\",\n  \"stop_cause\": \"%s\",\n"
      "  \"stop_frame\": %llu,\n  \"cartesian_period_ms\": %.0f,\n"
      "  \"t_end_s\": %.3f,\n  \"env_unit\": \"%s\",\n  \"env_start\": %.4f,\n"
      "  \"env_final\": %.4f,\n  \"env_max\": %.4f,\n  \"env_min\": %.4f,\n"
      "  \"max_force_vel_mm_s\": %.4f,\n  \"max_abs_force_z_n\": %.4f,\n"
      "  \"final_force_z_n\": %.4f,\n  \"monitors\": {\n    \"trdel_p_mm\": %.4f,\n"
      "    \"trdel_angle_deg\": %.4f,\n    \"contact_force_n\": %.4f,\n"
      "    \"contact_torque_nmm\": %.4f,\n    \"nearest_monitor\": \"%s\",\n"
      "    \"nearest_ratio\": %.4f,\n    \"conditions_met\": %u,\n    \"window_full\": %s\n  },\n"
      "  \"cycles\": %u,\n  \"sim_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"speed_x_real_time\": "
      "%.1f\n}\n",
      task.name.c_str(), task.env.c_str(), r.result.c_str(), r.started ? "true" : "false",
      r.error.c_str(), r.path.c_str(), r.can_fault.c_str(), static_cast<unsigned>(r.can_fault_bits),
      r.can_frames, static_cast<unsigned>(r.can_cycles), r.exec_state.c_str(), r.stop_cause.c_str(),
      static_cast<unsigned long long>(r.stop_frame), period_s * 1000.0, r.t_end_s,
      r.env_unit.c_str(), r.env_start, r.env_final, r.env_max, r.env_min, r.max_force_vel_mm_s,
      r.max_abs_force_z_n, r.final_force_z_n, r.trdel_p_mm, r.trdel_angle_deg,
      s.contact_force.head<3>().norm(), s.contact_force.tail<3>().norm() * 1000.0,
      toString(s.nearest_monitor), s.nearest_ratio, static_cast<unsigned>(s.conditions_met),
      s.window_full ? "true" : "false", r.cycles, r.sim_s, r.wall_s,
      r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0);
  return b;
}

/// The executive's clock in simulated time: frame starts come from the frame number, a task's
/// execution time is whatever a test hook adds.
struct SimClock final : board::TimeSource {
  std::uint64_t t = 0;
  std::uint64_t nowNs() override { return t; }
  void waitUntilNs(std::uint64_t t_ns) override {
    if (t_ns > t) t = t_ns;
  }
};

/// The executive's safety outputs in host_sim. holdPosition() freezes the servo's setpoint where
/// it is (the arm comes to rest there). The torque scale and the amplifier switch are recorded,
/// not applied: the plant has no brake model, so host_sim keeps the servo holding after the
/// executive's safe stop where the real arm's brakes would hold it.
struct SimSafety final : board::ArmSafetyPort {
  JointServo<6>* servo = nullptr;
  bool amps_enabled = false;
  double torque_scale = 0.0;
  void setAmplifiersEnabled(bool on) override { amps_enabled = on; }
  void holdPosition() override {
    if (servo) servo->setTarget(servo->reference(), kServoPeriod);
  }
  void setTorqueScale(double scale) override { torque_scale = scale; }
};

// The runner's state: everything runTask() kept in locals, so that the loop can be stepped one
// servo tick at a time (gcmsc-sim --remote, gcmsc-umi simulate) as well as run to the end.
struct SimRunner::Impl {
  const taskfile::Task& task;
  RunOptions opt;
  RunResult rr;
  const ArmModel<6> arm = puma560::model();
  double period = 0.0;  ///< Cartesian period of the current (or last) primitive [s]
  std::unique_ptr<TaskEnv> env;
  std::unique_ptr<ArmPlant> plant;
  std::FILE* log = nullptr;
  bool log_header = false;
  std::unique_ptr<hostsim::CanRig> rig;
  std::unique_ptr<hostsim::CandumpLogger> can_logger;
  std::FILE* can_log = nullptr;
  std::int64_t t_ns = 0;  // bus time of the next SYNC
  // The scripted operator moves the hand controller from its home posture (tasks/README.md):
  // the scene task's [operator] script, or the one setOperator() gave.
  const JointVec<6> hand0 = handControllerHome();
  taskfile::OperatorScript op;
  std::unique_ptr<JointServo<6>> servo;
  std::chrono::steady_clock::time_point wall0;
  SimFault fault = SimFault::kNone;
  Vec6 settle_mean = Vec6::Zero();
  bool have_settle_mean = false;
  bool biased = false;
  bool hand_in_use = true;  ///< the running primitive teleoperates (hand-controller faults stop it)
  Vec6 bias = Vec6::Zero();
  std::unique_ptr<Gcmsc> prim;
  // The cyclic executive (executive/, the board's code): one task per 1 ms frame; driver
  // faults and deadline overruns stop the primitive through it.
  SimClock clock;
  SimSafety safety;
  board::TaskSpec tasks[1] = {};
  std::unique_ptr<board::Executive> exec;
  std::uint64_t frame = 0;
  // Per primitive.
  int ticks_per_cycle = 1;
  Transform tr_nom = Transform::Identity(), tr_force = Transform::Identity();
  Transform force0 = Transform::Identity(), nom0 = Transform::Identity();
  std::size_t vel_window = 1;
  std::deque<Vec3> trdel_hist;
  GcmscOutputs out;
  GcmscResult res = GcmscResult::kIdle;
  double next_progress = 0.0;
  std::uint64_t tick = 0;
  bool timed_out = false;
  bool cycle = false;  ///< the last tick() ran a Cartesian cycle
  /// The tick in which a primitive ended stopped after its sensing (runTask ends there); the
  /// next step() or start() completes it (servo, bus cycle, plant step) with this sample.
  bool pending = false;
  Sample pending_smp;

  Impl(const taskfile::Task& t, const RunOptions& o) : task(t), opt(o), op(t.operator_script) {
    period =
        opt.cartesian_period_s > 0.0 ? opt.cartesian_period_s : task.params.system.cartesianPeriod;
  }
  ~Impl() {
    finishCanLog();
    if (log) std::fclose(log);
  }

  /// This cycle's typed faults that concern the primitive (board::relevantFaults: hand-controller
  /// faults only while it teleoperates).
  can::FaultSet faults() const { return board::relevantFaults(rig->faults(), hand_in_use); }

  // Sensors of one servo cycle. CAN path: SYNC, devices sample the plant, drivers decode;
  // returns true when CanSupervisor reports a typed fault that concerns the primitive.
  bool sense(double t_task, Sample& smp) {
    const JointVec<6> hand_q = hand0 + op.offsetAt(t_task);
    if (!rig) {
      smp.q = plant->measuredJoints();
      smp.ft = plant->ftReading();
      smp.ft_ok = smp.ft.allFinite() && !plant->ftSaturated();
      smp.ft_age = plant->ftAge();
      smp.hand = hand_q;
      smp.hand_ok = true;
      smp.hand_age = 0.0;
      return false;
    }
    if (opt.on_can_tick) opt.on_can_tick(*rig, plant->time());
    hostsim::CanPlantState ps;
    const JointVec<6> qm = plant->measuredJoints();
    const JointVec<6> qd = plant->trueRates();
    const Vec6& w = plant->ftReading();
    for (int i = 0; i < 6; ++i) {
      ps.q[i] = qm(i);
      ps.qd[i] = qd(i);
      ps.wrench_sensor[i] = w(i);
      ps.hc_q[i] = hand_q(i);
    }
    rig->beginCycle(t_ns, ps);
    ++rr.can_cycles;
    const can::CanMaster& m = rig->master();
    const can::FaultSet& f = rig->faults();
    for (int i = 0; i < 6; ++i) {
      smp.q(i) = m.encoder(i).angle_rad;
      smp.ft(i) = m.force().wrench[i];
      smp.hand(i) = m.hand().angles_rad[i];
    }
    const double delivery = static_cast<double>(rig->now() - t_ns) * 1e-9;
    smp.ft_ok = !f.has(can::kFaultForceStale) && !m.force().saturated() && !m.force().raw.error;
    smp.ft_age = plant->ftAge() + delivery;
    smp.hand_ok = m.hand().dead_man && !m.hand().error && !f.has(can::kFaultHandControllerStale) &&
                  !f.has(can::kFaultHandControllerLost);
    smp.hand_age = delivery;
    return faults().any();
  }
  // Torque commands of this cycle. CAN path: RPDOs to the amplifiers (enable sequence in the
  // controlword), the bus runs to the next SYNC; returns the torques the amplifiers apply.
  JointVec<6> command(const JointVec<6>& tau) {
    if (!rig) return tau;
    can::AmplifierCommand amps[6];
    for (int j = 0; j < 6; ++j) {
      amps[j].controlword = can::enableControlword(rig->master().amplifier(j).statusword);
      // Within the amplifier's limit (also inside TargetTorque's wire range); beyond it the
      // amplifier would clamp anyway.
      amps[j].torque_nm = std::max(-hostsim::AmplifierEmu::kTorqueLimitNm,
                                   std::min(hostsim::AmplifierEmu::kTorqueLimitNm, tau(j)));
    }
    can::HandCommand hc;  // gcmsc-sim has no force reflection: disabled, zero torques
    rig->endCycle(amps, hc);
    t_ns += hostsim::CanRig::kPeriodNs;
    const hostsim::CanActuation a = rig->actuation();
    JointVec<6> applied;
    for (int j = 0; j < 6; ++j) applied(j) = a.joint_torque_nm[j];
    return applied;
  }
  void finishCanLog() {
    if (can_logger) rr.can_frames = can_logger->lines();
    if (rig) rig->setSink(nullptr);
    if (can_log) std::fclose(can_log);
    can_log = nullptr;
  }
  /// Ends a failed setup or start: files closed, result.json written.
  void failEarly() {
    finishCanLog();
    if (log) std::fclose(log);
    log = nullptr;
    writeResult(opt.out_dir, resultJson(task, rr, period));
  }

  bool setup();
  ValidationError start(const GcmscParams& p);
  void step();
  void actuate(const Sample& smp);
  void completePending() {
    if (!pending) return;
    pending = false;
    actuate(pending_smp);
  }
  void frameTask();
  static void servoTask(void* ctx) { static_cast<Impl*>(ctx)->frameTask(); }
  RunResult finish();
};

bool SimRunner::Impl::setup() {
  std::string err;
  EnvOptions eo;
  eo.task = task.name;
  eo.gripper = task.gripper;
  for (const auto& kv : task.scene) eo.scene[kv.first] = kv.second.value;
  env = makeEnv(task.env, eo, &err);
  if (!env) {
    // A [scene] key the scene rejects is named with its place in the file.
    const std::string pre = "scene.";
    if (err.compare(0, pre.size(), pre) == 0) {
      const std::string key = err.substr(pre.size(), err.find(':') - pre.size());
      const auto it = task.scene.find(key);
      if (it != task.scene.end()) {
        err = task.file + ":" + std::to_string(it->second.line) + ":" +
              std::to_string(it->second.column) + ": " + err;
      }
    }
    rr.error = err;
    rr.result = "env_unavailable";
    return false;
  }
  if (opt.start_q) {
    if (!env->placeableAtArm()) {
      rr.error = std::string("scene '") + env->name() +
                 "' cannot be built around an arm carried over from another scene (its force "
                 "laws use world-fixed geometry)";
      rr.result = "env_unavailable";
      return false;
    }
    env = std::make_unique<AnchoredEnv>(std::move(env), arm, *opt.start_q);
  }
  plant = ArmPlant::create(arm, *env, defaultPlantSpec(), &err);
  if (!plant) {
    rr.error = err;
    rr.result = "env_unavailable";
    return false;
  }
  rr.env_unit = env->envUnit();

  if (!opt.out_dir.empty()) {
    if (!makeDirs(opt.out_dir)) {
      rr.error = "cannot create output directory " + opt.out_dir;
      rr.result = "io_error";
      return false;
    }
    log = std::fopen((opt.out_dir + "/log.csv").c_str(), "w");
  }

  // CAN path: the rig (buses, drivers, device emulators) and the optional candump log.
  if (!opt.direct) {
    rr.path = "can";
    rig = std::make_unique<hostsim::CanRig>(hostsim::exampleForceCalibration());
    if (!opt.can_log.empty()) {
      can_log = std::fopen(opt.can_log.c_str(), "w");
      if (!can_log) {
        rr.error = "cannot write CAN log " + opt.can_log;
        rr.result = "io_error";
        if (log) std::fclose(log);
        log = nullptr;
        return false;
      }
      can_logger = std::make_unique<hostsim::CandumpLogger>(can_log);
      rig->setSink(can_logger.get());
    }
  }
  // CAN path: the amplifiers go through the CiA 402 enable sequence with the brakes on (the
  // plant does not move) until every node reports and no typed fault remains.
  if (rig) {
    bool ready = false;
    for (int k = 0; k < kEnableCycles && !ready; ++k) {
      Sample smp;
      const bool f = sense(0.0, smp);
      ready = !f;
      for (int j = 0; j < 6; ++j) ready = ready && rig->master().amplifier(j).enabled();
      (void)command(JointVec<6>::Zero());
    }
    if (!ready) {
      rr.can_fault_bits = rig->faults().bits;
      rr.can_fault = canFaultNames(rr.can_fault_bits);
      rr.error = "CAN: the devices did not become ready (" + rr.can_fault + ")";
      rr.result = toString(GcmscResult::kSensorFault);
      rr.code = GcmscResult::kSensorFault;
      failEarly();
      return false;
    }
  }

  JointServoGains<6> gains =
      servoGainsForBandwidth(arm, env->startJoints(), kServoBandwidthHz, 0.8);
  const ArmModel<6> loaded =
      withPayload(arm, env->loadMass(arm) + 0.3, env->loadCom(arm));  // + sensor body
  servo = std::make_unique<JointServo<6>>(loaded, gains, kServoPeriod);
  servo->reset(plant->measuredJoints());

  MujocoSim& sim = plant->sim();
  wall0 = std::chrono::steady_clock::now();

  // Settle with the grasp closed and the environment held still; then bias the F/T sensor so
  // that its reading minus massProp's weight is zero (an operator biases the sensor before a
  // task; start() does it with the first primitive's massProp). Biasing with the grasp open
  // would leave the gripper's weight, which the grasped object then carries, as an apparent
  // contact force.
  env->beginHold(sim);
  const double settle_s = std::max(opt.settle_s, env->settleSeconds());
  const int settle_ticks = static_cast<int>(std::lround(settle_s / kServoPeriod));
  Vec6 sum = Vec6::Zero();
  int nsum = 0;
  bool settle_can_fault = false;
  for (int k = 0; k < settle_ticks && fault == SimFault::kNone; ++k) {
    Sample smp;
    if (sense(0.0, smp)) {
      settle_can_fault = true;
      break;
    }
    JointVec<6> tau;
    (void)servo->step(smp.q, tau);
    fault = plant->tick(command(tau));
    env->hold(sim);
    if (k >= settle_ticks * 3 / 5) {
      sum += smp.ft;
      ++nsum;
    }
  }
  if (settle_can_fault) {
    rr.can_fault_bits = rig->faults().bits;
    rr.can_fault = canFaultNames(rr.can_fault_bits);
    rr.error = "CAN fault before start: " + rr.can_fault;
    rr.result = toString(GcmscResult::kSensorFault);
    rr.code = GcmscResult::kSensorFault;
    rr.sim_s = plant->time();
    failEarly();
    return false;
  }
  if (nsum > 0) {
    settle_mean = sum / nsum;
    have_settle_mean = true;
  }
  prim = std::make_unique<Gcmsc>(arm);
  safety.servo = servo.get();
  tasks[0] =
      board::TaskSpec{"servo", 1, 0, 0, kFrameNs, kFrameNs, board::kAlwaysStates, &servoTask, this};
  exec = std::make_unique<board::Executive>(board::kDefaultExecConfig, tasks, 1, nullptr, 0, clock,
                                            safety, nullptr);
  if (exec->init() != board::ExecStatus::kOk) {
    rr.error = "executive configuration rejected";
    rr.result = "io_error";
    failEarly();
    return false;
  }
  exec->setStopHook(board::abortPrimitiveOnStop, prim.get());
  rr.env_start = rr.env_min = rr.env_max = rr.env_final = plant->env();
  ticks_per_cycle = std::max(1, static_cast<int>(std::lround(period / kServoPeriod)));
  return true;
}

ValidationError SimRunner::Impl::start(const GcmscParams& p_in) {
  completePending();
  GcmscParams params = p_in;
  // System parameters describe the hardware: the F/T sensor's mounting comes from the plant,
  // as a real system takes it from its configuration, whatever the task file says.
  params.system.trSensor = plant->trSensor();
  if (!biased && have_settle_mean) {
    bias = settle_mean - loadWeightOnSensor(params.force.massProp.mass, params.force.massProp.com,
                                            plant->sensorPose(), params.system.trSensor);
  }
  JointVec<6> q_start;
  if (rig) {
    q_start = JointVec<6>::Zero();
    for (int j = 0; j < 6; ++j) q_start(j) = rig->master().encoder(j).angle_rad;
  } else {
    q_start = plant->measuredJoints();
  }
  const ValidationError ve = prim->start(params, q_start);
  if (!ve.ok()) return ve;
  hand_in_use = params.fusion.teleop;
  // The executive runs the arm: after an earlier fault stop it is cleared, from idle it starts
  // (holdPosition: the servo keeps its setpoint). Still stopping (within the 52 ms of a safe
  // stop): it finishes that stop in fault; not handled here (host_sim runs one primitive per
  // fault).
  if (exec->state() == board::ExecState::kFault) (void)exec->clearFault();
  if (exec->state() == board::ExecState::kIdle) (void)exec->requestStart();
  if (opt.on_start) opt.on_start(params, q_start);
  biased = true;
  rr.started = true;
  env->start(plant->sim());
  period = params.system.cartesianPeriod;
  ticks_per_cycle = std::max(1, static_cast<int>(std::lround(period / kServoPeriod)));
  tr_nom = params.trajectory.trNom;
  tr_force = params.force.trForce;
  // Window for the force-driven speed: 50 ms whatever the period, so 1 ms and 10 ms agree.
  vel_window = static_cast<std::size_t>(std::max(1, static_cast<int>(std::lround(0.05 / period))));
  trdel_hist.clear();
  rr.cycles = 0;
  next_progress = 0.0;
  tick = 0;
  timed_out = false;
  res = GcmscResult::kRunning;
  if (log && !log_header) {
    log_header = true;
    std::fprintf(log,
                 "t,segment,cmd_x,cmd_y,cmd_z,cmd_rx,cmd_ry,cmd_rz,meas_x,meas_y,meas_z,meas_rx,"
                 "meas_ry,meas_rz,trdel_x,trdel_y,trdel_z,trdel_rx,trdel_ry,trdel_rz,fx,fy,fz,mx,"
                 "my,mz,q1,q2,q3,q4,q5,q6,env,force_dx,force_dy,force_dz,nom_rot,force_rot\n");
  }
  return ve;
}

// One servo tick = one minor frame of the executive, which runs frameTask() and checks its
// deadline (a miss stops the primitive with deadline_missed through the stop hook).
void SimRunner::Impl::step() {
  cycle = false;
  completePending();
  if (fault != SimFault::kNone) return;
  const std::uint64_t start = frame * kFrameNs;
  if (clock.t < start) clock.t = start;
  exec->runFrame(frame, start);
  ++frame;
  if (res == GcmscResult::kRunning && !prim->running()) {
    res = prim->result();  // ended by the executive (deadline overrun) after its step
    rr.stop_frame = frame;
  }
  rr.exec_state = board::toString(exec->state());
  rr.stop_cause = board::toString(exec->stopCause());
}

// The frame's task. While a primitive runs, it steps on its Cartesian period boundaries; when it
// has ended (or before the first start), the servo holds its last setpoint. In the frame where
// the primitive stops, the servo, bus cycle and plant run at the start of the next tick
// (completePending; runTask ends before it).
void SimRunner::Impl::frameTask() {
  if (opt.extra_task_ns) clock.t += opt.extra_task_ns(plant->time());
  const bool running = res == GcmscResult::kRunning && prim->running();
  Sample smp;
  const double t_task = prim->status().time;
  if (sense(t_task, smp)) {
    // A typed CAN fault goes to the executive, whose stop hook ends the primitive with the
    // fault's own code in this servo cycle (executive/driver_faults.hpp).
    const board::StopCause cause = board::reportDriverFaults(*exec, faults());
    if (running) {
      // The executive was not running the arm (a restart during its safe stop): same code.
      if (prim->running()) prim->abort(board::primitiveResultFor(cause));
      rr.can_fault_bits = faults().bits;
      rr.can_fault = canFaultNames(rr.can_fault_bits);
      rr.error = "CAN fault: " + rr.can_fault;
      res = prim->result();
      rr.stop_frame = frame + 1;
      // The servo, bus cycle and plant of this frame run at the start of the next tick
      // (completePending), so a run that ends here stops on this frame's state.
      pending = true;
      pending_smp = smp;
      return;
    }
  }
  if (tick % static_cast<std::uint64_t>(ticks_per_cycle) == 0) {
    cycle = true;
    if (running) {
      GcmscInputs in;
      in.q = smp.q;
      in.wrench = smp.ft - bias;
      in.wrench_valid = smp.ft_ok;
      in.wrench_age = smp.ft_age;
      in.hand = smp.hand;
      in.hand_valid = smp.hand_ok;
      in.hand_age = smp.hand_age;
      in.operator_stop = op.stop_time.has_value() && t_task >= *op.stop_time;
      res = prim->step(in, out);
      if (opt.on_cartesian) opt.on_cartesian(in, out, res);
      ++rr.cycles;
      const GcmscStatus& st = prim->status();
      const double envv = plant->env();
      rr.env_final = envv;
      rr.env_min = std::min(rr.env_min, envv);
      rr.env_max = std::max(rr.env_max, envv);
      const Transform tn_meas = forwardKinematics(arm, in.q);
      const Transform force_meas = tn_meas * tr_nom * tr_force;
      const Transform nom_cmd = out.trTn * tr_nom;
      if (rr.cycles == 1) {
        force0 = force_meas;
        nom0 = nom_cmd;
      }
      trdel_hist.push_back(out.trDel.translation());
      if (trdel_hist.size() > vel_window + 1) trdel_hist.pop_front();
      if (trdel_hist.size() == vel_window + 1) {
        const double v = (trdel_hist.back() - trdel_hist.front()).norm() /
                         (static_cast<double>(vel_window) * period) * 1000.0;
        rr.max_force_vel_mm_s = std::max(rr.max_force_vel_mm_s, v);
      }
      rr.max_abs_force_z_n = std::max(rr.max_abs_force_z_n, std::abs(out.contact_force(2)));
      rr.final_force_z_n = out.contact_force(2);
      if (log) {
        std::fprintf(log, "%.4f,%s", st.time, toString(out.segment));
        writePose(log, out.trTn);
        writePose(log, tn_meas);
        writePose(log, out.trDel);
        const Vec6& w = out.contact_force;
        std::fprintf(log, ",%.4f,%.4f,%.4f,%.3f,%.3f,%.3f", w(0), w(1), w(2), w(3) * 1000.0,
                     w(4) * 1000.0, w(5) * 1000.0);
        for (int i = 0; i < 6; ++i) std::fprintf(log, ",%.5f", in.q(i) * kRadToDeg);
        const Vec3 dp = force0.linear().transpose() *
                        (force_meas.translation() - force0.translation()) * 1000.0;
        const Mat3 rn = nom0.linear().transpose() * nom_cmd.linear();
        const Mat3 rf = nom0.linear().transpose() * (tn_meas * tr_nom).linear();
        std::fprintf(log, ",%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", envv, dp.x(), dp.y(), dp.z(),
                     std::atan2(rn(1, 0), rn(0, 0)) * kRadToDeg,
                     std::atan2(rf(1, 0), rf(0, 0)) * kRadToDeg);
      }
      if (opt.progress && st.time >= next_progress) {
        std::fprintf(stderr, "\r%s: t=%6.2f s  %-8s env=%8.3f %s  |F|=%6.2f N", task.name.c_str(),
                     st.time, toString(out.segment), envv, rr.env_unit.c_str(),
                     out.contact_force.head<3>().norm());
        next_progress += 1.0;
      }
      if (res != GcmscResult::kRunning) {
        rr.stop_frame = frame + 1;
        pending = true;
        pending_smp = smp;
        return;
      }
      servo->setTarget(out.q_cmd, period);
      if (st.time > opt.max_sim_time_s) {
        rr.result = "sim_timeout";
        timed_out = true;
        return;
      }
    }
  }
  actuate(smp);
}

void SimRunner::Impl::actuate(const Sample& smp) {
  JointVec<6> tau;
  (void)servo->step(smp.q, tau);
  const JointVec<6> applied = command(tau);
  if (opt.on_tick) opt.on_tick(*plant, plant->time());
  fault = plant->tick(applied);
  ++tick;
}

RunResult SimRunner::Impl::finish() {
  if (opt.progress) std::fprintf(stderr, "\n");
  finishCanLog();
  if (log) std::fclose(log);
  log = nullptr;
  rr.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  rr.sim_s = plant->time();
  rr.status = prim->status();
  rr.code = prim->result();
  rr.t_end_s = rr.status.time;
  rr.trdel_p_mm = rr.status.trDel.translation().norm() * 1000.0;
  rr.trdel_angle_deg = equivalentAxisAngle(rr.status.trDel.linear()).angle * kRadToDeg;
  if (fault != SimFault::kNone) {
    rr.result = "sim_diverged";
    rr.error = std::string(simFaultName(fault)) + ": " + plant->lastMessage();
  } else if (rr.result.empty()) {
    rr.result = toString(rr.code);
  }
  writeResult(opt.out_dir, resultJson(task, rr, period));
  return rr;
}

SimRunner::SimRunner(const taskfile::Task& scene, const RunOptions& opt)
    : impl_(std::make_unique<Impl>(scene, opt)) {}
SimRunner::~SimRunner() = default;
bool SimRunner::setup() {
  return impl_->setup();
}
ValidationError SimRunner::start(const GcmscParams& p) {
  return impl_->start(p);
}
void SimRunner::setOperator(const taskfile::OperatorScript& script) {
  impl_->op = script;
}
void SimRunner::setGripper(const std::string& action) {
  impl_->env->setGripper(action);
}
JointVec<6> SimRunner::armJoints() const {
  return impl_->plant->trueJoints();
}
void SimRunner::abort(GcmscResult cause) {
  impl_->prim->abort(cause);
  impl_->res = impl_->prim->result();
}
bool SimRunner::tick() {
  impl_->step();
  return impl_->cycle;
}
bool SimRunner::running() const {
  return impl_->fault == SimFault::kNone && impl_->res == GcmscResult::kRunning &&
         !impl_->timed_out;
}
bool SimRunner::faulted() const {
  return impl_->fault != SimFault::kNone;
}
double SimRunner::time() const {
  return impl_->plant->time();
}
double SimRunner::envValue() const {
  return impl_->plant->env();
}
const Gcmsc& SimRunner::primitive() const {
  return *impl_->prim;
}
const GcmscStatus& SimRunner::status() const {
  return impl_->prim->status();
}
const JointVec<6>& SimRunner::servoReference() const {
  return impl_->servo->reference();
}
std::uint64_t SimRunner::frames() const {
  return impl_->frame;
}
const RunResult& SimRunner::progress() const {
  return impl_->rr;
}
RunResult SimRunner::finish() {
  return impl_->finish();
}

RunResult runTask(const taskfile::Task& task, const RunOptions& opt) {
  SimRunner r(task, opt);
  if (!r.setup()) return r.progress();
  GcmscParams params = task.params;
  if (opt.cartesian_period_s > 0.0) params.system.cartesianPeriod = opt.cartesian_period_s;
  if (!r.faulted()) {
    const ValidationError ve = r.start(params);
    if (!ve.ok()) {
      SimRunner::Impl& s = *r.impl_;
      s.rr.error =
          std::string("start rejected: ") + taskfile::keyFor(ve.field) + ": " + toString(ve.reason);
      s.rr.result = toString(GcmscResult::kInvalidParameters);
      s.rr.code = GcmscResult::kInvalidParameters;
      s.failEarly();
      return s.rr;
    }
  }
  while (r.running()) (void)r.tick();
  return r.finish();
}

}  // namespace gcmsc::sim
