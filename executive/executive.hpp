// The cyclic executive of the arm controller: a static, fixed-order task table run once per
// minor frame (the servo period), with per-task execution times, high-water marks, overruns and
// deadline misses recorded every frame, a software watchdog, and the arm's state machine
// (init, idle, running, stopping, fault) with a safe start and a safe stop.
//
// Target-independent: no heap, no exceptions, no clock, no OS. Time arrives two ways: the frame
// number and its nominal start time are passed to runFrame(), and execution times are read from
// the TimeSource port handed to the constructor (the Linux card reads CLOCK_MONOTONIC, the
// firmware SysTick, host tests a fake). The same object code runs in host_sim and on both targets.
#pragma once

#include <cstddef>
#include <cstdint>

#include "executive/executive_config.hpp"

namespace gcmsc::board {

/// The arm's operating states.
enum class ExecState : std::uint8_t { kInit, kIdle, kRunning, kStopping, kFault };

/// Bit of a state in TaskSpec::states.
constexpr std::uint8_t stateBit(ExecState s) {
  return static_cast<std::uint8_t>(1u << static_cast<unsigned>(s));
}
inline constexpr std::uint8_t kActiveStates =
    stateBit(ExecState::kRunning) | stateBit(ExecState::kStopping);
inline constexpr std::uint8_t kAlwaysStates =
    stateBit(ExecState::kIdle) | stateBit(ExecState::kRunning) | stateBit(ExecState::kStopping) |
    stateBit(ExecState::kFault);

/// Why the arm stopped (or was refused). Each cause has its own code; exactly one is latched
/// per stop, the first one seen.
enum class StopCause : std::uint8_t {
  kNone,
  kStopRequested,    ///< a commanded, orderly stop (ends in idle)
  kDeadlineMissed,   ///< a task finished after its deadline, or a minor frame was skipped
  kWatchdogExpired,  ///< no healthy frame completed within the watchdog timeout
  kTaskFault,        ///< a task or the driver fault supervisor reported a fault (detail: its code)
  kPrimitiveEnded,   ///< the primitive finished (its own result code is kept by its owner)
  // Typed driver faults (can::FaultSet, mapped by driver_faults.hpp; detail: FaultSet::bits).
  kSensorStale,         ///< an encoder, amplifier or F/T sample missed its servo cycle
  kAmplifierFault,      ///< an amplifier reported a fault
  kHeartbeatLost,       ///< a node's heartbeat is missing or it is not operational
  kBusOff,              ///< a CAN controller is bus-off
  kHandControllerLost,  ///< hand-controller samples are missing
};

/// Status of an executive call. An error changes nothing.
enum class [[nodiscard]] ExecStatus : std::uint8_t{
    kOk,
    kBadConfig,    ///< the task table or configuration is invalid (see configError())
    kWrongState,   ///< the call is not allowed in the current state
    kCheckFailed,  ///< a start check failed (see failedCheck()); amplifiers stay disabled
};

/// What is wrong with a configuration (first error found by init()).
enum class ConfigError : std::uint8_t {
  kNone,
  kNoTasks,
  kTooManyTasks,
  kTooManyChecks,
  kNullTask,
  kBadPeriod,      ///< period 0 or > kMaxTaskPeriodFrames, or hyperperiod too long
  kBadPhase,       ///< phase_frames >= period_frames
  kBadWindow,      ///< offset >= deadline, deadline > frame, or offset + budget > deadline
  kFrameOverload,  ///< in some minor frame the due tasks' budgets exceed the frame
  kBadFrame,       ///< frame_ns == 0, watchdog timeout shorter than a frame, or bad ramp
  kNullCheck,
};

/// One entry of the static task table. A task is a plain function and its context pointer.
struct TaskSpec {
  const char* name;
  std::uint32_t period_frames;  ///< runs every period_frames minor frames (>= 1)
  std::uint32_t phase_frames;   ///< ... in the frames where frame % period_frames == phase_frames
  std::uint32_t offset_ns;      ///< release offset from the minor frame's start [ns]
  std::uint32_t budget_ns;      ///< execution-time budget; exceeding it is an overrun [ns]
  std::uint32_t deadline_ns;    ///< must finish by frame start + deadline_ns (<= frame) [ns]
  std::uint8_t states;          ///< bitmask of stateBit(); the states the task runs in
  void (*fn)(void* ctx);
  void* ctx;
};

/// One check of the safe start (encoders fresh, amplifiers report ready, bus up, ...).
struct StartCheck {
  const char* name;
  bool (*fn)(void* ctx);  ///< true when the check passes
  void* ctx;
};

/// Per-task timing record, updated every time the task runs.
struct TaskStats {
  std::uint32_t runs;
  std::uint32_t overruns;                 ///< runs whose execution time exceeded budget_ns
  std::uint32_t deadline_misses;          ///< runs that finished after the deadline
  std::uint32_t last_ns;                  ///< execution time of the last run [ns]
  std::uint32_t max_ns;                   ///< high-water mark of the execution time [ns]
  std::uint64_t total_ns;                 ///< sum of execution times (mean = total_ns / runs) [ns]
  std::uint32_t max_release_lateness_ns;  ///< worst start after frame start + offset [ns]
};

/// Time source port: a monotonic time in nanoseconds (any epoch), and a wait until a time.
class TimeSource {
 public:
  virtual std::uint64_t nowNs() = 0;
  /// Returns at or after t_ns (the Linux card sleeps, the firmware waits, a fake jumps).
  virtual void waitUntilNs(std::uint64_t t_ns) = 0;

