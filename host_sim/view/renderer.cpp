#include "host_sim/view/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "host_sim/plant/mujoco_sim.hpp"

namespace gcmsc::view {

namespace {

constexpr double kFloorZ = -0.67;  // the PUMA 560's shoulder stands about 0.67 m above its floor
const float kAxisRgba[3][4] = {
    {0.9f, 0.15f, 0.15f, 1}, {0.15f, 0.8f, 0.15f, 1}, {0.2f, 0.35f, 1, 1}};
const float kForceRgba[4] = {0.9f, 0.1f, 0.9f, 1};
const float kTorqueRgba[4] = {0.1f, 0.9f, 0.9f, 1};
constexpr double kAxisLength[kFrameCount] = {0.22, 0.18, 0.14, 0.11};  // TN, NOM, FORCE, TELEOP
constexpr double kForceScale = 0.01;                                   // arrow length per N [m/N]
constexpr double kTorqueScale = 0.05;                                  // per N m [m/(N m)]

bool isArmLink(const mjModel* m, int body) {
  const char* n = mj_id2name(m, mjOBJ_BODY, body);
  return n && std::strncmp(n, "link", 4) == 0 && n[4] >= '1' && n[4] <= '9' && n[5] == '\0';
}

/// A body on the tool side of the F/T sensor (the sensor, the gripper, its fingers and payload).
bool isTool(const mjModel* m, int body) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    const char* n = mj_id2name(m, mjOBJ_BODY, b);
    if (n && std::strcmp(n, "ft_sensor") == 0) return true;
  }
  return false;
}

/// Appends one arrow from a to b (nothing if the scene is full or the arrow is too short).
void arrow(mjvScene& scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width,
           const float rgba[4], const char* label) {
  if (scn.ngeom >= scn.maxgeom || (b - a).norm() < 1e-4) return;
  mjvGeom* g = scn.geoms + scn.ngeom++;
  mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
  mjv_makeConnector(g, mjGEOM_ARROW, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  g->category = mjCAT_DECOR;
  if (label) std::snprintf(g->label, sizeof g->label, "%s", label);
}

}  // namespace

const char* frameName(FrameId f) {
  switch (f) {
    case FrameId::kTn:
      return "TN";
    case FrameId::kNom:
      return "NOM";
    case FrameId::kForce:
      return "FORCE";
    case FrameId::kTeleop:
      return "TELEOP";
  }
  return "?";
}

std::string viewMjcf(const std::string& plant_mjcf) {
  std::string x = plant_mjcf;
  const std::string head = "<mujoco model=\"gcmsc_arm\">\n";
  const std::string add =
      "  <visual><headlight ambient=\"0.4 0.4 0.4\" diffuse=\"0.6 0.6 0.6\"/>"
      "<map znear=\"0.01\"/></visual>\n"
      "  <asset><texture name=\"view_sky\" type=\"skybox\" builtin=\"gradient\" "
      "rgb1=\"0.55 0.65 0.8\" rgb2=\"0.12 0.14 0.2\" width=\"64\" height=\"64\"/>"
      "<texture name=\"view_floor\" type=\"2d\" builtin=\"checker\" rgb1=\"0.42 0.44 0.47\" "
      "rgb2=\"0.33 0.35 0.38\" width=\"64\" height=\"64\"/>"
      "<material name=\"view_floor\" texture=\"view_floor\" texrepeat=\"12 12\"/></asset>\n";
  const auto h = x.find(head);
  if (h != std::string::npos) x.insert(h + head.size(), add);
  const std::string wb = "<worldbody>\n";
  const auto w = x.find(wb);
  if (w != std::string::npos) {
    char floor[256];
    std::snprintf(floor, sizeof floor,
                  "    <geom name=\"view_floor\" type=\"plane\" size=\"3 3 0.05\" pos=\"0 0 %g\" "
                  "material=\"view_floor\" rgba=\"1 1 1 1\"/>\n",
                  kFloorZ);
    x.insert(w + wb.size(), floor);
  }
  return x;
}

