// Virtual force field (paper Sec. I: "A virtual force field sensor can aid the operator during
// teleoperation to keep the robot away from joint limits and objects"). The joint sensor (IV.E,
// eq. 7) covers joint limits and singularities; this source covers objects, on the same model:
// a push away from what is approached that grows as the inverse of the distance.
//
// The tool is a sphere of toolRadius about toolPoint (a point fixed in TN; toolPoint = 0,
// toolRadius = 0 is the TN origin). For each obstacle i its surface distance rho_i (the signed
// distance of the sphere's centre to the shape, less toolRadius; negative inside) and the unit
// gradient g_i (the direction that increases it) are taken at the measured pose. Where
// rho_i < rho0 (influenceDistance) the tool is pushed along g_i:
//     dx = sum_i rate * dt * (1/rho_i - 1/rho0) g_i,   rate = fieldGain / 0.01 s,
// eq. 7's K / (theta_actual - theta_limit) with the term at rho0 taken off so that the push starts
// from zero at the edge of the field (no step when the tool enters it). |dx| is limited to
// maxFieldVel * dt. dx is a translation of the tool sphere (hence of TN) in BASE; like the joint
// sensor's motion it is moved to NOM and enters trDel's merged perturbation as -d (a
// perturbation d on trDel moves NOM by -d, ring equation). An operator pushing at v towards a
// plane comes to rest where rate (1/rho - 1/rho0) = v, if v < maxFieldVel; faster than
// maxFieldVel the field cannot hold the tool and only the safetyDistance monitor stops it.
#pragma once

#include "core/eigen.hpp"
#include "core/gcmsc/monitors.hpp"
#include "core/gcmsc/params.hpp"

namespace gcmsc {

/// Distance of a point to one obstacle's surface and its gradient.
struct ObstacleDistance {
  double distance = 0.0;          ///< signed: > 0 outside, < 0 inside [m]
  Vec3 gradient = Vec3::UnitZ();  ///< unit, direction of increasing distance
};

/// Signed distance from p to the obstacle's surface, both in the obstacle's frame. Box: exact
/// (outside: to the nearest surface point; inside: minus the distance to the nearest face).
/// Where the gradient is undefined (a sphere's centre) it is +z of the frame.
[[nodiscard]] ObstacleDistance obstacleDistance(const Obstacle& o, const Vec3& p);

/// The field's result for one cycle.
struct FieldOut {
  Vec3 dx_base = Vec3::Zero();  ///< the tool's motion this cycle, in BASE [m]
  Vec6 d_nom = Vec6::Zero();    ///< the same as a differential motion of NOM, in NOM
  double nearest = 1e6;         ///< smallest rho over the obstacles [m] (1e6: none)
  int nearest_index = -1;       ///< its obstacle (-1: none)
};

/// The poses the field needs, fixed at start().
struct FieldFrames {
  Transform world_from_base = Transform::Identity();  ///< trBase
  Transform nom0_from_base = Transform::Identity();   ///< (trTnInit trNom)^-1
};

/// @param tn measured TN in BASE; @param rate fieldGain / 0.01 s [m^2/s]; @param dt [s]
/// @param compute_motion false: only the distances (field off, monitor on)
void forceField(const FieldParams& p, const FieldFrames& frames, const Transform& tn,
                const Transform& trNom, double rate, double dt, bool compute_motion, FieldOut& out);

/// The safetyDistance monitor, after the threshold monitors (monitors.hpp) in their order: fires
/// when the nearest rho < safetyDistance; its ratio is safetyDistance / rho (>= 1 fires).
void fieldMonitor(const FieldParams& p, const FieldOut& f, MonitorVerdict& v);

/// The repulsion law for one obstacle: the speed [m/s] of the push at distance rho [m].
[[nodiscard]] double fieldSpeed(double rate, double rho, double rho0);

}  // namespace gcmsc
