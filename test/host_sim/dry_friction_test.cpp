// DryFriction (host_sim/envs/dry_friction.hpp), the position-dependent Coulomb friction of the
// card and bolt scenes: a load below the level holds a body still (no creep), one above it slips
// with the force at the level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host_sim/envs/dry_friction.hpp"

namespace gcmsc::sim {
namespace {

/// A 0.5 kg body under force `load` (ramped up over the first 0.5 s, as force control builds a
/// contact force) against friction `level`, 1 ms semi-implicit Euler steps (as MuJoCo's Euler
/// integrator treats an applied force); returns the travel after `t` s.
double travel(double load, double level, double t, double* v_end = nullptr) {
  DryFriction f;
  f.k = 2.0e5;
  f.c = 300.0;
  const double m = 0.5, dt = 0.001;
  double x = 0.0, v = 0.0;
  for (int i = 0; i < static_cast<int>(t / dt); ++i) {
    const double fr = f.step(v, level, dt);
    const double ramp = std::min(1.0, i * dt / 0.5);
    v += (load * ramp + fr) / m * dt;
    x += v * dt;
  }
  if (v_end) *v_end = v;
  return x;
}

TEST(DryFriction, ALoadBelowTheLevelHoldsTheBodyWithoutCreep) {
  const double x1 = travel(50.0, 55.0, 1.0);
  const double x5 = travel(50.0, 55.0, 5.0);
  EXPECT_LT(std::abs(x1), 50.0 / 2.0e5 * 1.5);  // only the stick spring's give
  EXPECT_NEAR(x5, x1, 1e-7);                    // and no creep after that
}

TEST(DryFriction, ALoadAboveTheLevelSlipsWithTheForceAtTheLevel) {
  double v = 0.0;
  const double x = travel(60.0, 55.0, 1.0, &v);
  // Slipping from where the ramp passes 55 N (0.458 s), then (60 - 55) N on 0.5 kg = 10 m/s^2
  // at the end: v = integral of (load(t) - 55) / m = 0.5 x 0.042 s x 10 + 0.5 s x 10 = 5.2 m/s.
  EXPECT_NEAR(v, 5.2, 0.1);
  EXPECT_GT(x, 1.0);
}

TEST(DryFriction, TheLevelCanChangeWhileStuck) {
  DryFriction f;
  f.k = 1000.0;
  // Pushed to a 4 N spring force against a 10 N level, the contact holds: force -4 N.
  double fr = 0.0;
  for (int i = 0; i < 4; ++i) fr = f.step(1.0, 10.0, 0.001);
  EXPECT_NEAR(fr, -4.0, 1e-9);
  // The level drops below the spring force: it slips at once, the force at the new level.
  EXPECT_NEAR(f.step(0.0, 2.0, 0.001), -2.0, 1e-9);
  EXPECT_NEAR(f.z, 2.0 / 1000.0, 1e-12);
}

}  // namespace
}  // namespace gcmsc::sim
