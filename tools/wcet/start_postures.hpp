// The start postures gcmsc-wcet-a64 and gcmsc-wcet-host try in order until start() accepts a
// parameter set: 0 is the scenario's own (a paper task's: its host_sim scene's), the others are
// fallbacks for a motion out of reach or across a limit from it. Core types only (both ISAs).
#pragma once

#include "core/arm/arm_model.hpp"

namespace gcmsc::wcet {

inline constexpr int kPostures = 5;

inline JointVec<6> posture(int k, const JointVec<6>& q0) {
  JointVec<6> q = q0;
  if (k == 1) q << 0.0, 0.7853981633974483, 3.141592653589793, 0.0, 0.7853981633974483, 0.0;
  if (k == 2) q << 0.0, 0.3, -2.6, 0.0, 0.9, 0.0;
  if (k == 3) q << 0.5, 0.6, -2.9, 0.2, 0.7, -0.3;
  if (k == 4) q << 0.0, -0.5, -2.0, 0.0, -0.8, 0.0;
  return q;
}

}  // namespace gcmsc::wcet
