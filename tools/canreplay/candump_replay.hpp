// The candump log reader of gcmsc-canreplay: a log (candump -L, or gcmsc-sim --can-log) fed
// line by line through the GCMSC drivers in listen-only mode. Every SYNC on can0 opens a cycle,
// the frames of all buses go to a CanMaster, and a CanSupervisor judges each cycle as the
// executive would. Host-only (stdio).
#pragma once

#include <cstdint>
#include <cstdio>

#include "drivers/devices/can_master.hpp"

namespace gcmsc::canreplay {

/// A bus port holding one frame: the replay pushes, the master's poll() takes it.
class ReplayPort final : public can::Bus {
 public:
  void push(const can::Frame& f) {
    frame_ = f;
    full_ = true;
  }
  can::SendStatus send(const can::Frame&) noexcept override {
    return can::SendStatus::kOk;
  }  // listen-only
  can::RecvStatus receive(can::Frame& f) noexcept override;
  can::BusState state() const noexcept override { return can::BusState::kErrorActive; }
  const can::BusCounters& counters() const noexcept override { return counters_; }
  can::RestartStatus restart() noexcept override { return can::RestartStatus::kNotBusOff; }
  bool fdEnabled() const noexcept override { return true; }

 private:
  can::Frame frame_;
  bool full_ = false;
  can::BusCounters counters_;
};

struct ReplayTotals {
  long lines = 0;          ///< lines read
  long frames = 0;         ///< frame lines parsed
  long cycles = 0;         ///< SYNCs on can0 that decoded
  long faulty = 0;         ///< cycles the supervisor found faults in
  long master_frames = 0;  ///< frames the master itself sends (not consumed by it)
  long polled = 0;         ///< frames given to the master's poll()
};

/// One replay: feed the log's lines in order, then finish().
class CandumpReplay {
 public:
  /// @param faults per-cycle fault lines go here (nullptr: none are printed)
  explicit CandumpReplay(std::FILE* faults);
  /// One line of the log (with or without its newline). Blank lines and '#' comments are
  /// skipped. False for a line that is not a candump frame or names a bus outside the layout;
  /// then err holds "name:line: why" and the replay's state is as before the line.
  bool feed(const char* line, const char* name, char* err, int err_size);
  /// Closes the last cycle.
  void finish();
  [[nodiscard]] const ReplayTotals& totals() const { return t_; }
  [[nodiscard]] const can::CanMaster& master() const { return master_; }

 private:
  void closeCycle(std::int64_t t);

  std::FILE* faults_;
  ReplayPort ports_[can::protocol::kBusCount];
  can::Bus* buses_[can::protocol::kBusCount];
  can::CanMaster master_;
  can::CanSupervisor sup_;
  ReplayTotals t_;
  bool in_cycle_ = false;
  std::int64_t last_t_ = 0;
};

}  // namespace gcmsc::canreplay
