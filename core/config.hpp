// Every compile-time size of GCMSC's core, in one place (STYLE.md rule 5).
// Buffers elsewhere are sized from these and checked with static_assert.
#pragma once

#include <cstddef>

namespace gcmsc::config {

/// Joints of the arm the product ships for (PUMA 560).
inline constexpr int kArmJoints = 6;
/// Largest arm the templates are instantiated for (a 7-DOF arm may follow).
inline constexpr int kMaxArmJoints = 7;
/// Joints of the 6-DOF hand controller (teleoperation sensor, paper IV.D).
inline constexpr int kHandControllerJoints = 6;

/// Paper Sec. VII: the reference Cartesian sample interval its gains belong to [s].
inline constexpr double kPaperCartesianPeriodS = 0.010;
/// Paper Sec. V: termination conditions are sampled every 200 ms [s].
inline constexpr double kMonitorSamplePeriodS = 0.200;
/// Longest termination-condition window (testTime) the static ring buffer holds.
inline constexpr std::size_t kMaxMonitorWindowSamples = 64;  // 12.8 s at 200 ms

/// Most obstacles the virtual force field holds (FieldParams::obstacles). Six keeps an
/// obstacle's index a valid ValidationError element index on the uplink (0..5).
inline constexpr std::size_t kMaxFieldObstacles = 6;

static_assert(kArmJoints <= kMaxArmJoints, "arm larger than the configured maximum");

}  // namespace gcmsc::config
