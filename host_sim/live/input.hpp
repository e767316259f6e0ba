// The live operator's input (gcmsc-sim --live): an SDL2 joystick or game controller (a 3D mouse
// such as a 3Dconnexion SpaceMouse shows as a 6-axis joystick), an SDL virtual joystick played
// from a script (tests and demonstrations, no hardware), and the terminal's keys. Sampled once
// per Cartesian cycle, at the cycle boundary, into an OperatorSample: six grip deflections
// (-1..1, after the axis map and the deadband) and the deadman, end, stop and abort controls.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/eigen.hpp"

namespace gcmsc::live {

/// One term of an axis map: sign * (device axis `index`, or button `index` as 0/1).
struct MapTerm {
  bool button = false;
  int index = 0;
  double sign = 1.0;
};

/// Grip DOF (x, y, z, rx, ry, rz) <- sum of terms; controls <- a button (-1: none).
struct DeviceMap {
  std::vector<MapTerm> dof[6];
  int deadman = -1;  ///< -1: always engaged
  int end = -1, stop = -1, abort = -1;
};

/// "x=a0,y=-a1,z=a5-a4,rz=b10-b9" (unnamed DOFs: none) into m.dof. False: *error says why.
bool parseAxisMap(const std::string& text, DeviceMap& m, std::string* error);
/// "deadman=b0,end=b1,stop=b2,abort=b3" ("none" for a control: none) into m. False: *error.
bool parseButtonMap(const std::string& text, DeviceMap& m, std::string* error);

/// The defaults per kind of device (host_sim/live/README.md).
DeviceMap defaultGamepadMap();   ///< SDL game controller layout
DeviceMap defaultJoystickMap();  ///< 6-axis joystick (3D mouse): axis i -> DOF i

/// One Cartesian cycle's operator input.
struct OperatorSample {
  Vec6 deflection = Vec6::Zero();  ///< x y z rx ry rz, -1..1 (zero while not engaged)
  bool engaged = false;            ///< the deadman is held (or the device has none)
  bool end = false, stop = false, abort = false;
  bool quit = false;  ///< Ctrl-C (SIGINT/SIGTERM): treated as abort
};

struct InputOptions {
  int device_index = 0;              ///< which SDL joystick (0: the first found)
  std::string virtual_script;        ///< non-empty: an SDL virtual joystick played from this file
  std::string axis_map, button_map;  ///< "" : the device kind's default
  double deadband = 0.1;             ///< fraction of full deflection, 0..0.9
  bool keyboard = true;              ///< read the terminal's keys when stdin is a terminal
};

/// What a virtual script sets at time t_s: axis values (-1..1) and buttons (0/1).
struct VirtualStep {
  double t_s = 0.0;
  std::vector<std::pair<int, double>> axes;
  std::vector<std::pair<int, bool>> buttons;
};
/// The virtual-joystick script: lines "T a<N>=V b<N>=0|1 ..." ('#' comments), T ascending [s].
bool parseVirtualScript(const std::string& text, std::vector<VirtualStep>& out, std::string* error);

class OperatorInput {
 public:
  /// Opens the device (SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER, no window). Null with
  /// *error when nothing can give input (no device, no virtual script, stdin not a terminal).
  static std::unique_ptr<OperatorInput> open(const InputOptions& o, std::string* error);
  virtual ~OperatorInput() = default;
  /// What is read, for the start message ("SDL game controller 'Xbox ...'", "terminal keys").
  [[nodiscard]] virtual std::string description() const = 0;
  /// The input at task time t [s] (the cycle boundary; a virtual script is played by t).
  virtual OperatorSample sample(double t) = 0;
  /// Force-reflection cue, 0..1 (a rumble where the device has one). False: it has none.
  virtual bool rumble(double strength) = 0;
  /// Rumble commands sent and the largest strength asked (reported at the end).
  [[nodiscard]] virtual int rumbleCount() const = 0;
  [[nodiscard]] virtual double rumbleMax() const = 0;
};

}  // namespace gcmsc::live
