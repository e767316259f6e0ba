// The card's clock: CLOCK_MONOTONIC in nanoseconds and an absolute sleep until a time
// (clock_nanosleep(TIMER_ABSTIME), restarted after a signal). Header-only, so that the host's
// timing program (tools/wcet/host_timing.cpp) paces its frames with the card's clock.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

#include "executive/executive.hpp"

namespace gcmsc::board {

/// CLOCK_MONOTONIC [ns].
inline std::uint64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

/// Sleeps until CLOCK_MONOTONIC reaches t_ns [ns].
inline void sleepUntilNs(std::uint64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000u);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000u);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// The executive's TimeSource on the card.
class MonotonicClock final : public TimeSource {
 public:
  std::uint64_t nowNs() override { return monotonicNs(); }
  void waitUntilNs(std::uint64_t t_ns) override { sleepUntilNs(t_ns); }
};

}  // namespace gcmsc::board
