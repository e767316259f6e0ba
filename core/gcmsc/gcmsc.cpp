// Gcmsc: start() and step(). The control law of one Cartesian cycle,
// in order (paper Sec. III-V):
//   sensor checks -> FK and Jacobian at the measured joints -> contact wrench -> trDrive
//   (nominal segment) -> trDel updated by force control (eq. 5), dither (eq. 6), teleoperation,
//   joint sensor, springs (eq. 8) -> ring equation (eq. 1) for trTn -> threshold monitors ->
//   IK -> segment logic and termination conditions -> outputs and status.
#include "core/gcmsc/gcmsc.hpp"

#include <algorithm>
#include <cmath>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560_ik.hpp"
#include "core/gcmsc/dither.hpp"
#include "core/gcmsc/force_control.hpp"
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

Gcmsc::Gcmsc(const ArmModel<6>& arm) : arm_(arm) {
  state_.arm_cache = DhCache(arm_);
  state_.hc_cache = DhCache(handControllerModel());
}

ValidationError Gcmsc::start(const GcmscParams& p, const JointArg<6>& q_now) {
  const ValidationError e = validate(p);
  if (!e.ok()) return e;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(q_now(i))) {
      return ValidationError{ParamField::kInitialJoints, ParamReason::kNotFinite, i};
    }
  }
  if (!withinJointLimits(arm_, q_now)) {
    return ValidationError{ParamField::kInitialJoints, ParamReason::kOutsideJointLimits, -1};
  }
  // Everything below is computed into locals first so that a rejection changes nothing.
  const Transform trTool_inv = p.system.trTool.inverse(Eigen::Isometry);
  const Transform trTnInit = forwardKinematics(arm_, q_now) * p.system.trTool;
  const Transform dest =
      p.fusion.trajectory ? absoluteDestination(p.trajectory, trTnInit) : trTnInit;
  if (p.fusion.trajectory) {
    JointVec<6> q_dest;
    if (puma560::ik(arm_, dest * trTool_inv, q_now, q_dest) != puma560::IkStatus::kOk) {
      return ValidationError{ParamField::kTrTnDest, ParamReason::kUnreachable, -1};
    }
  }

  params_ = p;
  const DhCache arm_cache = state_.arm_cache;
  const DhCache hc_cache = state_.hc_cache;
  state_ = GcmscState{};
  state_.arm_cache = arm_cache;
  state_.hc_cache = hc_cache;
  GcmscState& s = state_;
  s.dt = p.system.cartesianPeriod;
  const double tp = config::kPaperCartesianPeriodS;
  s.force_rate = p.force.forceGains / tp;
  Vec4 spring_rate;
  for (int i = 0; i < 4; ++i) spring_rate(i) = -std::log(1.0 - p.springs.springGains(i)) / tp;
  s.spring_frac = springFractions(spring_rate, s.dt);
  s.joint_rate = p.jointSensor.jointSensorGain / tp;
  s.trTool_inv = trTool_inv;
  s.trTnInit = trTnInit;
  s.trTnDestAbs = dest;
  s.trForceToTeleop = p.force.trForce.inverse(Eigen::Isometry) * p.teleop.trTeleop;
  s.tn_sense = p.trajectory.trNom * p.force.trSense;
  s.tn_force = p.trajectory.trNom * p.force.trForce;
  s.dest_nom = dest * p.trajectory.trNom;
  s.nom_inv = p.trajectory.trNom.inverse(Eigen::Isometry);
  const Transform drive0 = p.fusion.trajectory ? initialDrive(trTnInit, p.trajectory.trNom, dest)
                                               : Transform::Identity();
  s.plan = planTrajectory(p.trajectory, drive0);
  if (!p.fusion.trajectory) {
    s.plan.duration = p.trajectory.timeVelVal;  // hold NOM for the nominal segment's time
  }
  s.trDrive = drive0;
  s.trTn = trTnInit;
  s.q_cmd = q_now;
  s.need_wrench = p.fusion.force || p.monitor.forceMonitor || p.monitor.torqueMonitor ||
                  (p.fusion.teleop && p.teleop.forceReflection) || selectsForce(p.monitor.select);
  s.window = static_cast<int>(std::lround(p.monitor.testTime / config::kMonitorSamplePeriodS));
  s.next_sample = config::kMonitorSamplePeriodS;
  s.termination.reset(s.window, p.monitor.select);

  status_ = GcmscStatus{};
  status_.segment = GcmscSegment::kNominal;
  status_.result = GcmscResult::kRunning;
  status_.q = q_now;
  status_.q_cmd = q_now;
  status_.trTn = trTnInit;
  return e;
}

