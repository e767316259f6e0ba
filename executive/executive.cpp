#include "executive/executive.hpp"

#include "core/assert.hpp"

namespace gcmsc::board {

namespace {

std::uint32_t gcd(std::uint32_t a, std::uint32_t b) {
  // Euclid; at most ~46 steps for 32-bit values (Fibonacci bound), kept visibly bounded.
  for (int i = 0; i < 64 && b != 0; ++i) {
    const std::uint32_t t = a % b;
    a = b;
    b = t;
  }
  return a;
}

bool runsIn(const TaskSpec& t, ExecState s) {
  return (t.states & stateBit(s)) != 0;
}

bool dueIn(const TaskSpec& t, std::uint64_t frame) {
  return frame % t.period_frames == t.phase_frames;
}

std::uint32_t clampNs(std::uint64_t v) {
  return v > 0xFFFFFFFFull ? 0xFFFFFFFFu : static_cast<std::uint32_t>(v);
}

}  // namespace

Executive::Executive(const ExecConfig& cfg, const TaskSpec* tasks, std::size_t n_tasks,
                     const StartCheck* checks, std::size_t n_checks, TimeSource& time,
                     ArmSafetyPort& safety, WatchdogPort* hw_watchdog)
    : cfg_(cfg),
      tasks_(tasks),
      n_tasks_(n_tasks),
      checks_(checks),
      n_checks_(n_checks),
      time_(time),
      safety_(safety),
      hw_watchdog_(hw_watchdog) {}

ConfigError Executive::validate() const {
  if (cfg_.frame_ns == 0 || cfg_.watchdog_timeout_ns < cfg_.frame_ns || cfg_.ramp_frames == 0) {
    return ConfigError::kBadFrame;
  }
  if (n_tasks_ == 0 || tasks_ == nullptr) return ConfigError::kNoTasks;
  if (n_tasks_ > kMaxTasks) return ConfigError::kTooManyTasks;
  if (n_checks_ > kMaxStartChecks) return ConfigError::kTooManyChecks;
  if (n_checks_ > 0 && checks_ == nullptr) return ConfigError::kNullCheck;
  for (std::size_t i = 0; i < n_checks_; ++i) {
    if (checks_[i].fn == nullptr) return ConfigError::kNullCheck;
  }
  std::uint32_t hyper = 1;
  for (std::size_t i = 0; i < n_tasks_; ++i) {
    const TaskSpec& t = tasks_[i];
    if (t.fn == nullptr) return ConfigError::kNullTask;
    if (t.period_frames == 0 || t.period_frames > kMaxTaskPeriodFrames) {
      return ConfigError::kBadPeriod;
    }
    if (t.phase_frames >= t.period_frames) return ConfigError::kBadPhase;
    if (t.offset_ns >= t.deadline_ns || t.deadline_ns > cfg_.frame_ns ||
        static_cast<std::uint64_t>(t.offset_ns) + t.budget_ns > t.deadline_ns) {
      return ConfigError::kBadWindow;
    }
    const std::uint64_t l =
        static_cast<std::uint64_t>(hyper) / gcd(hyper, t.period_frames) * t.period_frames;
    if (l > kMaxHyperperiodFrames) return ConfigError::kBadPeriod;
    hyper = static_cast<std::uint32_t>(l);
  }
  // Every frame of the hyperperiod must fit the budgets of the tasks due in it.
  for (std::uint32_t f = 0; f < hyper; ++f) {
    std::uint64_t load = 0;
    for (std::size_t i = 0; i < n_tasks_; ++i) {
      if (dueIn(tasks_[i], f)) load += tasks_[i].budget_ns;
    }
    if (load > cfg_.frame_ns) return ConfigError::kFrameOverload;
  }
  return ConfigError::kNone;
}

ExecStatus Executive::init() {
  if (state_ != ExecState::kInit) return ExecStatus::kWrongState;
  setAmps(false);
  torque_scale_ = 0.0;
  safety_.setTorqueScale(0.0);
  config_error_ = validate();
  if (config_error_ != ConfigError::kNone) {
    state_ = ExecState::kFault;
    return ExecStatus::kBadConfig;
  }
  // Execution order: by offset, ties kept in table order (insertion sort, n <= kMaxTasks).
  for (std::size_t i = 0; i < n_tasks_; ++i) {
    std::size_t k = i;
    while (k > 0 && tasks_[order_[k - 1]].offset_ns > tasks_[i].offset_ns) {
      order_[k] = order_[k - 1];
      --k;
    }
    order_[k] = i;
  }
  state_ = ExecState::kIdle;
  return ExecStatus::kOk;
}

ExecStatus Executive::requestStart() {
  if (state_ != ExecState::kIdle) return ExecStatus::kWrongState;
  failed_check_ = kMaxStartChecks;
  for (std::size_t i = 0; i < n_checks_; ++i) {
    if (!checks_[i].fn(checks_[i].ctx)) {
      failed_check_ = i;
      return ExecStatus::kCheckFailed;
    }
  }
  // Every check passed: hold the present position at full torque, enable the amplifiers last.
  cause_ = StopCause::kNone;
  cause_detail_ = 0;
  deadline_task_ = kMaxTasks;
  safety_.holdPosition();
  torque_scale_ = 1.0;
  safety_.setTorqueScale(1.0);
  setAmps(true);
  state_ = ExecState::kRunning;
  return ExecStatus::kOk;
}

ExecStatus Executive::requestStop() {
  if (state_ != ExecState::kRunning) return ExecStatus::kWrongState;
  beginStop(StopCause::kStopRequested, 0);
  return ExecStatus::kOk;
}

void Executive::reportFault(StopCause cause, std::uint32_t detail) {
  if (state_ == ExecState::kRunning) {
    beginStop(cause, detail);
  } else if (state_ == ExecState::kStopping) {
    // Already stopping: an orderly stop now ends in fault; the first cause stays latched.
    stop_ends_in_fault_ = true;
  } else if (state_ == ExecState::kIdle) {
    enterFault(cause, detail);
  }
}

ExecStatus Executive::clearFault() {
  if (state_ != ExecState::kFault || config_error_ != ConfigError::kNone) {
    return ExecStatus::kWrongState;
  }
  setAmps(false);
  watchdog_tripped_ = false;
  watchdog_armed_ = false;
  state_ = ExecState::kIdle;
  return ExecStatus::kOk;
}

void Executive::setAmps(bool on) {
  amps_enabled_ = on;
  safety_.setAmplifiersEnabled(on);
}

void Executive::notifyStop(StopCause cause) {
  if (stop_hook_ != nullptr) stop_hook_(stop_hook_ctx_, cause);
}

void Executive::beginStop(StopCause cause, std::uint32_t detail) {
  notifyStop(cause);
  cause_ = cause;
  cause_detail_ = detail;
  stop_ends_in_fault_ = cause != StopCause::kStopRequested && cause != StopCause::kPrimitiveEnded;
  stop_frames_ = 0;
  safety_.holdPosition();
  state_ = ExecState::kStopping;
}

void Executive::enterFault(StopCause cause, std::uint32_t detail) {
  if (state_ == ExecState::kRunning || state_ == ExecState::kIdle) notifyStop(cause);
  if (cause_ == StopCause::kNone) {
    cause_ = cause;
    cause_detail_ = detail;
  }
  torque_scale_ = 0.0;
  safety_.setTorqueScale(0.0);
  setAmps(false);
  state_ = ExecState::kFault;
}

// Safe stop, one step per frame: hold position at full torque for hold_frames, ramp the torque
// scale linearly to zero over ramp_frames, then disable the amplifiers.
void Executive::advanceStop() {
  ++stop_frames_;
  if (stop_frames_ <= cfg_.hold_frames) return;
  const std::uint32_t k = stop_frames_ - cfg_.hold_frames;
  if (k < cfg_.ramp_frames) {
    torque_scale_ = 1.0 - static_cast<double>(k) / static_cast<double>(cfg_.ramp_frames);
    safety_.setTorqueScale(torque_scale_);
    return;
  }
  torque_scale_ = 0.0;
  safety_.setTorqueScale(0.0);
  setAmps(false);
  state_ = stop_ends_in_fault_ ? ExecState::kFault : ExecState::kIdle;
}

bool Executive::watchdogCheck(std::uint64_t now_ns) {
  if (!watchdog_armed_ || watchdog_tripped_) return watchdog_tripped_;
  if (now_ns > last_kick_ns_ && now_ns - last_kick_ns_ > cfg_.watchdog_timeout_ns) {
    watchdog_tripped_ = true;
    // The executive itself is late: no ramp, amplifiers off now.
    torque_scale_ = 0.0;
    safety_.setTorqueScale(0.0);
    setAmps(false);
  }
  return watchdog_tripped_;
}

void Executive::runFrame(std::uint64_t frame, std::uint64_t frame_start_ns) {
  if (state_ == ExecState::kInit) return;
  if (watchdogCheck(time_.nowNs()) && state_ != ExecState::kFault) {
    enterFault(StopCause::kWatchdogExpired, 0);
  }
  // A skipped minor frame is a missed deadline of every task due in it.
  if (have_frame_ && frame != last_frame_ + 1) {
    frames_skipped_ += frame > last_frame_ ? frame - last_frame_ - 1 : 1;
    if (state_ == ExecState::kRunning) {
      deadline_task_ = kMaxTasks;
      beginStop(StopCause::kDeadlineMissed, static_cast<std::uint32_t>(frame - last_frame_));
    }
  }
  have_frame_ = true;
  last_frame_ = frame;
  bool healthy = true;
  std::uint64_t busy = 0;
  for (std::size_t k = 0; k < n_tasks_; ++k) {
    const std::size_t i = order_[k];
    const TaskSpec& t = tasks_[i];
    if (!runsIn(t, state_) || !dueIn(t, frame)) continue;
    const std::uint64_t release = frame_start_ns + t.offset_ns;
    if (time_.nowNs() < release) time_.waitUntilNs(release);
    const std::uint64_t t0 = time_.nowNs();
    t.fn(t.ctx);
    const std::uint64_t t1 = time_.nowNs();
    TaskStats& s = stats_[i];
    const std::uint32_t exec = clampNs(t1 - t0);
    ++s.runs;
    busy += exec;
    s.last_ns = exec;
    s.total_ns += exec;
    if (exec > s.max_ns) s.max_ns = exec;
    const std::uint32_t late = clampNs(t0 > release ? t0 - release : 0);
    if (late > s.max_release_lateness_ns) s.max_release_lateness_ns = late;
    if (exec > t.budget_ns) ++s.overruns;
    if (t1 > frame_start_ns + t.deadline_ns) {
      ++s.deadline_misses;
      healthy = false;
      if (state_ == ExecState::kRunning) {
        deadline_task_ = i;
        beginStop(StopCause::kDeadlineMissed, static_cast<std::uint32_t>(i));
      }
    }
  }
  if (state_ == ExecState::kStopping) advanceStop();
  ++frames_run_;
  last_frame_busy_ns_ = clampNs(busy);
  if (last_frame_busy_ns_ > max_frame_busy_ns_) max_frame_busy_ns_ = last_frame_busy_ns_;
  if (healthy && !watchdog_tripped_) {
    last_kick_ns_ = time_.nowNs();
    watchdog_armed_ = true;
    if (hw_watchdog_ != nullptr) hw_watchdog_->kick();
  }
}

const TaskStats& Executive::stats(std::size_t task) const {
  GCMSC_ASSERT(task < n_tasks_);
  return stats_[task];
}

std::size_t Executive::order(std::size_t k) const {
  GCMSC_ASSERT(k < n_tasks_);
  return order_[k];
}

}  // namespace gcmsc::board
