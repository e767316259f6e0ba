// Gcmsc: start() and step(). The control law of one Cartesian cycle, in named steps,
// in order (paper Sec. III-V):
//   sensor checks -> FK and Jacobian at the measured joints -> contact wrench -> trDrive
//   (nominal segment) -> trDel updated by force control (eq. 5), dither (eq. 6), teleoperation,
//   joint sensor, springs (eq. 8) -> ring equation (eq. 1) for trTn -> threshold monitors ->
//   IK -> segment logic and termination conditions -> outputs and status.
#include "core/gcmsc/gcmsc.hpp"

#include <algorithm>
#include <cmath>

#include "core/arm/kinematics.hpp"
#include "core/gcmsc/dither.hpp"
#include "core/gcmsc/force_control.hpp"
#include "core/gcmsc/force_field.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/gcmsc/joint_sensor.hpp"
#include "core/gcmsc/springs.hpp"
#include "core/gcmsc/teleoperation.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {

namespace {

constexpr double kTimeEps = 1e-9;

bool selectsForce(std::uint8_t select) {
  constexpr std::uint8_t kF = select_bit::kEndForceErr | select_bit::kEndTorqueErr |
                              select_bit::kEndForceVel | select_bit::kEndTorqueVel;
  return (select & kF) != 0;
}

bool anyOrientationSpring(const SelVect& sel) {
  return sel[3] || sel[4] || sel[5];
}

/// trDel = diffTransform(d) * trDel.
void premultiply(const Vec6& d, Transform& trDel) {
  trDel = diffTransform(d) * trDel;
}

}  // namespace

template <class Arm>
GcmscT<Arm>::GcmscT(const ArmModel<N>& arm) : arm_(arm) {
  state_.arm_cache = DhCacheT<N>(arm_.model());
  state_.hc_cache = DhCache(handControllerModel());
}

// The poses start() computes before it changes anything.
template <class Arm>
struct GcmscT<Arm>::StartPoses {
  Transform trTool_inv;
  Transform trTnInit;  ///< measured TN at start
  Transform dest;      ///< absolute destination of TN (trTnInit without a trajectory)
};

template <class Arm>
ValidationError GcmscT<Arm>::start(const Params& p, const JointArg<N>& q_now) {
  StartPoses poses;
  const ValidationError e = checkStart(p, q_now, poses);
  if (!e.ok()) return e;
  params_ = p;
  armState(q_now, poses);
  status_ = Status{};
  status_.segment = GcmscSegment::kNominal;
  status_.result = GcmscResult::kRunning;
  status_.q = q_now;
  status_.q_cmd = q_now;
  status_.trTn = poses.trTnInit;
  return e;
}

// The parameter set, the start configuration and the destination's reachability; computed into
// poses only, so that a rejection changes nothing.
template <class Arm>
ValidationError GcmscT<Arm>::checkStart(const Params& p, const JointArg<N>& q_now,
                                        StartPoses& poses) const {
  const ValidationError e = validate(p);
  if (!e.ok()) return e;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(q_now(i))) {
      return ValidationError{ParamField::kInitialJoints, ParamReason::kNotFinite, i};
    }
  }
  if (!withinJointLimits(arm_.model(), q_now)) {
    return ValidationError{ParamField::kInitialJoints, ParamReason::kOutsideJointLimits, -1};
  }
  poses.trTool_inv = p.system.trTool.inverse(Eigen::Isometry);
  poses.trTnInit = forwardKinematics(arm_.model(), q_now) * p.system.trTool;
  poses.dest =
      p.fusion.trajectory ? absoluteDestination(p.trajectory, poses.trTnInit) : poses.trTnInit;
  if (p.fusion.trajectory) {
    JointVec<N> q_dest;
    if (!Arm::ikOk(arm_.ik(poses.dest * poses.trTool_inv, q_now, IkUse::kReach, q_dest))) {
      return ValidationError{ParamField::kTrTnDest, ParamReason::kUnreachable, -1};
    }
  }
  const RedundancyParams& r = p.redundancy;
  if (r.armAngleJoint >= 0) {
    const DhLink& l = arm_.model().dh[static_cast<std::size_t>(r.armAngleJoint)];
    if (!(r.armAngleSetpoint >= l.q_min && r.armAngleSetpoint <= l.q_max)) {
      return ValidationError{ParamField::kArmAngleSetpoint, ParamReason::kOutsideJointLimits,
                             r.armAngleJoint};
    }
  }
  return e;
}

