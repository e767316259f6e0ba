// Every compile-time size of the cyclic executive (STYLE.md rule 5).
#pragma once

#include <cstddef>
#include <cstdint>

namespace gcmsc::board {

/// Entries of the static task table (servo, Cartesian, telemetry, command, housekeeping, spare).
inline constexpr std::size_t kMaxTasks = 8;
/// Checks of the safe start.
inline constexpr std::size_t kMaxStartChecks = 8;
/// Longest task period in minor frames; bounds the frame-load check over the hyperperiod.
inline constexpr std::uint32_t kMaxTaskPeriodFrames = 1000;
/// Longest hyperperiod (lcm of the periods) the frame-load check walks, in minor frames.
inline constexpr std::uint32_t kMaxHyperperiodFrames = 10000;

}  // namespace gcmsc::board
