#include "core/gcmsc/force_control.hpp"

#include <algorithm>
#include <cmath>

#include "core/arm/arm_model.hpp"
#include "core/geometry/geometry.hpp"

namespace gcmsc {

Vec6 gravityWrenchTn(const MassProp& m, const Mat3& r_world_tn) {
  const Vec3 g_world(0.0, 0.0, -kGravity);
  const Vec3 f = r_world_tn.transpose() * (m.mass * g_world);
  Vec6 w;
  w.head<3>() = f;
  w.tail<3>() = m.com.cross(f);
  return w;
}

Vec6 deadZoneFilter(const Vec6& w, const Vec6& dz) {
  Vec6 out;
  for (int i = 0; i < 6; ++i) {
    const double a = std::abs(w(i)) - dz(i);
    out(i) = a > 0.0 ? std::copysign(a, w(i)) : 0.0;
  }
  return out;
}

void forceControl(const ForceParams& p, const Transform& trSensor, const Transform& tn_sense,
                  const Transform& tn_force, const Vec6& gain_rate, const Mat3& r_world_tn,
                  const Vec6& wrench_sensor, double dt, ForceControlOut& out) {
  const Vec6 total_tn = wrenchFromFrame(trSensor, wrench_sensor);                   // 1
  out.contact_tn = total_tn - gravityWrenchTn(p.massProp, r_world_tn);              // 2
  out.sense = deadZoneFilter(wrenchToFrame(tn_sense, out.contact_tn), p.deadZone);  // 3, 4
  out.contact_force = wrenchToFrame(tn_force, out.contact_tn);
  out.limited = 0;
  for (int i = 0; i < 6; ++i) {  // 5, 6
    const bool sel = p.selVectFc[static_cast<std::size_t>(i)];
    out.error(i) = sel ? p.forceSetpoints(i) - out.sense(i) : 0.0;
    const double lim = p.maxForceVel(i) * dt;
    const double raw = gain_rate(i) * dt * out.error(i);
    out.d_force(i) = std::clamp(raw, -lim, lim);
    if (std::abs(raw) > lim * (1.0 + 1e-9)) out.limited |= static_cast<std::uint8_t>(1u << i);
  }
  out.d_nom = diffFromFrame(p.trForce, out.d_force);  // 7 (eq. 4)
}

}  // namespace gcmsc