// A fresh state for params_ (the kinematics caches are kept): per-sample gains as rates, the
// constant frame products, the trajectory plan and the monitor window.
template <class Arm>
void GcmscT<Arm>::armState(const JointArg<N>& q_now, const StartPoses& poses) {
  const Params& p = params_;
  const DhCacheT<N> arm_cache = state_.arm_cache;
  const DhCache hc_cache = state_.hc_cache;
  state_ = GcmscStateT<N>{};
  state_.arm_cache = arm_cache;
  state_.hc_cache = hc_cache;
  GcmscStateT<N>& s = state_;
  s.dt = p.system.cartesianPeriod;
  const double tp = config::kPaperCartesianPeriodS;
  s.force_rate = p.force.forceGains / tp;
  Vec4 spring_rate;
  for (int i = 0; i < 4; ++i) spring_rate(i) = -std::log(1.0 - p.springs.springGains(i)) / tp;
  s.spring_frac = springFractions(spring_rate, s.dt);
  s.joint_rate = p.jointSensor.jointSensorGain / tp;
  s.field_rate = p.field.fieldGain / tp;
  s.field_frames.world_from_base = p.system.trBase;
  s.field_frames.nom0_from_base = (poses.trTnInit * p.trajectory.trNom).inverse(Eigen::Isometry);
  s.trTool_inv = poses.trTool_inv;
  s.trTnInit = poses.trTnInit;
  s.trTnDestAbs = poses.dest;
  s.trForceToTeleop = p.force.trForce.inverse(Eigen::Isometry) * p.teleop.trTeleop;
  s.tn_sense = p.trajectory.trNom * p.force.trSense;
  s.tn_force = p.trajectory.trNom * p.force.trForce;
  s.dest_nom = poses.dest * p.trajectory.trNom;
  s.nom_inv = p.trajectory.trNom.inverse(Eigen::Isometry);
  const Transform drive0 = p.fusion.trajectory
                               ? initialDrive(poses.trTnInit, p.trajectory.trNom, poses.dest)
                               : Transform::Identity();
  s.plan = planTrajectory(p.trajectory, drive0);
  if (!p.fusion.trajectory) {
    s.plan.duration = p.trajectory.timeVelVal;  // hold NOM for the nominal segment's time
  }
  s.trDrive = drive0;
  s.trTn = poses.trTnInit;
  s.q_cmd = q_now;
  s.need_wrench = p.fusion.force || p.monitor.forceMonitor || p.monitor.torqueMonitor ||
                  (p.fusion.teleop && p.teleop.forceReflection) || selectsForce(p.monitor.select);
  s.window = static_cast<int>(monitorWindowSamples(p.monitor.testTime));
  s.next_sample = config::kMonitorSamplePeriodS;
  s.termination.reset(s.window, p.monitor.select);
}

template <class Arm>
GcmscResult GcmscT<Arm>::step(const Inputs& in, Outputs& out) {
  GcmscStateT<N>& s = state_;
  if (running()) {
    stepRunning(in, out);
  }
  out.q_cmd = s.q_cmd;
  out.trTn = s.trTn;
  out.trDel = s.trDel;
  out.trDrive = s.trDrive;
  out.segment = status_.segment;
  out.segment_time = status_.segment_time;
  if (!running()) out.hand_torque.setZero();
  return status_.result;
}

// One cycle's intermediate values, handed from one step of stepRunning() to the next.
template <class Arm>
struct GcmscT<Arm>::Cycle {
  double t_prev = 0.0;             ///< time at the previous cycle [s]
  double t_now = 0.0;              ///< [s]
  double seg_t = 0.0;              ///< time in the segment [s]
  std::array<Transform, N + 1> f;  ///< measured DH frames (f[N] = the last, T6 for the PUMA)
  Transform tn;                    ///< measured TN
  Mat3 r_world_tn;                 ///< TN orientation w.r.t. WORLD
  ForceControlOut fc;
  JointSensorOutT<N> js;
  FieldOut field;
  Jacobian<6> j_hc;  ///< hand-controller Jacobian (teleoperation only)
  Transform grip = Transform::Identity();
  Mat3 r_world_teleop;
  Transform del;           ///< trDel updated by this cycle's sensor-based motion
  Transform trTn;          ///< commanded TN from the ring equation
  bool at_sample = false;  ///< a termination sample is due this cycle
  MonitoredValues monitored;
};

