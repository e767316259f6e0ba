// Internal state of Gcmsc (not part of the stable interface: may change freely).
#pragma once

#include <cstdint>

#include "core/arm/arm_model.hpp"
#include "core/eigen.hpp"
#include "core/gcmsc/force_field.hpp"
#include "core/gcmsc/kinematics_cache.hpp"
#include "core/gcmsc/monitors.hpp"
#include "core/gcmsc/params.hpp"
#include "core/gcmsc/trajectory.hpp"

namespace gcmsc {

template <int N>
struct GcmscStateT {
  double dt = config::kPaperCartesianPeriodS;  ///< cartesianPeriod [s]
  // Per-sample gains as rates (computed once in start(), see params.hpp).
  Vec6 force_rate = Vec6::Zero();                ///< forceGains / 0.01 s
  Vec4 spring_frac = Vec4::Zero();               ///< per-cycle fraction 1 - exp(-rate dt)
  JointVec<N> joint_rate = JointVec<N>::Zero();  ///< jointSensorGain / 0.01 s
  double field_rate = 0.0;                       ///< fieldGain / 0.01 s [m^2/s]
  FieldFrames field_frames;                      ///< obstacle frames from BASE
  Transform trTool_inv = Transform::Identity();
  Transform trTnInit = Transform::Identity();
  Transform trTnDestAbs = Transform::Identity();
  Transform trForceToTeleop = Transform::Identity();
  Transform tn_sense = Transform::Identity();  ///< trNom * trSense
  Transform tn_force = Transform::Identity();  ///< trNom * trForce
  Transform dest_nom = Transform::Identity();  ///< trTnDest (absolute) * trNom
  Transform nom_inv = Transform::Identity();   ///< trNom^-1
  TrajectoryPlan plan;
  Transform trDel = Transform::Identity();
  Transform trDrive = Transform::Identity();
  Transform trTn = Transform::Identity();
  JointVec<N> q_cmd = JointVec<N>::Zero();
  JointVec<6> hand_prev = JointVec<6>::Zero();
  bool hand_prev_valid = false;
  bool need_wrench = false;
  std::uint32_t segment_cycles = 0;
  double next_sample = 0.0;  ///< ending-segment time of the next termination sample [s]
  int window = 1;
  TerminationMonitor termination;
  DhCacheT<N> arm_cache;
  DhCache hc_cache;
};

}  // namespace gcmsc
