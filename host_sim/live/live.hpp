// gcmsc-sim TASK.toml --live: the task run paced to the wall clock with the hand controller
// taken from an input device instead of the task's [operator] script.
//
// The device goes the scripted operator's way: once per Cartesian cycle, at the cycle boundary,
// it is sampled (input.hpp); its six deflections are a grip velocity (liveTrans mm/s, liveRot
// deg/s per full deflection) in the axes the primitive reads the grip in (GRIP for teleMode
// tool, HC-BASE for world and camera); core's hand-controller model turns that motion into
// hand-controller joint increments (gripJointStep); they are appended to the runner's operator
// script (SimRunner::operatorScript) as one-cycle segments, which the runner hands to the
// hand-controller emulator, CAN bus and driver exactly as it does a task file's [operator]
// script. The end button is the script's end_s (the hand controller's Buttons bit over CAN),
// stop its stop_s, abort its abort_s. The script so built is what --record-operator writes,
// so a replay of that file gives the same log.
#pragma once

#include <string>
#include <vector>

#include "core/arm/arm_model.hpp"
#include "host_sim/live/input.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace gcmsc::live {

/// What a view gets once per displayed frame (host_sim/live/README.md, "Plugging in a view").
struct LiveFrame {
  const sim::SimRunner* runner = nullptr;  ///< plant() (MuJoCo model and state), status()
  double t_task = 0.0;                     ///< primitive time [s]
  double t_plant = 0.0;                    ///< plant time [s], settle included
  double wall_s = 0.0;                     ///< wall time since the run started [s]
  /// The reflected wrench: the contact wrench at FORCE in FORCE [N, N m], what force
  /// reflection sends to the hand (core's forceReflection), and its cue strength 0..1.
  Vec6 reflected = Vec6::Zero();
  /// The force-reflection torques the hand controller applies [N m] (zero unless the task has
  /// teleop.forceReflection), and the cue strength 0..1.
  JointVec<6> hand_torque = JointVec<6>::Zero();
  double cue = 0.0;
  OperatorSample input;  ///< the operator's input of this cycle
  double env = 0.0;      ///< the scene's coordinate (door angle [deg], ...)
};

/// A display of the live run, called from the live loop's thread.
class LiveView {
 public:
  virtual ~LiveView() = default;
  /// One displayed frame (at most LiveOptions::view_hz per wall second, on a Cartesian cycle).
  virtual void frame(const LiveFrame& f) = 0;
  /// True when the viewer asks to end the run (its window closed): the run is aborted.
  [[nodiscard]] virtual bool closeRequested() const { return false; }
};

struct LiveOptions {
  InputOptions input;
  /// true (gcmsc-sim --paced): no device, the task's own [operator] script, paced and shown
  /// (status line, view) as a live run; nothing recorded.
  bool scripted = false;
  double speed = 1.0;        ///< wall-clock pace: simulated seconds per wall second (> 0)
  double trans_mm_s = 50.0;  ///< grip speed at full deflection [mm/s]
  double rot_deg_s = 10.0;   ///< grip rotation rate at full deflection [deg/s]
  double cue_force_n = 0.0;  ///< contact force of a full rumble [N] (0: forceThreshold, or 50 N)
  std::string record;        ///< --record-operator FILE ("" : none)
  bool status_line = true;   ///< the text status line on stderr (a few times a second)
  LiveView* view = nullptr;  ///< optional view
  double view_hz = 30.0;     ///< its frame rate [1/s of wall time]
};

/// The hand-controller joint increment that moves the grip by d (translation [m], rotation
/// vector [rad]) in GRIP axes (grip_axes) or HC-BASE axes, from joints h [rad], through core's
/// model: dh = J(h)^-1 d. False (dh zero) when the linkage is near a singularity or a joint
/// would leave its range: the grip stops at the edge of its workspace.
bool gripJointStep(const ArmModel<6>& hc, const JointVec<6>& h, const Vec6& d, bool grip_axes,
                   JointVec<6>& dh);

/// The operator script as a task file's [operator] section, its segments' deltas given in deg
/// as recorded (delta_deg[i] of segment i; every value printed to round-trip exactly).
std::string operatorSection(const taskfile::OperatorScript& s,
                            const std::vector<double>& delta_deg);
/// The task file text with its [operator] section (if any) replaced by `section`.
std::string withOperatorSection(const std::string& task_text, const std::string& section);

/// Runs the live session; prints result.json on stdout like a scripted run. Exit status as
/// gcmsc-sim's (0 ran, 2 bad input options, 3 diverged, 4 could not start).
int runLive(const std::string& task_path, const std::vector<std::string>& overrides,
            const sim::SimTask& task, sim::RunOptions opt, const LiveOptions& lo);

}  // namespace gcmsc::live
