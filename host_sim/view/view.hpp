// The live 3D view: a GLFW window with MuJoCo's renderer, the scene of a run and its overlays
// (the TN, NOM, FORCE and TELEOP frames as axes, the contact wrench as arrows, trDel, the
// segment, the nearest monitor's ratio, the result). The caller owns the loop: it samples a
// SceneState between servo ticks (sampleState) and hands it to frame(), which draws it, polls
// the window and returns what the operator pressed. Mouse: left drag turns the camera, right drag
// moves it, the wheel zooms. Keys: space pause/resume, right arrow or '.' one step while paused,
// backspace or R restart, Esc or Q quit (host_sim/view/README.md).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host_sim/view/scene_state.hpp"

namespace gcmsc::view {

class Renderer;

struct ViewOptions {
  int width = 960, height = 720;
  std::string title = "gcmsc-sim";
};

/// What happened in the window since the last frame().
struct ViewInput {
  bool quit = false;      ///< Esc, Q or the window closed
  bool restart = false;   ///< backspace or R
  bool step = false;      ///< right arrow or '.': advance one Cartesian cycle (while paused)
  bool paused = false;    ///< the pause state after this frame (space toggles it)
  std::vector<int> keys;  ///< every key pressed since the last frame (GLFW_KEY_* codes)
};

class View {
 public:
  /// Opens the window (needs a display: $DISPLAY, e.g. Xvfb) and the renderer of the plant's
  /// model text mjcf (ArmPlant::mjcf()). nullptr with *error when there is no display or GL.
  /// Whether a window can be opened here (a display is reachable); false with *error if not.
  static bool available(std::string* error);
  static std::unique_ptr<View> open(const std::string& mjcf, const ViewOptions& o,
                                    std::string* error);
  ~View();
  View(const View&) = delete;
  View& operator=(const View&) = delete;

  /// Draws s, shows it, polls the window's events; returns the input since the last call.
  ViewInput frame(const SceneState& s);
  /// Polls the window without drawing (while paused, between frames).
  ViewInput poll();
  /// Whether a key is held now (GLFW_KEY_* code): e.g. a deadman key.
  bool keyDown(int glfw_key) const;
  bool paused() const;
  void setPaused(bool p);
  /// Points the camera back at the scene's work of s (as at the first frame).
  void reframe(const SceneState& s);
  /// The last frame()'s state drawn again into the back buffer and read (glReadPixels) as RGB
  /// rows, top first: what the window shows.
  std::vector<unsigned char> screenshot(int* w, int* h);

  struct Impl;  ///< the window and renderer (view.cpp; its GLFW callbacks reach it)

 private:
  View() = default;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gcmsc::view
