// The host remotes' log of rejected datagrams, rate-limited: a flood of forged or replayed
// frames becomes one summary line a period (counts per reason), not a line per datagram in the
// remote's single loop. The first rejection after a quiet period is printed at once, in full.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/uplink/wire.hpp"

namespace gcmsc::uplink::host {

class RejectLog {
 public:
  /// At most one line per period [s] (the first rejection after a quiet period at once).
  explicit RejectLog(double period = 1.0) : period_(period) {}
  /// Counts one rejected datagram from `from` at now [s]; the line to print now, or "".
  std::string add(double now, DecodeStatus s, const std::string& from);
  /// The summary of what was counted and not printed yet, once a period has passed since the
  /// last line (or at once with force); "" if nothing is due.
  std::string due(double now, bool force = false);
  /// Datagrams counted in total and in summary lines (not each printed).
  [[nodiscard]] std::uint64_t total() const { return total_; }
  [[nodiscard]] std::uint64_t lines() const { return lines_; }

 private:
  double period_;
  double last_line_ = -1e300;
  std::array<std::uint32_t, static_cast<std::size_t>(DecodeStatus::kCount)> pending_{};
  std::uint32_t n_pending_ = 0;
  std::string last_from_;
  std::uint64_t total_ = 0;
  std::uint64_t lines_ = 0;
};

}  // namespace gcmsc::uplink::host
