#include "host_sim/sim/report.hpp"

#include <cmath>
#include <cstring>

#include "core/geometry/geometry.hpp"
#include "drivers/devices/fault_names.hpp"
#include "host_sim/sim/fixed_text.hpp"
#include "host_sim/sim/runner.hpp"

namespace gcmsc::sim {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// One log.csv row, formatted into a buffer (fixedText: exactly printf's "%.Nf", at a fraction of
// its cost per value) and written with one fwrite.
class RowText {
 public:
  explicit RowText(std::FILE* f) : f_(f) {}
  ~RowText() { flush(); }
  RowText(const RowText&) = delete;
  RowText& operator=(const RowText&) = delete;

  /// "%.<prec>f" of v, after a comma unless first.
  void num(double v, int prec, bool first = false) {
    // The longest "%.5f" of a double is 316 characters.
    if (end() - p_ < 400) flush();
    if (!first) *p_++ = ',';
    p_ = fixedText(p_, end(), v, prec);
  }
  void text(const char* s) {
    const std::size_t n = std::strlen(s);
    if (static_cast<std::size_t>(end() - p_) < n + 1) flush();
    if (n >= sizeof b_) {
      std::fputs(s, f_);
      return;
    }
    std::memcpy(p_, s, n);
    p_ += n;
  }
  void pose(const Transform& t) {
    const Vec3 p = t.translation() * 1000.0;
    const Vec3 r = rotationVector(t.linear()) * kRadToDeg;
    for (int i = 0; i < 3; ++i) num(p(i), 4);
    for (int i = 0; i < 3; ++i) num(r(i), 5);
  }
  void flush() {
    if (p_ != b_) std::fwrite(b_, 1, static_cast<std::size_t>(p_ - b_), f_);
    p_ = b_;
  }

 private:
  char* end() { return b_ + sizeof b_; }
  std::FILE* f_;
  char b_[2048];
  char* p_ = b_;
};

}  // namespace

std::string canFaultNames(std::uint32_t bits) {
  std::string out;
  for (const auto& n : can::kFaultNames) {
    if ((bits & n.bit) == 0) continue;
    if (!out.empty()) out += '+';
    out += n.name;
  }
  return out;
}

std::string resultJson(const std::string& task_name, const std::string& env, const RunResult& r,
                       double period_s) {
  char b[4096];
  const GcmscStatus& s = r.status;
  unsigned lim[6];
  for (int i = 0; i < 6; ++i) lim[i] = static_cast<unsigned>(r.force_vel_limited_cycles[i]);
  std::snprintf(
      b, sizeof b,
      "{\n  \"task\": \"%s\",\n  \"env\": \"%s\",\n  \"result\": \"%s\",\n"
      "  \"started\": %s,\n  \"error\": \"%s\",\n  \"path\": \"%s\",\n"
      "  \"can_fault\": \"%s\",\n  \"can_fault_bits\": %u,\n  \"can_frames\": %lu,\n"
      "  \"can_cycles\": %u,\n  \"exec_state\": \"%s\",\n  \"stop_cause\": \"%s\",\n"
      "  \"stop_frame\": %llu,\n  \"cartesian_period_ms\": %.0f,\n"
      "  \"t_end_s\": %.3f,\n  \"env_unit\": \"%s\",\n  \"env_start\": %.4f,\n"
      "  \"env_final\": %.4f,\n  \"env_max\": %.4f,\n  \"env_min\": %.4f,\n"
      "  \"max_force_vel_mm_s\": %.4f,\n"
      "  \"force_vel_limited_cycles\": [%u, %u, %u, %u, %u, %u],\n"
      "  \"max_abs_force_z_n\": %.4f,\n"
      "  \"final_force_z_n\": %.4f,\n  \"monitors\": {\n    \"trdel_p_mm\": %.4f,\n"
      "    \"trdel_angle_deg\": %.4f,\n    \"contact_force_n\": %.4f,\n"
      "    \"contact_torque_nmm\": %.4f,\n    \"nearest_monitor\": \"%s\",\n"
      "    \"nearest_ratio\": %.4f,\n    \"conditions_met\": %u,\n    \"window_full\": %s\n  },\n"
      "  \"cycles\": %u,\n  \"sim_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"speed_x_real_time\": "
      "%.1f\n}\n",
      task_name.c_str(), env.c_str(), r.result.c_str(), r.started ? "true" : "false",
      r.error.c_str(), r.path.c_str(), r.can_fault.c_str(), static_cast<unsigned>(r.can_fault_bits),
      r.can_frames, static_cast<unsigned>(r.can_cycles), r.exec_state.c_str(), r.stop_cause.c_str(),
      static_cast<unsigned long long>(r.stop_frame), period_s * 1000.0, r.t_end_s,
      r.env_unit.c_str(), r.env_start, r.env_final, r.env_max, r.env_min, r.max_force_vel_mm_s,
      lim[0], lim[1], lim[2], lim[3], lim[4], lim[5], r.max_abs_force_z_n, r.final_force_z_n,
      r.trdel_p_mm, r.trdel_angle_deg, s.contact_force.head<3>().norm(),
      s.contact_force.tail<3>().norm() * 1000.0, toString(s.nearest_monitor), s.nearest_ratio,
      static_cast<unsigned>(s.conditions_met), s.window_full ? "true" : "false", r.cycles, r.sim_s,
      r.wall_s, r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0);
  std::string json = b;
  if (!r.gripper_result.empty()) {  // a gripper command ran: its result before the closing brace
    char g[160];
    std::snprintf(g, sizeof g,
                  ",\n  \"gripper\": \"%s\",\n  \"gripper_width_mm\": %.3f,\n"
                  "  \"gripper_force_n\": %.3f",
                  r.gripper_result.c_str(), r.gripper_width_mm, r.gripper_force_n);
    json.insert(json.size() - 3, g);
  }
  if (r.field) {  // only for runs with the field, so that other results keep their layout
    char f[256];
    std::snprintf(f, sizeof f,
                  ",\n  \"field\": {\n    \"obstacle_min_mm\": %.4f,\n    \"obstacle_final_mm\": "
                  "%.4f,\n    \"max_field_vel_mm_s\": %.4f\n  }\n}\n",
                  r.obstacle_min_mm, r.obstacle_final_mm, r.max_field_vel_mm_s);
    json.erase(json.size() - 3);  // "\n}\n"
    json += f;
  }
  return json;
}

