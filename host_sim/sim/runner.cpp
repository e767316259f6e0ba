#include "host_sim/sim/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/arm/kinematics.hpp"
#include "core/geometry/geometry.hpp"
#include "executive/primitive_stop.hpp"
#include "host_sim/can/can_rig.hpp"
#include "host_sim/sim/runner_impl.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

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

}  // namespace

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
  const JointVec<6> q_start = io->joints();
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
  startGripper();
  period = params.system.cartesianPeriod;
  ticks_per_cycle = std::max(1, static_cast<int>(std::lround(period / kServoPeriod)));
  stats.begin(rr, period);
  rr.field = params.fusion.field || params.field.fieldMonitor;
  rr.obstacle_min_mm = rr.obstacle_final_mm = 1e9;
  rr.max_field_vel_mm_s = 0.0;
  log.beginPrimitive(params.trajectory.trNom, params.force.trForce, rr.field);
  next_progress = 0.0;
  tick = 0;
  timed_out = false;
  res = GcmscResult::kRunning;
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
  const bool can_fault = sense(t_task, smp);
  if (opt.on_sensed) opt.on_sensed(smp.q, plant->time());
  if (can_fault && stopOnCanFault(running, smp)) return;
  if (stopOnBadSample(running, smp)) return;
  if (tick % static_cast<std::uint64_t>(ticks_per_cycle) == 0) {
    cycle = true;
    if (running && !cartesianCycle(smp, t_task)) return;
  }
  actuate(smp);
}

// A typed CAN fault goes to the executive, whose stop hook ends the primitive with the fault's
// own code in this servo cycle (executive/driver_faults.hpp). True: the running primitive
// ended in this frame.
bool SimRunner::Impl::stopOnCanFault(bool running, const Sample& smp) {
  const board::StopCause cause = board::reportDriverFaults(*exec, faults());
  if (!running) return false;
  // The executive was not running the arm (a restart during its safe stop): same code.
  if (prim->running()) prim->abort(board::primitiveResultFor(cause));
  rr.can_fault_bits = faults().bits;
  rr.can_fault = canFaultNames(rr.can_fault_bits);
  rr.error = "CAN fault: " + rr.can_fault;
  res = prim->result();
  endInThisFrame(smp);
  return true;
}

// A sample that is not finite (the joints, the F/T wrench, the hand controller while it is in
// use) is a fault of the servo cycle that reads it, whether or not the primitive steps in it: a
// task fault for the executive (the primitive's sensor_fault). The servo never sees it: a
// non-finite joint is replaced by its last finite value. True: the running primitive ended in
// this frame.
bool SimRunner::Impl::stopOnBadSample(bool running, Sample& smp) {
  if (smp.q.allFinite() && smp.ft.allFinite() && (!hand_in_use || smp.hand.allFinite())) {
    last_good_q = smp.q;
    return false;
  }
  for (int j = 0; j < 6; ++j)
    if (!std::isfinite(smp.q(j))) smp.q(j) = last_good_q(j);
  exec->reportFault(board::StopCause::kTaskFault, 0);
  if (!running) return false;
  if (prim->running()) prim->abort(GcmscResult::kSensorFault);
  rr.error = "a sample that is not finite";
  res = prim->result();
  endInThisFrame(smp);
  return true;
}

// The primitive's step on a Cartesian period boundary, its statistics and log row, the servo's
// next setpoint. False: the primitive ended (or the run timed out) in this frame.
bool SimRunner::Impl::cartesianCycle(const Sample& smp, double t_task) {
  GcmscInputs in;
  in.q = smp.q;
  in.wrench = smp.ft - bias;
  in.wrench_valid = smp.ft_ok;
  in.wrench_age = smp.ft_age;
  in.hand = smp.hand;
  in.hand_valid = smp.hand_ok;
  in.hand_age = smp.hand_age;
  in.operator_stop = op.stop_time.has_value() && t_task >= *op.stop_time;
  in.operator_end = (smp.hand_buttons & can::protocol::kHandButtonEnd) != 0;
  if (op.abort_time && t_task >= *op.abort_time) prim->abort(GcmscResult::kAborted);
  res = prim->step(in, out);
  if (opt.on_cartesian) opt.on_cartesian(in, out, res);
  const GcmscStatus& st = prim->status();
  recordCycle(in, st);
  if (res != GcmscResult::kRunning) {
    endInThisFrame(smp);
    return false;
  }
  servo->setTarget(out.q_cmd, period);
  if (st.time > opt.max_sim_time_s) {
    rr.result = "sim_timeout";
    timed_out = true;
    return false;
  }
  return true;
}

// The cycle's statistics, log.csv row and progress line.
void SimRunner::Impl::recordCycle(const GcmscInputs& in, const GcmscStatus& st) {
  const double envv = plant->env();
  stats.add(rr, out, envv);
  CycleRow row;
  row.t = st.time;
  row.out = &out;
  row.tn_meas = forwardKinematics(arm, in.q);
  row.q = in.q;
  row.env = envv;
  row.status = &st;
  log.row(row);
  if (rr.field) {
    rr.obstacle_final_mm = st.obstacle_distance * 1000.0;
    rr.obstacle_min_mm = std::min(rr.obstacle_min_mm, rr.obstacle_final_mm);
    rr.max_field_vel_mm_s = std::max(rr.max_field_vel_mm_s, st.field_vel.norm() * 1000.0);
  }
  if (opt.progress && st.time >= next_progress) {
    std::fprintf(stderr, "\r%s: t=%6.2f s  %-8s env=%8.3f %s  |F|=%6.2f N", task.name.c_str(),
                 st.time, toString(out.segment), envv, rr.env_unit.c_str(),
                 out.contact_force.head<3>().norm());
    next_progress += 1.0;
  }
}