template <class Arm>
void GcmscT<Arm>::stepRunning(const Inputs& in, Outputs& out) {
  if (!checkInputs(in)) return;
  Cycle c;
  advanceClock(in, c);
  measure(in, c, out);
  fuseSources(in, c);
  if (!applyThresholdMonitors(c)) return;
  if (!commandJoints(c, out)) return;
  stepSegment(c);
}

template <class Arm>
bool GcmscT<Arm>::checkInputs(const Inputs& in) {
  const Params& p = params_;
  if (in.operator_stop) {
    abort(GcmscResult::kOperatorStop);
    return false;
  }
  if (in.operator_end && p.fusion.teleop) {
    abort(GcmscResult::kOperatorEnd);
    return false;
  }
  // Sensors: a sample the primitive needs that is flagged, invalid, too old or not finite is a
  // fault, not a value.
  if (in.sensor_fault || !in.q.allFinite()) {
    abort(GcmscResult::kSensorFault);
    return false;
  }
  if (state_.need_wrench &&
      (!in.wrench_valid || !(in.wrench_age <= p.system.maxSensorAge) || !in.wrench.allFinite())) {
    abort(GcmscResult::kSensorFault);
    return false;
  }
  if (p.fusion.teleop &&
      (!in.hand_valid || !(in.hand_age <= p.system.maxSensorAge) || !in.hand.allFinite())) {
    abort(GcmscResult::kSensorFault);
    return false;
  }
  return true;
}

template <class Arm>
void GcmscT<Arm>::advanceClock(const Inputs& in, Cycle& c) {
  GcmscStateT<N>& s = state_;
  const double dt = s.dt;
  ++status_.cycle;
  ++s.segment_cycles;
  c.t_prev = static_cast<double>(status_.cycle - 1) * dt;
  c.t_now = static_cast<double>(status_.cycle) * dt;
  c.seg_t = static_cast<double>(s.segment_cycles) * dt;
  status_.time = c.t_now;
  status_.segment_time = c.seg_t;
  status_.q = in.q;
}

// Measured pose, contact wrench and the nominal motion of this cycle.
template <class Arm>
void GcmscT<Arm>::measure(const Inputs& in, Cycle& c, Outputs& out) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  // Measured pose: T6 frames, TN, orientation w.r.t. WORLD, Jacobian at TN.
  s.arm_cache.forwardAll(in.q, c.f);
  c.tn = c.f[6] * p.system.trTool;
  c.r_world_tn = p.system.trBase.linear() * c.tn.linear();

  // Contact wrench (also for the monitors and force reflection).
  if (s.need_wrench) {
    forceControl(p.force, p.system.trSensor, s.tn_sense, s.tn_force, s.force_rate, c.r_world_tn,
                 in.wrench, s.dt, c.fc);
  }
  out.contact_force = c.fc.contact_force;
  out.sense_force = c.fc.sense;
  out.force_vel_limited = p.fusion.force ? c.fc.limited : std::uint8_t{0};
  status_.contact_force = c.fc.contact_force;

  // Trajectory (nominal segment only).
  if (status_.segment == GcmscSegment::kNominal) {
    s.trDrive = p.fusion.trajectory ? driveTransform(s.plan, profile(s.plan, c.seg_t))
                                    : Transform::Identity();
  } else {
    s.trDrive = Transform::Identity();
  }
}

