// Force control (paper IV.B), in the paper's order:
//  1. F/T reading (the wrench the load exerts on the sensor, SENSOR frame) to TN by rigid-body
//     force transformation (trSensor = TN -> SENSOR);
//  2. the weight of massProp (mass at com in TN; gravity along -z of WORLD, the TN orientation
//     w.r.t. WORLD from trBase and the measured pose) subtracted: what remains is the wrench the
//     environment exerts on the tool, at TN;
//  3. projected to SENSE (TN -> SENSE = trNom * trSense);
//  4. dead zone: each component's magnitude reduced by deadZone, zero if below it;
//  5. in the selVectFc DOFs of FORCE: error = forceSetpoints - (SENSE wrench); the paper computes
//     the errors "in the FORCE frame using the forces projected into the SENSE frame": the six
//     SENSE components are used, component by component, as the FORCE components. SENSE is where
//     forces are felt, FORCE where they act (the paper's plate-levelling case); with both at the
//     contact point no moment is felt and no rotation follows;
//  6. d_f = rate * dt * error with rate = forceGains / 0.01 s (gain convention, params.hpp),
//     each element limited to maxForceVel * dt;
//  7. FORCE -> NOM by eq. 4 (diffFromFrame(trForce, d_f)); the caller premultiplies
//     diffTransform(d_nom) onto trDel (eq. 5).
// Sign: with the ring equation's trDel on the TN side, a perturbation d moves the arm by -d, so
// a setpoint of -15 N along z drives the tool along +z until the environment pushes back with
// 15 N (the paper's ORU insertion).
#pragma once

#include <cstdint>

#include "core/eigen.hpp"
#include "core/gcmsc/params.hpp"

namespace gcmsc {

/// Weight of the load as a wrench at the TN origin, in TN [N, N m].
/// @param r_world_tn orientation of TN in WORLD
Vec6 gravityWrenchTn(const MassProp& m, const Mat3& r_world_tn);
/// Each component's magnitude reduced by dz (>= 0), zero when it is below dz.
Vec6 deadZoneFilter(const Vec6& w, const Vec6& dz);

struct ForceControlOut {
  Vec6 contact_tn = Vec6::Zero();     ///< contact wrench at TN, in TN
  Vec6 sense = Vec6::Zero();          ///< in SENSE after the dead zone
  Vec6 contact_force = Vec6::Zero();  ///< contact wrench at FORCE, in FORCE (rigid, no dead zone)
  Vec6 error = Vec6::Zero();          ///< forceSetpoints - sense in selected DOFs, else 0
  Vec6 d_force = Vec6::Zero();        ///< differential motion in FORCE (eq. 3), limited
  Vec6 d_nom = Vec6::Zero();          ///< the same in NOM (eq. 4)
  /// Bit i: maxForceVel(i) cut d_force(i) this cycle (by more than 1e-9 of the limit, so a
  /// commanded speed equal to the limit does not count).
  std::uint8_t limited = 0;
};

/// Contact wrenches (steps 1-4) and the force-control perturbation (steps 5-7).
/// @param trSensor TN -> SENSOR; @param tn_sense TN -> SENSE (trNom * trSense);
/// @param tn_force TN -> FORCE (trNom * trForce), both computed once at start
/// @param gain_rate forceGains / kPaperCartesianPeriodS [m/(N s), rad/(N m s)]
/// @param wrench_sensor F/T reading in SENSOR [N, N m]; @param dt Cartesian period [s]
void forceControl(const ForceParams& p, const Transform& trSensor, const Transform& tn_sense,
                  const Transform& tn_force, const Vec6& gain_rate, const Mat3& r_world_tn,
                  const Vec6& wrench_sensor, double dt, ForceControlOut& out);

}  // namespace gcmsc