void SimRunner::Impl::actuate(const Sample& smp) {
  JointVec<6> tau;
  (void)servo->step(smp.q, tau);
  const bool reflect = hand_in_use && prim->running() && prim->params().teleop.forceReflection;
  const JointVec<6> applied = io->command(tau, out.hand_torque, reflect);
  gripperTick();
  if (opt.on_tick) opt.on_tick(*plant, plant->time());
  fault = plant->tick(applied);
  ++tick;
}

// The scene's gripper action as a gripper command on the CAN gripper (close: grasp at the finger
// drive's force; open: to the fully open width), from the primitive's start.
void SimRunner::Impl::startGripper() {
  if (!grip_fitted) return;
  const std::string action = env->gripperAction();
  if (action != "close" && action != "open") return;
  board::GripperRequest r;
  double open_m = 0.0;
  env->fingerLimits(&open_m, &r.force_limit_n, &r.speed_m_s);
  r.op = action == "close" ? board::GripperOp::kClose : board::GripperOp::kOpen;
  r.width_m = action == "open" ? open_m : 0.0;
  r.timeout_s = 30.0;
  grip.abort();         // a command still running from the last primitive ends here
  (void)grip.start(r);  // the scene's limits are within the device's ranges
}

// One servo cycle of the gripper: what is between the fingers, the command's step on the
// device's status and faults, its RPDO for the next cycle, the fingers following the device.
void SimRunner::Impl::gripperTick() {
  if (!grip_fitted) return;
  hostsim::CanRig& r = *io->rig();
  hostsim::GripperPlant gp;
  gp.object = env->fingerObject(&gp.object_width_m);
  r.setGripperPlant(gp);
  (void)grip.step(r.gripper().status(), r.gripperFaults(), kServoPeriod);
  r.gripper().command(grip.output());
  const hostsim::GripperEmu& e = r.gripperEmu();
  const bool on =
      e.state() != can::protocol::kGripStateDisabled && e.state() != can::protocol::kGripStateFault;
  env->driveFingers(e.width(), e.force(), on);
}

RunResult SimRunner::Impl::finish() {
  if (opt.progress) std::fprintf(stderr, "\n");
  closeFiles();
  rr.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  rr.sim_s = plant->time();
  rr.status = prim->status();
  rr.code = prim->result();
  rr.t_end_s = rr.status.time;
  rr.trdel_p_mm = rr.status.trDel.translation().norm() * 1000.0;
  rr.trdel_angle_deg = equivalentAxisAngle(rr.status.trDel.linear()).angle * kRadToDeg;
  if (grip.result() != board::GripperResult::kNone) {
    rr.gripper_result = board::toString(grip.result());
    const bool ended = !grip.running();
    rr.gripper_width_mm = 1000.0 * (ended ? grip.finalWidth() : io->rig()->gripperEmu().width());
    rr.gripper_force_n = ended ? grip.finalForce() : io->rig()->gripperEmu().force();
  }
  if (fault != SimFault::kNone) {
    rr.result = "sim_diverged";
    rr.error = std::string(simFaultName(fault)) + ": " + plant->lastMessage();
  } else if (rr.result.empty()) {
    rr.result = toString(rr.code);
  }
  writeResult(opt.out_dir, resultJson(task.name, scene.env, rr, period));
  return rr;
}
SimRunner::SimRunner(const SimTask& scene, const RunOptions& opt)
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
taskfile::OperatorScript& SimRunner::operatorScript() {
  return impl_->op;
}
JointVec<6> SimRunner::handTorques() const {
  return impl_->io->handTorques();
}
void SimRunner::setGripper(const std::string& action) {
  impl_->env->setGripper(action);
}
JointVec<6> SimRunner::armJoints() const {
  return impl_->plant->trueJoints();
}
bool SimRunner::gripperFitted() const {
  return impl_->grip_fitted;
}
board::GripperRequestError SimRunner::startGripper(const board::GripperRequest& r) {
  return impl_->grip.start(r);
}
void SimRunner::abortGripper() {
  impl_->grip.abort();
}
const board::GripperCommand& SimRunner::gripper() const {
  return impl_->grip;
}
void SimRunner::abort(GcmscResult cause) {
  impl_->prim->abort(cause);
  impl_->res = impl_->prim->result();
}
void SimRunner::stopArm(GcmscResult cause) {
  Impl& m = *impl_;
  if (m.res == GcmscResult::kRunning && m.prim->running()) {
    m.prim->abort(cause);
    m.res = m.prim->result();
    m.rr.stop_frame = m.frame;
  }
  if (m.exec->state() == board::ExecState::kRunning) (void)m.exec->requestStop();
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
const ArmPlant* SimRunner::plant() const {
  return impl_->plant.get();
}
const GcmscStatus& SimRunner::status() const {
  return impl_->prim->status();
}
const JointVec<6>& SimRunner::servoReference() const {
  return impl_->servo->reference();
}
void SimRunner::restartCard() {
  impl_->restartCard();
}
const board::Executive& SimRunner::executive() const {
  return *impl_->exec;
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

RunResult runTask(const SimTask& task, const RunOptions& opt) {
  SimRunner r(task, opt);
  if (!r.setup()) return r.progress();
  GcmscParams params = task.task.params;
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
  while (r.running()) {
    const bool cycle = r.tick();
    if (opt.between_ticks && r.running()) opt.between_ticks(r, cycle);
    if (opt.observe && !opt.observe(r)) r.abort(GcmscResult::kOperatorStop);
  }
  return r.finish();
}

}  // namespace gcmsc::sim