// Sensor-based motion (paper III): the sources' differential motions are merged at the
// current NOM frame and the sum is integrated into trDel by one premultiplication (eqs. 5, 6;
// to first order the same as premultiplying each in turn, and one rotation instead of four).
// Force control and dither enter as the paper defines them; teleoperation and the joint
// sensor compute a desired motion of NOM and enter with a minus sign (a perturbation d on
// trDel moves NOM by -d, ring equation). Then the springs and the ring equation.
template <class Arm>
void GcmscT<Arm>::fuseSources(const Inputs& in, Cycle& c) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  const double dt = s.dt;
  Vec6 d_sum = Vec6::Zero();
  if (p.fusion.force) d_sum += c.fc.d_nom;                                // eq. 5
  if (p.fusion.dither) d_sum += ditherStep(p.dither, c.t_prev, c.t_now);  // eq. 6

  c.r_world_teleop = c.r_world_tn * p.trajectory.trNom.linear() * p.teleop.trTeleop.linear();
  if (p.fusion.teleop) teleopMotion(in, c, d_sum);

  const bool null_space = p.redundancy.nullSpace;  // validate(): only for N > 6
  if (p.fusion.jointSensor || p.monitor.jSafetyMonitor || null_space) {
    Jacobian<N> j_arm;
    jacobianFromFrames(c.f, p.system.trTool.translation(), j_arm);
    std::array<SingularApproach, Arm::kSingularities> a{};
    SingularApproaches singular;
    if (p.jointSensor.singularities) {
      a = arm_.singularApproaches(in.q, c.f);
      singular = SingularApproaches{a.data(), Arm::kSingularities};
    }
    jointSensor<N>(p.jointSensor, s.joint_rate, p.monitor.jSafetyLimit, arm_.model(), in.q,
                   singular, j_arm, c.tn.linear(), p.trajectory.trNom, dt,
                   p.fusion.jointSensor || null_space, c.js);
    if (p.fusion.jointSensor) d_sum -= c.js.d_nom;
  }
  if (p.fusion.field || p.field.fieldMonitor) fieldMotion(c, d_sum);
  c.del = s.trDel;
  if (!d_sum.isZero(0.0)) premultiply(d_sum, c.del);
  if (p.fusion.springs) applySprings(p.springs, s.spring_frac, dt, c.del);  // eq. 8

  // Ring equation (eq. 1).
  // trTn = trTnDest trNom trDrive^-1 trDel^-1 trNom^-1 (solveRing with the constant products
  // taken once at start).
  c.trTn =
      s.dest_nom * s.trDrive.inverse(Eigen::Isometry) * c.del.inverse(Eigen::Isometry) * s.nom_inv;
}

// Teleoperation: the hand controller's pose and Jacobian, and its motion since the last cycle.
template <class Arm>
void GcmscT<Arm>::teleopMotion(const Inputs& in, Cycle& c, Vec6& d_sum) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  std::array<Transform, 7> hf;
  s.hc_cache.forwardAll(in.hand, hf);
  c.grip = hf[6];
  jacobianFromFrames(hf, Vec3::Zero(), c.j_hc);
  if (s.hand_prev_valid) {
    const JointVec<6> dh = in.hand - s.hand_prev;
    d_sum -= teleopStep(p.teleop, c.j_hc, c.grip.linear(), c.r_world_teleop, dh, s.dt);
  }
  s.hand_prev = in.hand;
  s.hand_prev_valid = true;
}

// Virtual force field: the tool's distances to the obstacles at the measured pose and (when the
// field is on) its push, entered with a minus sign like the joint sensor's.
template <class Arm>
void GcmscT<Arm>::fieldMotion(Cycle& c, Vec6& d_sum) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  forceField(p.field, s.field_frames, c.tn, p.trajectory.trNom, s.field_rate, s.dt, p.fusion.field,
             c.field);
  if (p.fusion.field) d_sum -= c.field.d_nom;
  status_.obstacle_distance = c.field.nearest;
  status_.field_vel = c.field.dx_base / s.dt;
}

// Threshold monitors on the updated trDel and this cycle's contact wrench; trDel is kept.
// False when one fired (this cycle's setpoint is not sent: the arm holds the last one).
template <class Arm>
bool GcmscT<Arm>::applyThresholdMonitors(Cycle& c) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  // The equivalent angle costs a quaternion and an atan2: only when something uses it.
  c.at_sample = status_.segment == GcmscSegment::kEnding && c.seg_t >= s.next_sample - kTimeEps;
  c.monitored = monitoredValues(c.del, c.fc.contact_force, p.monitor.orientMonitor || c.at_sample);
  MonitorVerdict v = thresholdMonitors(p.monitor, c.monitored, c.js.nearest);
  fieldMonitor(p.field, c.field, v);
  status_.nearest_monitor = v.nearest;
  status_.nearest_ratio = v.nearest_ratio;
  s.trDel = c.del;
  status_.trDel = c.del;
  if (v.fired != GcmscResult::kRunning) {
    abort(v.fired);
    return false;
  }
  return true;
}

