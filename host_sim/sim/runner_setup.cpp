// SimRunner::Impl::setup() and its five steps.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "executive/primitive_stop.hpp"
#include "host_sim/envs/envs.hpp"
#include "host_sim/sim/anchored_env.hpp"
#include "executive/frame_plan.hpp"
#include "host_sim/can/can_rig.hpp"
#include "host_sim/sim/runner_impl.hpp"

namespace gcmsc::sim {

namespace {

// Joint servo bandwidth: stiff enough that Coulomb friction (joint 1: 26 N m at the joint) leaves
// sub-millimetre tracking errors, slow enough for the 1 ms servo (w dt = 0.13).
constexpr double kServoBandwidthHz = 30.0;
// CAN path: cycles allowed for the CiA 402 enable sequence (with the brakes on, plant frozen).
constexpr int kEnableCycles = 200;

bool makeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return std::filesystem::is_directory(dir, ec);
}

}  // namespace

bool SimRunner::Impl::setup() {
  return buildScene() && openOutputs() && connectArm() && settle() && startExecutive();
}

// The scene (around a carried-over arm if RunOptions::start_q) and the MuJoCo plant.
bool SimRunner::Impl::buildScene() {
  std::string err;
  env = makeSceneOf(SimTask{task, scene}, &err);
  if (!env) return fail(err, "env_unavailable");
  if (opt.start_q) {
    if (!env->placeableAtArm()) {
      return fail(std::string("scene '") + env->name() +
                      "' cannot be built around an arm carried over from another scene (its "
                      "force laws use world-fixed geometry)",
                  "env_unavailable");
    }
    env = std::make_unique<AnchoredEnv>(std::move(env), arm, *opt.start_q);
  }
  PlantSpec spec = defaultPlantSpec();
  if (opt.ft) spec.ft = *opt.ft;
  spec.ft.seed = opt.noise_seed;
  spec.arm = opt.arm;
  plant = ArmPlant::create(arm, *env, spec, &err);
  if (!plant) return fail(err, "env_unavailable");
  rr.env_unit = env->envUnit();
  return true;
}

// The output folder and log.csv.
bool SimRunner::Impl::openOutputs() {
  if (opt.out_dir.empty()) return true;
  if (!makeDirs(opt.out_dir)) {
    return fail("cannot create output directory " + opt.out_dir, "io_error");
  }
  log.open(opt.out_dir);
  return true;
}

// The arm's I/O path; on the CAN path the amplifiers go through the CiA 402 enable sequence
// with the brakes on (the plant does not move) until every node reports and no typed fault
// remains.
bool SimRunner::Impl::connectArm() {
  if (opt.direct) {
    io = makeDirectArmIo(*plant);
    return true;
  }
  rr.path = "can";
  std::string err;
  io = makeCanArmIo(*plant, opt.can_log, opt.on_can_tick, &err);
  if (!io) {
    log.close();
    return fail(err, "io_error");
  }
  bool ready = false;
  for (int k = 0; k < kEnableCycles && !ready; ++k) {
    Sample smp;
    ready = !sense(0.0, smp) && io->devicesReady();
    (void)io->command(JointVec<6>::Zero(), JointVec<6>::Zero(), false);
  }
  if (!ready) return failOnCanFault("CAN: the devices did not become ready (", ")");
  // A scene with fingers: the CAN gripper drives them, starting at the scene's opening.
  grip_fitted = env->hasFingers() && io->rig() != nullptr;
  if (grip_fitted) io->rig()->gripperEmu().place(env->fingerWidth());
  return true;
}

// The joint servo, then the settle: the grasp closed and the environment held still; then the
// F/T sensor's mean reading for the bias, so that its reading minus massProp's weight is zero
// (an operator biases the sensor before a task; start() does it with the first primitive's
// massProp). Biasing with the grasp open would leave the gripper's weight, which the grasped
// object then carries, as an apparent contact force.
bool SimRunner::Impl::settle() {
  JointServoGains<6> gains =
      servoGainsForBandwidth(arm, env->startJoints(), kServoBandwidthHz, 0.8);
  const ArmModel<6> loaded =
      withPayload(arm, env->loadMass(arm) + 0.3, env->loadCom(arm));  // + sensor body
  servo = std::make_unique<JointServo<6>>(loaded, gains, kServoPeriod);
  servo->reset(plant->measuredJoints());

  MujocoSim& sim = plant->sim();
  wall0 = std::chrono::steady_clock::now();
  env->beginHold(sim);
  const double settle_s = std::max(opt.settle_s, env->settleSeconds());
  const int settle_ticks = static_cast<int>(std::lround(settle_s / kServoPeriod));
  Vec6 sum = Vec6::Zero();
  int nsum = 0;
  for (int k = 0; k < settle_ticks && fault == SimFault::kNone; ++k) {
    Sample smp;
    if (sense(0.0, smp)) {
      rr.sim_s = plant->time();
      return failOnCanFault("CAN fault before start: ", "");
    }
    JointVec<6> tau;
    (void)servo->step(smp.q, tau);
    fault = plant->tick(io->command(tau, JointVec<6>::Zero(), false));
    env->hold(sim);
    if (k >= settle_ticks * 3 / 5) {
      sum += smp.ft;
      ++nsum;
    }
  }
  if (nsum > 0) {
    settle_mean = sum / nsum;
    have_settle_mean = true;
  }
  return true;
}

// The primitive and the cyclic executive that runs it, one task per 1 ms frame.
bool SimRunner::Impl::startExecutive() {
  if (!makeExecutive()) {
    rr.error = "executive configuration rejected";
    rr.result = "io_error";
    failEarly();
    return false;
  }
  last_good_q = io->joints();
  rr.env_start = rr.env_min = rr.env_max = rr.env_final = plant->env();
  ticks_per_cycle = std::max(1, static_cast<int>(std::lround(period / kServoPeriod)));
  return true;
}

// A new primitive and executive, as the card has them at boot (init: idle, amplifiers
// disabled).
bool SimRunner::Impl::makeExecutive() {
  prim = std::make_unique<Gcmsc>(arm);
  safety.servo = servo.get();
  tasks[0] = board::frame_plan::task(board::frame_plan::kSimServo, &servoTask, this);
  exec = std::make_unique<board::Executive>(board::kDefaultExecConfig, tasks, 1, nullptr, 0, clock,
                                            safety, nullptr);
  if (exec->init() != board::ExecStatus::kOk) return false;
  exec->setStopHook(board::abortPrimitiveOnStop, prim.get());
  return true;
}

// The card's restart: what it held in memory is gone (the primitive, the executive's state); it
// boots into idle with the amplifiers disabled and the servo holding the measured joints. No
// primitive resumes: only a new start() moves the arm.
void SimRunner::Impl::restartCard() {
  completePending();
  if (res == GcmscResult::kRunning) {
    rr.result = "card_restart";
    rr.error = "the card restarted while the primitive ran";
    rr.stop_frame = frame;
    res = GcmscResult::kAborted;
  }
  (void)makeExecutive();  // the configuration init() accepted at setup
  servo->reset(io->joints());
  last_good_q = io->joints();
  rr.exec_state = board::toString(exec->state());
  rr.stop_cause = board::toString(exec->stopCause());
}

}  // namespace gcmsc::sim
