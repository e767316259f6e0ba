#include "core/gcmsc/force_field.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/geometry.hpp"

namespace gcmsc {

namespace {

/// Below this distance [m] (touching or inside) the push uses it instead: the direction is still
/// the gradient's and maxFieldVel caps the magnitude, so the push stays finite.
constexpr double kMinRho = 1e-6;

double signOf(double x) {
  return x < 0.0 ? -1.0 : 1.0;
}

ObstacleDistance sphereDistance(const Obstacle& o, const Vec3& p) {
  ObstacleDistance d;
  const Vec3 v = p - o.center;
  const double n = v.norm();
  d.distance = n - o.radius;
  if (n > 0.0) d.gradient = v / n;
  return d;
}

ObstacleDistance boxDistance(const Obstacle& o, const Vec3& p) {
  ObstacleDistance d;
  const Vec3 q = p - o.center;
  const Vec3 a = q.cwiseAbs() - o.halfSize;  // > 0: outside the slab of that axis
  const Vec3 outside = a.cwiseMax(0.0);
  const double n = outside.norm();
  if (n > 0.0) {
    d.distance = n;
    for (int k = 0; k < 3; ++k) d.gradient(k) = signOf(q(k)) * outside(k) / n;
    return d;
  }
  int k = 0;  // inside: the nearest face is the axis with the largest (least negative) a
  for (int j = 1; j < 3; ++j) {
    if (a(j) > a(k)) k = j;
  }
  d.distance = a(k);
  d.gradient = Vec3::Zero();
  d.gradient(k) = signOf(q(k));
  return d;
}

ObstacleDistance planeDistance(const Obstacle& o, const Vec3& p) {
  ObstacleDistance d;
  d.gradient = o.normal.normalized();
  d.distance = d.gradient.dot(p - o.center);
  return d;
}

}  // namespace

ObstacleDistance obstacleDistance(const Obstacle& o, const Vec3& p) {
  switch (o.shape) {
    case ObstacleShape::kSphere:
      return sphereDistance(o, p);
    case ObstacleShape::kBox:
      return boxDistance(o, p);
    case ObstacleShape::kPlane:
      return planeDistance(o, p);
  }
  return ObstacleDistance{1e6, Vec3::UnitZ()};  // not reached: validate() checks the shape
}

double fieldSpeed(double rate, double rho, double rho0) {
  if (!(rho < rho0)) return 0.0;
  return rate * (1.0 / std::max(rho, kMinRho) - 1.0 / rho0);
}

void forceField(const FieldParams& p, const FieldFrames& frames, const Transform& tn,
                const Transform& trNom, double rate, double dt, bool compute_motion,
                FieldOut& out) {
  out = FieldOut{};
  const Vec3 tool = tn * p.toolPoint;
  Vec3 v = Vec3::Zero();  // summed push [m/s], BASE
  const std::size_t n = std::min<std::size_t>(p.count, config::kMaxFieldObstacles);
  for (std::size_t i = 0; i < n; ++i) {
    const Obstacle& o = p.obstacles[i];
    const Transform& t =
        o.frame == ObstacleFrame::kNom ? frames.nom0_from_base : frames.world_from_base;
    const ObstacleDistance od = obstacleDistance(o, t * tool);
    const double rho = od.distance - p.toolRadius;
    if (rho < out.nearest) {
      out.nearest = rho;
      out.nearest_index = static_cast<int>(i);
    }
    if (compute_motion) {
      v += fieldSpeed(rate, rho, p.influenceDistance) * (t.linear().transpose() * od.gradient);
    }
  }
  if (!compute_motion) return;
  out.dx_base = v * dt;
  const double lim = p.maxFieldVel * dt;
  const double len = out.dx_base.norm();
  if (len > lim) out.dx_base *= lim / len;
  Vec6 d_tn = Vec6::Zero();  // Paul's ^T d: a translation of TN, in TN axes
  d_tn.head<3>() = tn.linear().transpose() * out.dx_base;
  out.d_nom = diffToFrame(trNom, d_tn);
}

void fieldMonitor(const FieldParams& p, const FieldOut& f, MonitorVerdict& v) {
  if (!p.fieldMonitor || f.nearest_index < 0) return;
  const double ratio = f.nearest > 0.0 ? p.safetyDistance / f.nearest : 1e9;
  if (ratio > v.nearest_ratio) {
    v.nearest_ratio = ratio;
    v.nearest = GcmscMonitor::kObstacleDistance;
  }
  if (v.fired == GcmscResult::kRunning && f.nearest < p.safetyDistance) {
    v.fired = GcmscResult::kObstacleDistance;
  }
}

}  // namespace gcmsc
