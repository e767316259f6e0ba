// The statistics result.json reports of a primitive, gathered every Cartesian cycle.
#pragma once

#include <cstddef>
#include <deque>

#include "core/gcmsc/gcmsc.hpp"

namespace gcmsc::sim {

struct RunResult;

class RunStats {
 public:
  /// A primitive of Cartesian period period_s [s] starts: its cycle count and speed window
  /// restart.
  void begin(RunResult& rr, double period_s);
  /// One Cartesian cycle's outputs and environment value.
  void add(RunResult& rr, const GcmscOutputs& out, double env);

 private:
  double period_ = 0.0;
  std::size_t vel_window_ = 1;  ///< cycles of the force-driven speed's window
  std::deque<Vec3> trdel_hist_;
};

}  // namespace gcmsc::sim
