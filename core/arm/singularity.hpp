// A singularity as the paper's joint sensor (eq. 7) and its jSafetyLimit monitor see one: the
// joint whose motion approaches it, the value of that joint (the others held) at which the arm
// is singular, and the distance to it. The PUMA 560 gives these in closed form
// (puma560_singularity.hpp); a general arm estimates them from its manipulability
// (manipulability.hpp).
#pragma once

namespace gcmsc {

struct SingularApproach {
  int joint;  ///< 0-based index of the joint whose motion approaches/leaves this singularity
  double theta_limit;  ///< value of that joint [rad], others fixed, at which the arm is singular
                       ///< (nearest to the current one)
  double distance;     ///< |q[joint] - theta_limit| [rad]
};

/// Reported as the distance when no value of the joint makes the arm singular [rad].
inline constexpr double kNoSingularityDistance = 1e6;

}  // namespace gcmsc
