// MuJoCo's own renderer over a copy of the plant's model: the scene of one SceneState and its
// overlays, drawn into whatever OpenGL context is current (offscreen.cpp: EGL surfaceless;
// window.cpp: GLFW). The copy is compiled from the plant's MJCF text with a floor, a sky and
// the arm's links in one colour (kArmRgba) added for the picture only: it is never stepped.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "host_sim/view/scene_state.hpp"

namespace gcmsc::view {

/// The arm links' colour in every picture (tests look for it).
constexpr float kArmRgba[4] = {0.95f, 0.55f, 0.10f, 1.0f};

class Renderer {
 public:
  /// Needs a current GL context. offscreen_w/h: the offscreen buffer's size (0: MuJoCo's).
  static std::unique_ptr<Renderer> create(const std::string& mjcf, int offscreen_w, int offscreen_h,
                                          std::string* error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Points the camera at the scene's work: the tool (TN) in s, seen from the front-left and
  /// above, far enough back for the arm and the scene's bodies near the tool.
  void frameOn(const SceneState& s);
  /// Draws s (its qpos and overlays) into the viewport w x h of the current framebuffer.
  void draw(const SceneState& s, int w, int h);
  /// Reads the w x h picture just drawn as RGB rows, top row first.
  void readRgb(int w, int h, unsigned char* rgb);
  /// Selects the offscreen (true) or the window's buffer.
  void useOffscreen(bool offscreen);

  const mjModel* model() const { return m_; }
  int nq() const { return m_->nq; }
  mjvCamera& camera() { return cam_; }
  mjvScene& scene() { return scn_; }

 private:
  Renderer() = default;
  void addOverlays(const Overlays& ov);
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  mjvScene scn_{};
  mjvCamera cam_{};
  mjvOption opt_{};
  mjrContext con_{};
  bool framed_ = false;
};

/// The plant's MJCF with the picture's additions (floor, sky, light); the bodies and joints are
/// untouched, so qpos has the plant's layout.
std::string viewMjcf(const std::string& plant_mjcf);

}  // namespace gcmsc::view
