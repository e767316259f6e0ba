// Monitors (paper Sec. V).
//
// Threshold monitors, evaluated every cycle of both segments on the newly computed trDel and the
// cycle's contact wrench; a value strictly greater than its threshold stops the motion. When
// several fire on one cycle the first in this order is reported: posThreshold (|trDel p|),
// orientThreshold (equivalent angle of trDel), forceThreshold (|contact force| at FORCE),
// torqueThreshold (|contact torque| at FORCE), jSafetyLimit (distance of a joint to one of its
// limits or to a singularity less than jSafetyLimit of that joint).
//
// Termination conditions (ending segment only), selected by `select` (bit order in params.hpp:
// bit 0 endTransErr, 1 endAngErr, 2 endTransVel, 3 endAngVel, 4 endForceErr, 5 endTorqueErr,
// 6 endForceVel, 7 endTorqueVel). Every 200 ms of ending-segment time (at 0.2 s, 0.4 s, ...:
// the first cycle at or after each multiple) four quantities are sampled:
//   transErr  = |trDel p| over the position DOFs: p's components along the FORCE axes that
//               selVectFc does not put under force control (all three when force control is off);
//   angErr    = the orientation spring's theta of trDel (springs.hpp; the equivalent angle when
//               no orientation spring DOF is selected);
//   forceErr  = |force-error vector| over the selected translational DOFs of selVectFc;
//   torqueErr = the same over the rotational DOFs (errors as force control computes them, SENSE).
// With n = monitorWindowSamples(testTime), each *Err condition is the moving average A_k of the
// last n samples, and each *Vel condition the rate of change of that average,
// |A_k - A_{k-1}| / 0.2 s = |c_k - c_{k-n}| / (n 0.2 s) (n + 1 samples). A condition is
// satisfied when its value is below its parameter; the conditions are tested once the window
// is full (n samples, n + 1 if any *Vel bit is selected) at each fresh sample, and the
// primitive ends with kEndConditionsMet when all selected ones are satisfied. select == 0 tests
// nothing: the ending segment then runs to endTime (the paper's ORU insertion, "completed on the
// time monitor").
#pragma once

#include <array>
#include <cstdint>

#include "core/config.hpp"
#include "core/eigen.hpp"
#include "core/gcmsc/joint_sensor.hpp"
#include "core/gcmsc/params.hpp"
#include "core/gcmsc/result.hpp"

namespace gcmsc {

/// What the threshold monitors watch this cycle.
struct MonitoredValues {
  double pos = 0.0;     ///< |trDel p| [m]
  double ang = 0.0;     ///< equivalent angle of trDel [rad] (0 when not computed)
  double force = 0.0;   ///< |contact force| at FORCE [N]
  double torque = 0.0;  ///< |contact torque| at FORCE [N m]
};

/// @param trDel the updated trDel; @param contact_force contact wrench at FORCE [N, N m]
/// @param with_angle compute the equivalent angle (a quaternion and an atan2)
[[nodiscard]] MonitoredValues monitoredValues(const Transform& trDel, const Vec6& contact_force,
                                              bool with_angle);

/// The threshold monitors' outcome for one cycle.
struct MonitorVerdict {
  GcmscResult fired = GcmscResult::kRunning;   ///< the first that fired, kRunning if none
  GcmscMonitor nearest = GcmscMonitor::kNone;  ///< the enabled monitor nearest to firing
  double nearest_ratio = 0.0;  ///< its value / threshold (>= 1 fires); 0 if none enabled
};

/// Evaluates the enabled threshold monitors in the order above.
/// @param joint the joint sensor's nearest approach (joint -1: not computed this cycle)
[[nodiscard]] MonitorVerdict thresholdMonitors(const MonitorCommonParams& p,
                                               const MonitoredValues& v,
                                               const JointLimitDistance& joint);

/// Samples in a window of testTime [s]: the 200 ms samples taken in the last testTime, i.e.
/// floor(testTime / 200 ms) (a window that is not a whole number of samples is rounded down;
/// 1e-6 of a sample absorbs binary rounding, so 1.0 s is 5). Clamped to
/// config::kMaxMonitorWindowSamples + 1; 0 below one sample or for a non-finite testTime.
[[nodiscard]] std::size_t monitorWindowSamples(double testTime);

/// endTransErr's sample: |trDel p| "including only the position degree of freedom components".
/// The position DOFs are those force control does not select: p is taken along the FORCE axes
/// (where selVectFc applies) and its components with selVectFc 0 are kept; with force control
/// off all three are. @param p trDel's p [m] (NOM axes); @param r_nom_force trForce's rotation
[[nodiscard]] double positionDofError(const Vec3& p, const Mat3& r_nom_force,
                                      const SelVect& selVectFc, bool force_on);

/// The four sampled quantities.
struct TerminationSample {
  double trans_err = 0.0;   ///< [m]
  double ang_err = 0.0;     ///< [rad]
  double force_err = 0.0;   ///< [N]
  double torque_err = 0.0;  ///< [N m]
};

/// Static ring buffer of termination samples and the moving averages over testTime.
class TerminationMonitor {
 public:
  static constexpr std::size_t kCapacity = config::kMaxMonitorWindowSamples + 1;

  /// @param window n = testTime / 200 ms (1 .. kMaxMonitorWindowSamples)
  void reset(int window, std::uint8_t select);
  /// Adds a sample; returns the bit mask of selected conditions that are satisfied (0 until the
  /// window is full).
  std::uint8_t add(const TerminationSample& s, const MonitorCommonParams& p);
  [[nodiscard]] bool full() const;
  /// The eight conditions in select_bit order (trans, ang, transVel, angVel, force, torque,
  /// forceVel, torqueVel): moving averages of the errors, rates of change of those averages
  /// (0 until n + 1 samples are held).
  [[nodiscard]] const std::array<double, 8>& means() const { return means_; }
  [[nodiscard]] std::size_t count() const { return count_; }

 private:
  std::array<TerminationSample, kCapacity> buf_{};
  std::size_t head_ = 0;   ///< next write position
  std::size_t count_ = 0;  ///< samples held (<= kCapacity)
  std::size_t window_ = 1;
  std::uint8_t select_ = 0;
  std::array<double, 8> means_{};
};

}  // namespace gcmsc