void writeResult(const std::string& dir, const std::string& json) {
  if (dir.empty()) return;
  std::FILE* f = std::fopen((dir + "/result.json").c_str(), "w");
  if (f) {
    std::fputs(json.c_str(), f);
    std::fclose(f);
  }
}

void CsvLog::open(const std::string& dir) {
  close();
  f_ = std::fopen((dir + "/log.csv").c_str(), "w");
}

void CsvLog::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

void CsvLog::beginPrimitive(const Transform& tr_nom, const Transform& tr_force, bool field) {
  tr_nom_ = tr_nom;
  tr_force_ = tr_force;
  first_ = true;
  if (f_ && !header_) {
    header_ = true;
    field_ = field;
    std::fprintf(f_,
                 "t,segment,cmd_x,cmd_y,cmd_z,cmd_rx,cmd_ry,cmd_rz,meas_x,meas_y,meas_z,meas_rx,"
                 "meas_ry,meas_rz,trdel_x,trdel_y,trdel_z,trdel_rx,trdel_ry,trdel_rz,fx,fy,fz,mx,"
                 "my,mz,q1,q2,q3,q4,q5,q6,env,force_dx,force_dy,force_dz,nom_rot,force_rot%s\n",
                 field_ ? ",obstacle_mm,field_vx,field_vy,field_vz,field_speed" : "");
  }
}

void CsvLog::row(const CycleRow& r) {
  const GcmscOutputs& out = *r.out;
  const Transform force_meas = r.tn_meas * tr_nom_ * tr_force_;
  const Transform nom_cmd = out.trTn * tr_nom_;
  if (first_) {
    first_ = false;
    force0_ = force_meas;
    nom0_ = nom_cmd;
  }
  if (!f_) return;
  RowText line(f_);
  line.num(r.t, 4, true);
  line.text(",");
  line.text(toString(out.segment));
  line.pose(out.trTn);
  line.pose(r.tn_meas);
  line.pose(out.trDel);
  const Vec6& w = out.contact_force;
  for (int i = 0; i < 3; ++i) line.num(w(i), 4);
  for (int i = 3; i < 6; ++i) line.num(w(i) * 1000.0, 3);
  for (int i = 0; i < 6; ++i) line.num(r.q(i) * kRadToDeg, 5);
  const Vec3 dp =
      force0_.linear().transpose() * (force_meas.translation() - force0_.translation()) * 1000.0;
  const Mat3 rn = nom0_.linear().transpose() * nom_cmd.linear();
  const Mat3 rf = nom0_.linear().transpose() * (r.tn_meas * tr_nom_).linear();
  line.num(r.env, 4);
  for (int i = 0; i < 3; ++i) line.num(dp(i), 4);
  line.num(std::atan2(rn(1, 0), rn(0, 0)) * kRadToDeg, 4);
  line.num(std::atan2(rf(1, 0), rf(0, 0)) * kRadToDeg, 4);
  if (field_ && r.status) {
    const Vec3 v = r.status->field_vel * 1000.0;
    line.num(r.status->obstacle_distance * 1000.0, 4);
    for (int i = 0; i < 3; ++i) line.num(v(i), 4);
    line.num(v.norm(), 4);
  }
  line.text("\n");
}

}  // namespace gcmsc::sim
