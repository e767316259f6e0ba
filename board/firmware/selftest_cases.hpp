// Inputs of the firmware self-test, shared by the firmware and by the host program that computes
// the expected outputs with the host build of core (test/board/gen/gen_expected.cpp).
#pragma once

#include <array>

namespace gcmsc::board::selftest {

inline constexpr int kKinCases = 8;
/// PUMA 560 joint angles [rad]: zero, Corke's ready and stretch poses, a near-singular wrist
/// (q5 ~ 0), a near-boundary elbow, and generic poses.
inline constexpr std::array<std::array<double, 6>, kKinCases> kKinQ{{
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0, 1.5707963267948966, -1.5707963267948966, 0.0, 0.0, 0.0},
    {0.0, 0.0, -1.5707963267948966, 0.0, 0.0, 0.0},
    {0.3, -0.7, 0.9, 0.4, 1e-6, -0.2},
    {-1.1, 0.4, 2.9, -2.0, 0.8, 3.0},
    {2.5, -1.9, 0.1, 1.2, -1.5, 0.7},
    {0.7854, 0.7854, 3.1416, 0.0, 0.7854, 0.0},
    {-2.8, 1.2, -0.6, 4.0, 1.7, -4.2},
}};
/// Largest allowed |firmware - host| of a transform or Jacobian entry (m, rad, dimensionless):
/// newlib and glibc sin/cos differ by about 1 ULP, the products by a few more.
inline constexpr double kKinTolerance = 1e-12;

}  // namespace gcmsc::board::selftest
