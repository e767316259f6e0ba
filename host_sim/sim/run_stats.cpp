#include "host_sim/sim/run_stats.hpp"

#include <algorithm>
#include <cmath>

#include "host_sim/sim/runner.hpp"

namespace gcmsc::sim {

void RunStats::begin(RunResult& rr, double period_s) {
  period_ = period_s;
  // Window for the force-driven speed: 50 ms whatever the period, so 1 ms and 10 ms agree.
  vel_window_ =
      static_cast<std::size_t>(std::max(1, static_cast<int>(std::lround(0.05 / period_s))));
  trdel_hist_.clear();
  rr.cycles = 0;
}

void RunStats::add(RunResult& rr, const GcmscOutputs& out, double env) {
  ++rr.cycles;
  rr.env_final = env;
  rr.env_min = std::min(rr.env_min, env);
  rr.env_max = std::max(rr.env_max, env);
  trdel_hist_.push_back(out.trDel.translation());
  if (trdel_hist_.size() > vel_window_ + 1) trdel_hist_.pop_front();
  if (trdel_hist_.size() == vel_window_ + 1) {
    const double v = (trdel_hist_.back() - trdel_hist_.front()).norm() /
                     (static_cast<double>(vel_window_) * period_) * 1000.0;
    rr.max_force_vel_mm_s = std::max(rr.max_force_vel_mm_s, v);
  }
  for (std::size_t i = 0; i < rr.force_vel_limited_cycles.size(); ++i) {
    if ((out.force_vel_limited >> i) & 1u) ++rr.force_vel_limited_cycles[i];
  }
  rr.max_abs_force_z_n = std::max(rr.max_abs_force_z_n, std::abs(out.contact_force(2)));
  rr.final_force_z_n = out.contact_force(2);
}

}  // namespace gcmsc::sim
