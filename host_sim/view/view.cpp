#include "host_sim/view/view.hpp"

#include <GLFW/glfw3.h>

#include <cstring>

#include "host_sim/view/driver_pin.hpp"
#include "host_sim/view/renderer.hpp"

namespace gcmsc::view {

struct View::Impl {
  GLFWwindow* win = nullptr;
  std::unique_ptr<Renderer> r;
  ViewInput pending;
  bool paused = false;
  bool left = false, right = false;
  double mx = 0, my = 0;
  int last_w = 0, last_h = 0;
  SceneState last;
  ~Impl() {
    if (win) {
      glfwMakeContextCurrent(win);
      r.reset();
      glfwDestroyWindow(win);
      glfwTerminate();
    }
  }
};

namespace {

View::Impl* implOf(GLFWwindow* w) {
  return static_cast<View::Impl*>(glfwGetWindowUserPointer(w));
}

void onKey(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS) return;
  View::Impl& v = *implOf(w);
  v.pending.keys.push_back(key);
  if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) v.pending.quit = true;
  if (key == GLFW_KEY_SPACE) v.paused = !v.paused;
  if (key == GLFW_KEY_RIGHT || key == GLFW_KEY_PERIOD) v.pending.step = true;
  if (key == GLFW_KEY_BACKSPACE || key == GLFW_KEY_R) v.pending.restart = true;
}

void onButton(GLFWwindow* w, int button, int action, int) {
  View::Impl& v = *implOf(w);
  const bool down = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_LEFT) v.left = down;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) v.right = down;
  glfwGetCursorPos(w, &v.mx, &v.my);
}

void onMove(GLFWwindow* w, double x, double y) {
  View::Impl& v = *implOf(w);
  const double dx = x - v.mx, dy = y - v.my;
  v.mx = x;
  v.my = y;
  if (!v.left && !v.right) return;
  int width = 1, height = 1;
  glfwGetWindowSize(w, &width, &height);
  const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const int action = v.right ? (shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V)
                             : (shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V);
  mjv_moveCamera(v.r->model(), action, dx / height, dy / height, &v.r->scene(), &v.r->camera());
}

void onScroll(GLFWwindow* w, double, double yoff) {
  View::Impl& v = *implOf(w);
  mjv_moveCamera(v.r->model(), mjMOUSE_ZOOM, 0, -0.05 * yoff, &v.r->scene(), &v.r->camera());
}

}  // namespace

bool View::available(std::string* error) {
  if (glfwInit()) return true;  // stays initialised for open()
  if (error) *error = "GLFW: no display (set DISPLAY, e.g. to an Xvfb server)";
  return false;
}

std::unique_ptr<View> View::open(const std::string& mjcf, const ViewOptions& o,
                                 std::string* error) {
  if (!glfwInit()) {
    if (error) *error = "GLFW: no display (set DISPLAY, e.g. to an Xvfb server)";
    return nullptr;
  }
  std::unique_ptr<View> v(new View());
  v->impl_ = std::make_unique<Impl>();
  Impl& m = *v->impl_;
  glfwWindowHint(GLFW_SAMPLES, 0);
  m.win = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
  if (!m.win) {
    glfwTerminate();
    if (error) *error = "GLFW: the window could not be created (no OpenGL on this display)";
    return nullptr;
  }
  glfwMakeContextCurrent(m.win);
  pinGraphicsDrivers();
  glfwSwapInterval(0);  // the caller paces by the wall clock
  m.r = Renderer::create(mjcf, 0, 0, error);
  if (!m.r) return nullptr;
  m.r->useOffscreen(false);
  glfwSetWindowUserPointer(m.win, &m);
  glfwSetKeyCallback(m.win, onKey);
  glfwSetMouseButtonCallback(m.win, onButton);
  glfwSetCursorPosCallback(m.win, onMove);
  glfwSetScrollCallback(m.win, onScroll);
  return v;
}

View::~View() = default;

ViewInput View::poll() {
  Impl& m = *impl_;
  glfwPollEvents();
  ViewInput in = std::move(m.pending);
  m.pending = ViewInput();
  if (glfwWindowShouldClose(m.win)) in.quit = true;
  in.paused = m.paused;
  return in;
}

ViewInput View::frame(const SceneState& s) {
  Impl& m = *impl_;
  glfwMakeContextCurrent(m.win);
  glfwGetFramebufferSize(m.win, &m.last_w, &m.last_h);
  m.r->draw(s, m.last_w, m.last_h);
  m.last = s;
  glfwSwapBuffers(m.win);
  return poll();
}

bool View::keyDown(int glfw_key) const {
  return glfwGetKey(impl_->win, glfw_key) == GLFW_PRESS;
}
bool View::paused() const {
  return impl_->paused;
}
void View::setPaused(bool p) {
  impl_->paused = p;
}
void View::reframe(const SceneState& s) {
  impl_->r->frameOn(s);
}

std::vector<unsigned char> View::screenshot(int* w, int* h) {
  Impl& m = *impl_;
  glfwMakeContextCurrent(m.win);
  m.r->draw(m.last, m.last_w, m.last_h);  // into the back buffer, not shown
  std::vector<unsigned char> rgb(static_cast<std::size_t>(m.last_w) *
                                 static_cast<std::size_t>(m.last_h) * 3);
  m.r->readRgb(m.last_w, m.last_h, rgb.data());
  *w = m.last_w;
  *h = m.last_h;
  return rgb;
}

}  // namespace gcmsc::view
