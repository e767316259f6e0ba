// gcmsc-sim's two uses of the view: --states (states.csv beside log.csv, for the video) and
// --view (the task in real time in a window). Both hook the runner through
// RunOptions::observe, between servo ticks: the executive's frames run in simulated time, so
// drawing never enters a 1 ms frame's accounting.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "host_sim/sim/runner.hpp"
#include "host_sim/view/states_csv.hpp"

namespace gcmsc::view {

/// An observer that writes dir/states.csv and dir/scene.xml at fps rows per simulated second
/// (opened at the first tick, when the plant exists), chained after `next` (may be empty). The
/// writer is shared so the caller can close it (the final row: finishStates).
std::function<bool(const sim::SimRunner&)> statesObserver(
    std::shared_ptr<StatesWriter> w, std::string dir, std::string task, double fps,
    std::function<bool(const sim::SimRunner&)> next = {});

struct ViewRun {
  double speed = 1.0;         ///< simulated seconds per wall second
  double fps = 30.0;          ///< window frames per wall second
  bool close_at_end = false;  ///< close when the primitive ends (else wait for Esc/Q/restart)
  std::string screenshot;     ///< write the window's last picture here (PPM) before closing
  int width = 960, height = 720;
};

/// Runs the task paced to the wall clock in a window (host_sim/view/view.hpp keys: pause,
/// single step, restart, quit). Restart runs it again from setup. *error: no display or GL.
sim::RunResult runViewed(const sim::SimTask& task, const sim::RunOptions& opt,
                         const std::string& name, const ViewRun& v, std::string* error);

/// Writes rgb (w x h, top row first) as a binary PPM (P6).
bool writePpm(const std::string& path, const std::vector<unsigned char>& rgb, int w, int h);

}  // namespace gcmsc::view