// Inverse kinematics from the last setpoint (keeps the configuration, continuous), or from the
// last setpoint moved in the null space (redundant arms), then force reflection. False when the
// pose is unreachable.
template <class Arm>
bool GcmscT<Arm>::commandJoints(const Cycle& c, Outputs& out) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  JointVec<N> q_new;
  const JointVec<N> seed = p.redundancy.nullSpace ? nullSpaceSeed(c) : s.q_cmd;
  if (!Arm::ikOk(arm_.ik(c.trTn * s.trTool_inv, seed, IkUse::kTrack, q_new))) {
    abort(GcmscResult::kIkFailure);
    return false;
  }
  s.q_cmd = q_new;
  s.trTn = c.trTn;
  status_.q_cmd = q_new;
  status_.trTn = c.trTn;

  // Force reflection.
  if (p.fusion.teleop && p.teleop.forceReflection) {
    out.hand_torque = forceReflection(p.teleop, c.j_hc, c.grip.linear(), c.r_world_teleop,
                                      s.trForceToTeleop, c.fc.contact_force);
  } else {
    out.hand_torque.setZero();
  }
  return true;
}

// Segments: the nominal segment ends with its motion; the ending segment tests the termination
// conditions every 200 ms, then stops at endTime.
template <class Arm>
void GcmscT<Arm>::stepSegment(const Cycle& c) {
  GcmscStateT<N>& s = state_;
  const Params& p = params_;
  if (status_.segment == GcmscSegment::kNominal) {
    if (c.seg_t >= s.plan.duration - kTimeEps) {
      status_.segment = GcmscSegment::kEnding;
      s.segment_cycles = 0;
      s.next_sample = config::kMonitorSamplePeriodS;
    }
    return;
  }
  if (c.at_sample) {
    s.next_sample += config::kMonitorSamplePeriodS;
    TerminationSample ts;
    ts.trans_err = positionDofError(c.del.translation(), p.force.trForce.linear(),
                                    p.force.selVectFc, p.fusion.force);
    ts.ang_err = anyOrientationSpring(p.springs.selVectSp)
                     ? springAngle(p.springs.selVectSp, c.del.linear()).theta
                     : c.monitored.ang;
    ts.force_err = c.fc.error.template head<3>().norm();
    ts.torque_err = c.fc.error.template tail<3>().norm();
    const std::uint8_t met = s.termination.add(ts, p.monitor);
    status_.conditions_met = met;
    status_.window_full = s.termination.full();
    if (p.monitor.select != 0 && status_.window_full && met == p.monitor.select) {
      abort(GcmscResult::kEndConditionsMet);
      return;
    }
  }
  if (c.seg_t >= p.monitor.endTime - kTimeEps) {
    abort(GcmscResult::kEndTime);
  }
}

template <class Arm>
void GcmscT<Arm>::abort(GcmscResult cause) {
  if (!running()) return;
  if (cause == GcmscResult::kRunning || cause == GcmscResult::kIdle) cause = GcmscResult::kAborted;
  status_.result = cause;
  status_.segment = GcmscSegment::kStopped;
}

// Redundancy (params.hpp, RedundancyParams): the last setpoint moved by (I - J+ J) dq0, with
// dq0 the joint sensor's eq. 7 step (at the measured joints) and the arm-angle joint's pull to
// its setpoint, projected at the last setpoint and scaled to maxNullSpaceVel. The IK then
// corrects the second-order pose change of that step, so TN follows the ring equation exactly.
template <class Arm>
JointVec<GcmscT<Arm>::N> GcmscT<Arm>::nullSpaceSeed(const Cycle& c) const {
  const GcmscStateT<N>& s = state_;
  const RedundancyParams& r = params_.redundancy;
  JointVec<N> dq0 = c.js.dtheta;
  if (r.armAngleJoint >= 0) {
    dq0(r.armAngleJoint) += r.armAngleGain * (r.armAngleSetpoint - s.q_cmd(r.armAngleJoint)) * s.dt;
  }
  std::array<Transform, N + 1> f;
  s.arm_cache.forwardAll(s.q_cmd, f);
  Jacobian<N> j;
  jacobianFromFrames(f, Vec3::Zero(), j);
  JointVec<N> dq = nullSpaceProjection<N>(j, dq0);
  const double big = dq.cwiseAbs().maxCoeff();
  const double lim = r.maxNullSpaceVel * s.dt;
  if (big > lim) dq *= lim / big;  // uniform: the scaled step stays in the null space
  return s.q_cmd + dq;
}

template class GcmscT<PumaArm>;
template class GcmscT<GeneralArm<6>>;
template class GcmscT<GeneralArm<7>>;

}  // namespace gcmsc