GcmscResult Gcmsc::step(const GcmscInputs& in, GcmscOutputs& out) {
  GcmscState& s = state_;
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

void Gcmsc::stepRunning(const GcmscInputs& in, GcmscOutputs& out) {
  GcmscState& s = state_;
  const GcmscParams& p = params_;
  const double dt = s.dt;

  if (in.operator_stop) {
    abort(GcmscResult::kOperatorStop);
    return;
  }
  // Sensors: a sample the primitive needs that is flagged, invalid, too old or not finite is a
  // fault, not a value.
  if (in.sensor_fault || !in.q.allFinite()) {
    abort(GcmscResult::kSensorFault);
    return;
  }
  if (s.need_wrench &&
      (!in.wrench_valid || !(in.wrench_age <= p.system.maxSensorAge) || !in.wrench.allFinite())) {
    abort(GcmscResult::kSensorFault);
    return;
  }
  if (p.fusion.teleop &&
      (!in.hand_valid || !(in.hand_age <= p.system.maxSensorAge) || !in.hand.allFinite())) {
    abort(GcmscResult::kSensorFault);
    return;
  }

  ++status_.cycle;
  ++s.segment_cycles;
  const double t_prev = static_cast<double>(status_.cycle - 1) * dt;
  const double t_now = static_cast<double>(status_.cycle) * dt;
  const double seg_t = static_cast<double>(s.segment_cycles) * dt;
  status_.time = t_now;
  status_.segment_time = seg_t;
  status_.q = in.q;

  // Measured pose: T6 frames, TN, orientation w.r.t. WORLD, Jacobian at TN.
  std::array<Transform, 7> f;
  s.arm_cache.forwardAll(in.q, f);
  const Transform tn = f[6] * p.system.trTool;
  const Mat3 r_world_tn = p.system.trBase.linear() * tn.linear();

  // Contact wrench (also for the monitors and force reflection).
  ForceControlOut fc;
  if (s.need_wrench) {
    forceControl(p.force, p.system.trSensor, s.tn_sense, s.tn_force, s.force_rate, r_world_tn,
                 in.wrench, dt, fc);
  }
  out.contact_force = fc.contact_force;
  out.sense_force = fc.sense;
  status_.contact_force = fc.contact_force;

  // Trajectory (nominal segment only).
  if (status_.segment == GcmscSegment::kNominal) {
    s.trDrive = p.fusion.trajectory ? driveTransform(s.plan, profile(s.plan, seg_t))
                                    : Transform::Identity();
  } else {
    s.trDrive = Transform::Identity();
  }

  // Sensor-based motion (paper III): the sources' differential motions are merged at the
  // current NOM frame and the sum is integrated into trDel by one premultiplication (eqs. 5, 6;
  // to first order the same as premultiplying each in turn, and one rotation instead of four).
  // Force control and dither enter as the paper defines them; teleoperation and the joint
  // sensor compute a desired motion of NOM and enter with a minus sign (a perturbation d on
  // trDel moves NOM by -d, ring equation).
  Vec6 d_sum = Vec6::Zero();
  if (p.fusion.force) d_sum += fc.d_nom;                              // eq. 5
  if (p.fusion.dither) d_sum += ditherStep(p.dither, t_prev, t_now);  // eq. 6

  Jacobian<6> j_hc;
  Transform grip = Transform::Identity();
  const bool hc_needed = p.fusion.teleop;
  const Mat3 r_world_teleop = r_world_tn * p.trajectory.trNom.linear() * p.teleop.trTeleop.linear();
  if (hc_needed) {
    std::array<Transform, 7> hf;
    s.hc_cache.forwardAll(in.hand, hf);
    grip = hf[6];
    jacobianFromFrames(hf, Vec3::Zero(), j_hc);
    if (s.hand_prev_valid) {
      const JointVec<6> dh = in.hand - s.hand_prev;
      d_sum -= teleopStep(p.teleop, j_hc, grip.linear(), r_world_teleop, dh, dt);
    }
    s.hand_prev = in.hand;
    s.hand_prev_valid = true;
  }

  JointSensorOut js;
  if (p.fusion.jointSensor || p.monitor.jSafetyMonitor) {
    Jacobian<6> j_arm;
    jacobianFromFrames(f, p.system.trTool.translation(), j_arm);
    jointSensor(p.jointSensor, s.joint_rate, p.monitor.jSafetyLimit, arm_, in.q, j_arm, tn.linear(),
                p.trajectory.trNom, dt, p.fusion.jointSensor, js);
    if (p.fusion.jointSensor) d_sum -= js.d_nom;
  }
  Transform del = s.trDel;
  if (!d_sum.isZero(0.0)) premultiply(d_sum, del);
  if (p.fusion.springs) applySprings(p.springs, s.spring_frac, dt, del);  // eq. 8

  // Ring equation (eq. 1).
  // trTn = trTnDest trNom trDrive^-1 trDel^-1 trNom^-1 (solveRing with the constant products
  // taken once at start).
  const Transform trTn =
      s.dest_nom * s.trDrive.inverse(Eigen::Isometry) * del.inverse(Eigen::Isometry) * s.nom_inv;

  // Threshold monitors on the updated trDel and this cycle's contact wrench.
  const double pos = del.translation().norm();
  // The equivalent angle costs a quaternion and an atan2: only when something uses it.
  const bool at_sample =
      status_.segment == GcmscSegment::kEnding && seg_t >= s.next_sample - kTimeEps;
  const double ang =
      (p.monitor.orientMonitor || at_sample) ? equivalentAxisAngle(del.linear()).angle : 0.0;
  const double fmag = fc.contact_force.head<3>().norm();
  const double tmag = fc.contact_force.tail<3>().norm();
  struct Check {
    bool on;
    double value;
    double threshold;
    GcmscMonitor id;
    GcmscResult result;
  };
  const Check checks[] = {
      {p.monitor.posMonitor, pos, p.monitor.posThreshold, GcmscMonitor::kPosThreshold,
       GcmscResult::kPosThreshold},
      {p.monitor.orientMonitor, ang, p.monitor.orientThreshold, GcmscMonitor::kOrientThreshold,
       GcmscResult::kOrientThreshold},
      {p.monitor.forceMonitor, fmag, p.monitor.forceThreshold, GcmscMonitor::kForceThreshold,
       GcmscResult::kForceThreshold},
      {p.monitor.torqueMonitor, tmag, p.monitor.torqueThreshold, GcmscMonitor::kTorqueThreshold,
       GcmscResult::kTorqueThreshold},
  };
  status_.nearest_monitor = GcmscMonitor::kNone;
  status_.nearest_ratio = 0.0;
  GcmscResult fired = GcmscResult::kRunning;
  for (const Check& c : checks) {
    if (!c.on) continue;
    const double ratio = c.value / c.threshold;
    if (ratio > status_.nearest_ratio) {
      status_.nearest_ratio = ratio;
      status_.nearest_monitor = c.id;
    }
    if (fired == GcmscResult::kRunning && c.value > c.threshold) fired = c.result;
  }
  if (p.monitor.jSafetyMonitor && js.nearest.joint >= 0) {
    if (js.nearest.ratio > status_.nearest_ratio) {
      status_.nearest_ratio = js.nearest.ratio;
      status_.nearest_monitor = GcmscMonitor::kJointSafetyLimit;
    }
    if (fired == GcmscResult::kRunning && js.nearest.ratio > 1.0) {
      fired = GcmscResult::kJointSafetyLimit;
    }
  }
  s.trDel = del;
  status_.trDel = del;
  if (fired != GcmscResult::kRunning) {
    abort(fired);  // this cycle's setpoint is not sent: the arm holds the last one
    return;
  }

  // Inverse kinematics from the last setpoint (keeps the configuration, continuous).
  JointVec<6> q_new;
  if (puma560::ik(arm_, trTn * s.trTool_inv, s.q_cmd, q_new) != puma560::IkStatus::kOk) {
    abort(GcmscResult::kIkFailure);
    return;
  }
  s.q_cmd = q_new;
  s.trTn = trTn;
  status_.q_cmd = q_new;
  status_.trTn = trTn;

  // Force reflection.
  if (hc_needed && p.teleop.forceReflection) {
    out.hand_torque = forceReflection(p.teleop, j_hc, grip.linear(), r_world_teleop,
                                      s.trForceToTeleop, fc.contact_force);
  } else {
    out.hand_torque.setZero();
  }

  // Segments.
  if (status_.segment == GcmscSegment::kNominal) {
    if (seg_t >= s.plan.duration - kTimeEps) {
      status_.segment = GcmscSegment::kEnding;
      s.segment_cycles = 0;
      s.next_sample = config::kMonitorSamplePeriodS;
    }
    return;
  }
  // Ending segment: termination conditions every 200 ms, then endTime.
  if (at_sample) {
    s.next_sample += config::kMonitorSamplePeriodS;
    TerminationSample ts;
    ts.trans_err = pos;
    ts.ang_err = anyOrientationSpring(p.springs.selVectSp)
                     ? springAngle(p.springs.selVectSp, del.linear()).theta
                     : ang;
    ts.force_err = fc.error.head<3>().norm();
    ts.torque_err = fc.error.tail<3>().norm();
    const std::uint8_t met = s.termination.add(ts, p.monitor);
    status_.conditions_met = met;
    status_.window_full = s.termination.full();
    if (p.monitor.select != 0 && status_.window_full && met == p.monitor.select) {
      abort(GcmscResult::kEndConditionsMet);
      return;
    }
  }
  if (seg_t >= p.monitor.endTime - kTimeEps) {
    abort(GcmscResult::kEndTime);
  }
}

void Gcmsc::abort(GcmscResult cause) {
  if (!running()) return;
  if (cause == GcmscResult::kRunning || cause == GcmscResult::kIdle) cause = GcmscResult::kAborted;
  status_.result = cause;
  status_.segment = GcmscSegment::kStopped;
}

}  // namespace gcmsc