std::unique_ptr<Renderer> Renderer::create(const std::string& mjcf, int offscreen_w,
                                           int offscreen_h, std::string* error) {
  mjModel* m = sim::loadMjcf(viewMjcf(mjcf), error);
  if (!m) return nullptr;
  for (int g = 0; g < m->ngeom; ++g) {
    if (isArmLink(m, m->geom_bodyid[g])) std::copy(kArmRgba, kArmRgba + 4, m->geom_rgba + 4 * g);
    // The frames' axes and the contact wrench start inside the tool: see through it.
    if (isTool(m, m->geom_bodyid[g]))
      m->geom_rgba[4 * g + 3] = std::min(m->geom_rgba[4 * g + 3], 0.35f);
  }
  if (offscreen_w > 0) m->vis.global.offwidth = offscreen_w;
  if (offscreen_h > 0) m->vis.global.offheight = offscreen_h;
  std::unique_ptr<Renderer> r(new Renderer());
  r->m_ = m;
  r->d_ = mj_makeData(m);
  mjv_defaultCamera(&r->cam_);
  mjv_defaultOption(&r->opt_);
  mjv_defaultScene(&r->scn_);
  mjr_defaultContext(&r->con_);
  mjv_makeScene(m, &r->scn_, 2000);
  r->scn_.flags[mjRND_SHADOW] = 0;  // llvmpipe: shadows double a frame's cost
  r->scn_.flags[mjRND_REFLECTION] = 0;
  mjr_makeContext(m, &r->con_, mjFONTSCALE_100);
  if (!r->con_.offFBO && offscreen_w > 0) {
    if (error) *error = "MuJoCo could not make its offscreen buffer (no usable OpenGL context)";
    return nullptr;
  }
  return r;
}

Renderer::~Renderer() {
  if (!m_) return;
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void Renderer::frameOn(const SceneState& s) {
  Eigen::Vector3d tool(0.5, 0.0, 0.0);
  if (s.ov.frames_valid) {
    tool = s.ov.frame[static_cast<int>(FrameId::kTn)].translation();
  } else {
    const int site = mj_name2id(m_, mjOBJ_SITE, "TN");
    if (site >= 0) tool = Eigen::Vector3d(d_->site_xpos + 3 * site);
  }
  // The work sits at the tool; the shoulder (the origin) is kept in the picture with it.
  const Eigen::Vector3d look = 0.8 * tool;
  cam_.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = look[i];
  cam_.distance = std::max(1.1, 1.7 * tool.norm());
  cam_.azimuth = std::atan2(tool.y(), tool.x()) * 180.0 / M_PI + 50.0;
  cam_.elevation = -22.0;
  framed_ = true;
}

void Renderer::addOverlays(const Overlays& ov) {
  if (!ov.frames_valid) return;
  for (int f = 0; f < kFrameCount; ++f) {
    const Eigen::Isometry3d& T = ov.frame[f];
    const Eigen::Vector3d o = T.translation();
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d tip = o + kAxisLength[f] * T.linear().col(a);
      arrow(scn_, o, tip, 0.008, kAxisRgba[a],
            a == 0 ? frameName(static_cast<FrameId>(f)) : nullptr);
    }
  }
  const Eigen::Vector3d at = ov.frame[static_cast<int>(FrameId::kForce)].translation();
  if (ov.force_world.norm() > 0.2)
    arrow(scn_, at, at + kForceScale * ov.force_world, 0.012, kForceRgba, nullptr);
  if (ov.torque_world.norm() > 0.02)
    arrow(scn_, at, at + kTorqueScale * ov.torque_world, 0.006, kTorqueRgba, nullptr);
}

void Renderer::draw(const SceneState& s, int w, int h) {
  const int n = std::min(m_->nq, static_cast<int>(s.qpos.size()));
  std::copy(s.qpos.begin(), s.qpos.begin() + n, d_->qpos);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_camlight(m_, d_);
  if (!framed_) frameOn(s);
  mjv_updateScene(m_, d_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  addOverlays(s.ov);
  const mjrRect vp = {0, 0, w, h};
  mjr_render(vp, &scn_, &con_);
  const Overlays& o = s.ov;
  char left[512], right[512];
  std::snprintf(left, sizeof left, "task\nt\nsegment\ntrDel\nnearest\nenv\nresult\nforce / torque");
  std::snprintf(right, sizeof right,
                "%s\n%.2f s\n%s\n%.1f mm  %.2f deg\n%s %.2f\n%.2f %s\n%s\n%.1f N  %.2f N m",
                o.task.c_str(), o.t, o.segment.c_str(), o.trdel_mm, o.trdel_deg, o.monitor.c_str(),
                o.ratio, o.env, o.env_unit.c_str(), o.result.c_str(), o.force_world.norm(),
                o.torque_world.norm());
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, left, right, &con_);
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, vp,
              "axes: TN NOM FORCE TELEOP (x red, y green, z blue)", "force magenta, torque cyan",
              &con_);
}

void Renderer::readRgb(int w, int h, unsigned char* rgb) {
  const mjrRect vp = {0, 0, w, h};
  std::vector<unsigned char> up(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  mjr_readPixels(up.data(), nullptr, vp, &con_);
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y)
    std::memcpy(rgb + static_cast<std::size_t>(y) * row,
                up.data() + static_cast<std::size_t>(h - 1 - y) * row, row);
}

void Renderer::useOffscreen(bool offscreen) {
  mjr_setBuffer(offscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &con_);
}

}  // namespace gcmsc::view