 protected:
  ~TimeSource() = default;  // non-virtual: no deleting destructor, no operator delete
};

/// The arm's safety outputs, as the servo and amplifier drivers implement them.
class ArmSafetyPort {
 public:
  virtual void setAmplifiersEnabled(bool on) = 0;
  /// Latch the current joint positions as the servo setpoint (hold position).
  virtual void holdPosition() = 0;
  /// Scale of the servo's torque limit, 1 = full, 0 = none.
  virtual void setTorqueScale(double scale) = 0;

 protected:
  ~ArmSafetyPort() = default;
};

/// A hardware watchdog (kicked only after a healthy frame). Optional.
class WatchdogPort {
 public:
  virtual void kick() = 0;

 protected:
  ~WatchdogPort() = default;
};

struct ExecConfig {
  std::uint32_t frame_ns;             ///< minor frame = servo period [ns] (1,000,000)
  std::uint32_t watchdog_timeout_ns;  ///< longest time between healthy frames [ns]
  std::uint32_t hold_frames;          ///< safe stop: frames holding position at full torque
  std::uint32_t ramp_frames;          ///< safe stop: frames ramping the torque scale to 0 (>= 1)
};

/// Default configuration: 1 ms frame, 3 ms watchdog, 2 hold frames, 50 ms torque ramp.
inline constexpr ExecConfig kDefaultExecConfig{1'000'000u, 3'000'000u, 2u, 50u};

class Executive {
 public:
  /// `tasks` and `checks` must outlive the executive (they are static tables).
  Executive(const ExecConfig& cfg, const TaskSpec* tasks, std::size_t n_tasks,
            const StartCheck* checks, std::size_t n_checks, TimeSource& time, ArmSafetyPort& safety,
            WatchdogPort* hw_watchdog);

  /// Validates the configuration and the task table; amplifiers are disabled.
  /// init -> idle, or init -> fault with kBadConfig (configError() says why).
  ExecStatus init();

