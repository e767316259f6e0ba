// The offscreen back end: a headless OpenGL context through EGL's surfaceless platform (Mesa's
// llvmpipe: no display, no GPU) and MuJoCo's offscreen buffer. What `make sim`'s videos and the
// tests' pictures are drawn with.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host_sim/view/scene_state.hpp"

namespace gcmsc::view {

class Renderer;

class Offscreen {
 public:
  /// An EGL context (EGL_PLATFORM=surfaceless, set here when unset) and a w x h picture of the
  /// plant's model mjcf. nullptr with *error when EGL or MuJoCo's buffer cannot be made.
  static std::unique_ptr<Offscreen> open(const std::string& mjcf, int w, int h, std::string* error);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

  /// Draws s and returns its picture as RGB rows, top first (w * h * 3 bytes).
  const std::vector<unsigned char>& render(const SceneState& s);
  /// The GL renderer's name (llvmpipe for Mesa's software rasterizer).
  std::string glRenderer() const;
  int width() const { return w_; }
  int height() const { return h_; }
  int nq() const;

 private:
  Offscreen() = default;
  struct Egl;
  std::unique_ptr<Egl> egl_;
  std::unique_ptr<Renderer> r_;
  std::vector<unsigned char> rgb_;
  int w_ = 0, h_ = 0;
};

}  // namespace gcmsc::view
