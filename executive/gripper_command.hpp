// The gripper command (paper Sec. VII, the servoed gripper the grasp and ungrasp tasks of
// Sec. VIII need): open, close to a force limit, or move to a width, run by the executive beside
// the primitive, with its own result codes and a controlled stop. Each cycle step() reads the
// gripper's status and faults (drivers/devices/gripper.hpp) and gives the RPDO command to send:
//
//   open     position mode to kOpenWidthM (or the given width)  -> kReachedWidth | kBlocked
//   close    grasp mode at the force limit                       -> kClosedOnObject | kClosedEmpty
//   move_to  position mode to the width                          -> kReachedWidth | kBlocked
//   any      no result within timeout                            -> kTimeout
//   any      a gripper fault (stale, EMCY, heartbeat, device)    -> kFault
//
// A timeout or a fault is a controlled stop: the gripper is commanded to hold where it is
// (hold mode keeps the force on a grasped object: nothing is dropped by a stop), and the command
// ends with its code. A request is checked whole before anything moves; a bad one names its
// field and changes nothing. SI units; no heap, no clock (time arrives as the cycle period).
#pragma once

#include <cstdint>

#include "drivers/devices/codec.hpp"

namespace gcmsc::board {

enum class GripperOp : std::uint8_t { kOpen, kClose, kMoveTo };

struct GripperRequest {
  GripperOp op = GripperOp::kOpen;
  double width_m = 0;        ///< open / move_to: target width; open with 0: fully open [m]
  double force_limit_n = 0;  ///< close: grasp force; open / move_to: force cap on contact [N]
  double speed_m_s = 0.02;   ///< finger speed [m/s]
  double timeout_s = 5.0;    ///< the command ends with kTimeout after this long [s]
};

/// How a gripper command ended; kRunning while it runs, kNone before the first.
enum class GripperResult : std::uint8_t {
  kNone,
  kRunning,
  kReachedWidth,    ///< open / move_to: at the width
  kClosedOnObject,  ///< close: stopped on an object at the force limit
  kClosedEmpty,     ///< close: fully closed, nothing between the fingers
  kBlocked,         ///< open / move_to: stopped on an object short of the width
  kTimeout,         ///< no result within timeout_s (controlled stop: hold)
  kFault,           ///< a gripper fault (controlled stop: hold; faults() tells which)
  kAborted,         ///< abort() by the owner (an arm stop, an operator stop)
};

/// What is wrong with a request (the first field found).
enum class GripperRequestError : std::uint8_t {
  kOk,
  kWidth,       ///< width_m not finite or outside 0..kGripperMaxWidthM
  kForceLimit,  ///< force_limit_n not finite or outside its range (close: > 0)
  kSpeed,       ///< speed_m_s not finite or outside (0, kGripperMaxSpeedMS]
  kTimeout,     ///< timeout_s not finite or not > 0 (or above kMaxTimeoutS)
  kBusy,        ///< a command is running
};

[[nodiscard]] const char* toString(GripperResult r) noexcept;
[[nodiscard]] const char* toString(GripperRequestError e) noexcept;
/// The request's field an error names ("width", "force_limit", "speed", "timeout").
[[nodiscard]] const char* fieldOf(GripperRequestError e) noexcept;

class GripperCommand {
 public:
  static constexpr double kOpenWidthM = can::protocol::kGripperMaxWidthM;
  static constexpr double kMaxTimeoutS = 600.0;

  /// Checks the whole request; on kOk the command runs from the next step().
  [[nodiscard]] static GripperRequestError check(const GripperRequest& r) noexcept;
  [[nodiscard]] GripperRequestError start(const GripperRequest& r) noexcept;
  /// One cycle. @param s the gripper's last status  @param faults can::GripperFaultBit of this
  /// cycle  @param dt cycle period [s]. Returns kRunning until the command ends, then its result
  /// (once; afterwards result() keeps it).
  GripperResult step(const can::GripperStatus& s, std::uint32_t faults, double dt) noexcept;
  /// Ends a running command with kAborted and a controlled stop (hold).
  void abort() noexcept;
  /// The RPDO command of this cycle (before the first start: disabled).
  [[nodiscard]] const can::GripperCommand& output() const noexcept { return out_; }
  [[nodiscard]] bool running() const noexcept { return result_ == GripperResult::kRunning; }
  [[nodiscard]] GripperResult result() const noexcept { return result_; }
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_; }
  [[nodiscard]] double elapsed() const noexcept { return elapsed_s_; }
  /// Width and force when the command ended [m, N].
  [[nodiscard]] double finalWidth() const noexcept { return final_width_m_; }
  [[nodiscard]] double finalForce() const noexcept { return final_force_n_; }

 private:
  void finish(GripperResult r, const can::GripperStatus& s) noexcept;
  void holdHere() noexcept;
  GripperRequest req_;
  can::GripperCommand out_;
  GripperResult result_ = GripperResult::kNone;
  std::uint32_t faults_ = 0;
  double elapsed_s_ = 0;
  bool seen_motion_ = false;
  double final_width_m_ = 0;
  double final_force_n_ = 0;
};

}  // namespace gcmsc::board