  /// Safe start: idle -> running only when every start check passes; the amplifiers are
  /// enabled last. A failing check leaves the state idle and the amplifiers disabled.
  ExecStatus requestStart();
  /// Orderly stop: running -> stopping (kStopRequested), ends in idle.
  ExecStatus requestStop();
  /// A fault from a task or the driver supervisor: running -> stopping, ends in fault.
  /// In idle the state goes to fault directly. The first cause is latched.
  void reportFault(StopCause cause, std::uint32_t detail);
  /// Called once when a stop begins (or a fault is entered) with its cause: the owner of the
  /// primitive ends it with the matching result code (primitiveResultFor). nullptr: none.
  void setStopHook(void (*fn)(void* ctx, StopCause cause), void* ctx) {
    stop_hook_ = fn;
    stop_hook_ctx_ = ctx;
  }
  /// fault -> idle, when the watchdog is healthy; amplifiers stay disabled.
  ExecStatus clearFault();

  /// Runs minor frame number `frame` whose nominal start is `frame_start_ns`: checks the
  /// watchdog and skipped frames, then runs the due tasks in offset order, releasing each no
  /// earlier than its offset, timing it, and advancing the safe stop.
  void runFrame(std::uint64_t frame, std::uint64_t frame_start_ns);

  /// To be called from an independent context (timer interrupt): disables the amplifiers at
  /// once if no healthy frame has completed within the timeout. Returns true if expired.
  bool watchdogCheck(std::uint64_t now_ns);

  ExecState state() const { return state_; }
  StopCause stopCause() const { return cause_; }
  std::uint32_t stopDetail() const { return cause_detail_; }
  /// Index of the task that missed its deadline (kMaxTasks if a skipped frame).
  std::size_t deadlineTask() const { return deadline_task_; }
  ConfigError configError() const { return config_error_; }
  /// Index of the first failing start check of the last refused start.
  std::size_t failedCheck() const { return failed_check_; }
  bool amplifiersEnabled() const { return amps_enabled_; }
  double torqueScale() const { return torque_scale_; }
  const TaskStats& stats(std::size_t task) const;
  std::size_t taskCount() const { return n_tasks_; }
  std::uint64_t framesRun() const { return frames_run_; }
  std::uint64_t framesSkipped() const { return frames_skipped_; }
  /// Sum of the task execution times of the last frame, and its high-water mark [ns].
  std::uint32_t lastFrameBusyNs() const { return last_frame_busy_ns_; }
  std::uint32_t maxFrameBusyNs() const { return max_frame_busy_ns_; }
  /// Execution order within a frame: order(k) is the task run k-th (sorted by offset).
  std::size_t order(std::size_t k) const;

 private:
  void setAmps(bool on);
  void notifyStop(StopCause cause);
  void beginStop(StopCause cause, std::uint32_t detail);
  void advanceStop();
  void enterFault(StopCause cause, std::uint32_t detail);
  ConfigError validate() const;

  ExecConfig cfg_;
  const TaskSpec* tasks_;
  std::size_t n_tasks_;
  const StartCheck* checks_;
  std::size_t n_checks_;
  TimeSource& time_;
  ArmSafetyPort& safety_;
  WatchdogPort* hw_watchdog_;
  void (*stop_hook_)(void*, StopCause) = nullptr;
  void* stop_hook_ctx_ = nullptr;

  ExecState state_ = ExecState::kInit;
  StopCause cause_ = StopCause::kNone;
  std::uint32_t cause_detail_ = 0;
  bool stop_ends_in_fault_ = false;
  std::uint32_t stop_frames_ = 0;
  double torque_scale_ = 0.0;
  bool amps_enabled_ = false;
  ConfigError config_error_ = ConfigError::kNone;
  std::size_t failed_check_ = kMaxStartChecks;
  std::size_t deadline_task_ = kMaxTasks;

  bool have_frame_ = false;
  std::uint64_t last_frame_ = 0;
  std::uint64_t frames_run_ = 0;
  std::uint64_t frames_skipped_ = 0;
  std::uint32_t last_frame_busy_ns_ = 0;
  std::uint32_t max_frame_busy_ns_ = 0;
  std::uint64_t last_kick_ns_ = 0;
  bool watchdog_armed_ = false;
  bool watchdog_tripped_ = false;

  std::size_t order_[kMaxTasks] = {};
  TaskStats stats_[kMaxTasks] = {};
};

}  // namespace gcmsc::board
