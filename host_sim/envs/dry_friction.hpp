// Dry (Coulomb) friction whose break-away level changes with position, for the card's connector
// and the bolt's thread (host code). MuJoCo's frictionloss is one constant per joint; these
// scenes need a level that depends on where the joint is (connector pins, a tightened bolt).
//
// Model: elasto-plastic ("bristle") friction. The contact sticks through a stiff spring-damper
// (stiffness k, damping c) whose deflection z follows the joint's motion; when the spring force
// would exceed the level, z is clipped to it and the joint slips with force = level. So a load
// below the level holds the joint still (no creep, unlike a smooth tanh law), and the stuck
// joint yields only elastically by at most level / k.
#pragma once

#include <algorithm>
#include <cmath>

namespace gcmsc::sim {

struct DryFriction {
  double k = 0.0;  ///< stick stiffness [N/m or N m/rad]
  double c = 0.0;  ///< stick damping [N s/m or N m s/rad]
  double z = 0.0;  ///< spring deflection [m or rad]

  /// Friction force on the joint (opposes its motion) for joint velocity v over one step dt
  /// with break-away level `level` (>= 0). Updates z.
  double step(double v, double level, double dt) {
    const double zt = z + v * dt;
    if (k * std::abs(zt) >= level) {  // slipping: force at the level, spring at its limit
      const double s = zt >= 0.0 ? 1.0 : -1.0;
      z = s * level / k;
      return -s * level;
    }
    z = zt;
    const double f = k * z + c * v;
    return -std::clamp(f, -level, level);
  }
  void reset() { z = 0.0; }
};

}  // namespace gcmsc::sim
