#include "host_sim/view/offscreen.hpp"

#include <EGL/egl.h>
#include <GL/gl.h>

#include <cstdlib>

#include "host_sim/view/driver_pin.hpp"
#include "host_sim/view/renderer.hpp"

namespace gcmsc::view {

struct Offscreen::Egl {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  EGLContext ctx = EGL_NO_CONTEXT;
  ~Egl() {
    if (dpy == EGL_NO_DISPLAY) return;
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx != EGL_NO_CONTEXT) eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
  }
};

std::unique_ptr<Offscreen> Offscreen::open(const std::string& mjcf, int w, int h,
                                           std::string* error) {
  // Without a DRM device eglInitialize fails unless Mesa uses its surfaceless platform.
  setenv("EGL_PLATFORM", "surfaceless", 0);
  std::unique_ptr<Offscreen> o(new Offscreen());
  o->egl_ = std::make_unique<Egl>();
  Egl& e = *o->egl_;
  auto fail = [&](const char* what) {
    if (error)
      *error = std::string("EGL: ") + what + " failed (EGL error 0x" +
               std::to_string(eglGetError()) + "; needs libegl-mesa0, libgl1-mesa-dri)";
    return nullptr;
  };
  e.dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (e.dpy == EGL_NO_DISPLAY) return fail("eglGetDisplay");
  if (!eglInitialize(e.dpy, nullptr, nullptr)) {
    e.dpy = EGL_NO_DISPLAY;
    return fail("eglInitialize");
  }
  const EGLint attrs[] = {EGL_RED_SIZE,
                          8,
                          EGL_GREEN_SIZE,
                          8,
                          EGL_BLUE_SIZE,
                          8,
                          EGL_ALPHA_SIZE,
                          8,
                          EGL_DEPTH_SIZE,
                          24,
                          EGL_STENCIL_SIZE,
                          8,
                          EGL_SURFACE_TYPE,
                          EGL_PBUFFER_BIT,
                          EGL_RENDERABLE_TYPE,
                          EGL_OPENGL_BIT,
                          EGL_NONE};
  EGLConfig cfg;
  EGLint n = 0;
  if (!eglChooseConfig(e.dpy, attrs, &cfg, 1, &n) || n < 1) return fail("eglChooseConfig");
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI");
  e.ctx = eglCreateContext(e.dpy, cfg, EGL_NO_CONTEXT, nullptr);
  if (e.ctx == EGL_NO_CONTEXT) return fail("eglCreateContext");
  if (!eglMakeCurrent(e.dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, e.ctx)) return fail("eglMakeCurrent");
  pinGraphicsDrivers();
  o->r_ = Renderer::create(mjcf, w, h, error);
  if (!o->r_) return nullptr;
  o->r_->useOffscreen(true);
  o->w_ = o->r_->model()->vis.global.offwidth;
  o->h_ = o->r_->model()->vis.global.offheight;
  o->rgb_.resize(static_cast<std::size_t>(o->w_) * static_cast<std::size_t>(o->h_) * 3);
  return o;
}

Offscreen::~Offscreen() {
  r_.reset();  // MuJoCo's GL objects go while the context is current
}

const std::vector<unsigned char>& Offscreen::render(const SceneState& s) {
  r_->draw(s, w_, h_);
  r_->readRgb(w_, h_, rgb_.data());
  return rgb_;
}

std::string Offscreen::glRenderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

int Offscreen::nq() const {
  return r_->nq();
}

}  // namespace gcmsc::view
