#include "executive/gripper_command.hpp"

#include <cmath>

namespace gcmsc::board {

namespace p = can::protocol;

const char* toString(GripperResult r) noexcept {
  switch (r) {
    case GripperResult::kNone:
      return "none";
    case GripperResult::kRunning:
      return "running";
    case GripperResult::kReachedWidth:
      return "reached_width";
    case GripperResult::kClosedOnObject:
      return "closed_on_object";
    case GripperResult::kClosedEmpty:
      return "closed_empty";
    case GripperResult::kBlocked:
      return "blocked";
    case GripperResult::kTimeout:
      return "gripper_timeout";
    case GripperResult::kFault:
      return "gripper_fault";
    case GripperResult::kAborted:
      return "gripper_aborted";
  }
  return "?";
}

const char* toString(GripperRequestError e) noexcept {
  switch (e) {
    case GripperRequestError::kOk:
      return "ok";
    case GripperRequestError::kWidth:
      return "width outside 0..100 mm";
    case GripperRequestError::kForceLimit:
      return "force limit outside 0..200 N (close: above 0)";
    case GripperRequestError::kSpeed:
      return "speed outside (0, 100] mm/s";
    case GripperRequestError::kTimeout:
      return "timeout outside (0, 600] s";
    case GripperRequestError::kBusy:
      return "a gripper command is running";
  }
  return "?";
}

const char* fieldOf(GripperRequestError e) noexcept {
  switch (e) {
    case GripperRequestError::kWidth:
      return "width";
    case GripperRequestError::kForceLimit:
      return "force_limit";
    case GripperRequestError::kSpeed:
      return "speed";
    case GripperRequestError::kTimeout:
      return "timeout";
    case GripperRequestError::kOk:
    case GripperRequestError::kBusy:
      break;
  }
  return "";
}

namespace {
bool within(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}
}  // namespace

GripperRequestError GripperCommand::check(const GripperRequest& r) noexcept {
  if (!within(r.width_m, 0.0, p::kGripperMaxWidthM)) return GripperRequestError::kWidth;
  if (!within(r.force_limit_n, 0.0, p::kGripperMaxForceN) ||
      (r.op == GripperOp::kClose && !(r.force_limit_n > 0.0))) {
    return GripperRequestError::kForceLimit;
  }
  if (!within(r.speed_m_s, 0.0, p::kGripperMaxSpeedMS) || !(r.speed_m_s > 0.0))
    return GripperRequestError::kSpeed;
  if (!within(r.timeout_s, 0.0, kMaxTimeoutS) || !(r.timeout_s > 0.0))
    return GripperRequestError::kTimeout;
  return GripperRequestError::kOk;
}

GripperRequestError GripperCommand::start(const GripperRequest& r) noexcept {
  if (running()) return GripperRequestError::kBusy;
  const GripperRequestError e = check(r);
  if (e != GripperRequestError::kOk) return e;
  req_ = r;
  if (req_.op == GripperOp::kOpen && req_.width_m == 0.0) req_.width_m = kOpenWidthM;
  can::GripperCommand c;
  c.mode = req_.op == GripperOp::kClose ? p::kGripModeGrasp : p::kGripModePosition;
  c.target_width_m = req_.op == GripperOp::kClose ? 0.0 : req_.width_m;
  c.force_limit_n = req_.force_limit_n;
  c.speed_m_s = req_.speed_m_s;
  out_ = c;
  result_ = GripperResult::kRunning;
  faults_ = 0;
  elapsed_s_ = 0;
  seen_motion_ = false;
  return GripperRequestError::kOk;
}

void GripperCommand::holdHere() noexcept {
  can::GripperCommand c = out_;
  c.mode = p::kGripModeHold;
  out_ = c;
}

void GripperCommand::finish(GripperResult r, const can::GripperStatus& s) noexcept {
  result_ = r;
  final_width_m_ = s.width_m;
  final_force_n_ = s.finger_force_n;
  if (r == GripperResult::kTimeout || r == GripperResult::kFault) holdHere();
}

void GripperCommand::abort() noexcept {
  if (!running()) return;
  result_ = GripperResult::kAborted;
  holdHere();
}

GripperResult GripperCommand::step(const can::GripperStatus& s, std::uint32_t faults,
                                   double dt) noexcept {
  if (!running()) return result_;
  elapsed_s_ += dt;
  if (faults != 0) {
    faults_ = faults;
    finish(GripperResult::kFault, s);
    return result_;
  }
  // The state a status reports belongs to the command it was sampled under: a result counts
  // only after the gripper has been seen acting on this command (moving, or already there in
  // the mode this command set), so the previous command's end state is not taken for this one's.
  const bool grasp = out_.mode == p::kGripModeGrasp;
  if (s.state == p::kGripStateMoving) seen_motion_ = true;
  const bool at_width = std::fabs(s.width_m - out_.target_width_m) <= 2e-4;
  const bool valid =
      seen_motion_ ||
      (grasp ? (s.state == p::kGripStateHolding || s.state == p::kGripStateClosedEmpty)
             : (s.state == p::kGripStateAtWidth && at_width));
  if (valid) {
    if (grasp && s.state == p::kGripStateHolding) {
      finish(GripperResult::kClosedOnObject, s);
    } else if (grasp && s.state == p::kGripStateClosedEmpty) {
      finish(GripperResult::kClosedEmpty, s);
    } else if (!grasp && s.state == p::kGripStateAtWidth && at_width) {
      finish(GripperResult::kReachedWidth, s);
    } else if (!grasp && s.state == p::kGripStateHolding) {
      finish(GripperResult::kBlocked, s);
    }
  }
  if (running() && elapsed_s_ >= req_.timeout_s) finish(GripperResult::kTimeout, s);
  return result_;
}

}  // namespace gcmsc::board
