// The live loop of gcmsc-sim --live (live.hpp): pacing, the device into the operator script,
// the force-reflection cue, the status line, the view, and the recorded script.
#include "host_sim/live/live.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <termios.h>

#include "core/gcmsc/hand_controller.hpp"
#include "core/geometry/geometry.hpp"
#include "host_sim/sim/sim_ports.hpp"
#include "host_sim/taskfile/units.hpp"

namespace gcmsc::live {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

/// The state of one live session, called between the runner's ticks.
class LiveLoop {
 public:
  /// in: the operator's device; nullptr: the task's own [operator] script (--paced).
  LiveLoop(OperatorInput* in, const LiveOptions& lo, const GcmscParams& p, double period)
      : in_(in),
        lo_(lo),
        period_(period),
        grip_axes_(p.teleop.teleMode == TeleMode::kTool),
        reflect_(p.fusion.teleop && p.teleop.forceReflection),
        max_reflect_(p.teleop.maxReflectTorque) {
    cue_force_ = lo.cue_force_n > 0       ? lo.cue_force_n
                 : p.monitor.forceMonitor ? p.monitor.forceThreshold
                                          : 50.0;
    // The status line only on a terminal (tcgetattr fails otherwise).
    termios t;
    status_ = lo.status_line && tcgetattr(2, &t) == 0;
  }

  void operator()(sim::SimRunner& r, bool cycle) {
    pace();
    if (!cycle) return;
    const double t = r.status().time;
    OperatorSample s;
    if (in_) {
      s = in_->sample(t);
      taskfile::OperatorScript& op = r.operatorScript();
      controls(s, t, op);
      if (s.engaged && s.deflection.any()) move(s, t, op);
      cue(r, s);
    } else if (lo_.view && lo_.view->closeRequested()) {
      r.abort(GcmscResult::kAborted);  // a scripted run: nothing is recorded
    }
    ++cycles_;
    show(r, s, t);
  }

  void finish(const sim::RunResult& r) {
    if (status_) std::fprintf(stderr, "\n");
    if (!in_) {
      std::fprintf(stderr, "paced: %u cycles; result %s\n", cycles_, r.result.c_str());
      return;
    }
    std::fprintf(stderr,
                 "live: %u cycles, %zu segments recorded, %d grip moves stopped at the "
                 "workspace edge; rumble: %d commands, max %.2f; result %s\n",
                 cycles_, delta_deg_.size(), edge_stops_, in_->rumbleCount(), in_->rumbleMax(),
                 r.result.c_str());
  }
  [[nodiscard]] const std::vector<double>& deltaDeg() const { return delta_deg_; }
  /// The script the session wrote (a copy of the runner's, which ends with the run).
  [[nodiscard]] const taskfile::OperatorScript& script() const { return script_; }

 private:
  void pace() {
    const auto now = Clock::now();
    if (ticks_ == 0) wall0_ = now;
    ++ticks_;
    const auto due =
        wall0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                     static_cast<double>(ticks_) * sim::kServoPeriod / lo_.speed));
    if (now < due) std::this_thread::sleep_until(due);
  }

  // End, stop and abort take effect at the next Cartesian cycle, as the script's keys do.
  void controls(const OperatorSample& s, double t, taskfile::OperatorScript& op) {
    const bool quit = s.quit || (lo_.view && lo_.view->closeRequested());
    if (s.end && !op.end_time) op.end_time = script_.end_time = t;
    if (s.stop && !op.stop_time) op.stop_time = script_.stop_time = t;
    if ((s.abort || quit) && !op.abort_time) op.abort_time = script_.abort_time = t;
  }

  // The grip's motion this cycle -> hand-controller joint increments (core's model) -> one
  // segment per moving joint, ending at t: the runner's next cycle (at primitive time t) reads
  // them whole, and so does a replay of the recorded script.
  void move(const OperatorSample& s, double t, taskfile::OperatorScript& op) {
    Vec6 d;
    d.head<3>() = s.deflection.head<3>() * (lo_.trans_mm_s * 1e-3 * period_);
    d.tail<3>() = s.deflection.tail<3>() * (lo_.rot_deg_s * kPi / 180.0 * period_);
    const JointVec<6> h = handControllerHome() + op.offsetAt(t);
    JointVec<6> dh;
    if (!gripJointStep(hc_, h, d, grip_axes_, dh)) {
      ++edge_stops_;
      return;
    }
    for (int j = 0; j < 6; ++j) {
      if (dh(j) == 0.0) continue;
      const double deg = dh(j) * (180.0 / kPi);
      const taskfile::OperatorSegment g{t - 0.5 * period_, t, j, taskfile::units::degToRad(deg)};
      op.segments.push_back(g);
      script_.segments.push_back(g);
      delta_deg_.push_back(deg);
    }
  }

  // The force-reflection cue, while the deadman is held: with teleop.forceReflection the torques
  // the hand controller applies (sent over CAN, SimRunner::handTorques) against
  // maxReflectTorque, the largest joint's share; otherwise the contact force against cue_force_.
  void cue(const sim::SimRunner& r, const OperatorSample& s) {
    double c = r.status().contact_force.head<3>().norm() / cue_force_;
    if (reflect_) {
      const JointVec<6> tau = r.handTorques();
      c = 0.0;
      for (int i = 0; i < 6; ++i)
        if (max_reflect_(i) > 0) c = std::max(c, std::abs(tau(i)) / max_reflect_(i));
    }
    cue_ = s.engaged ? std::min(1.0, c) : 0.0;
    const auto now = Clock::now();
    if (std::abs(cue_ - sent_cue_) > 0.02 ||
        (cue_ > 0.0 && now - sent_at_ > std::chrono::milliseconds(150))) {
      (void)in_->rumble(cue_);
      sent_cue_ = cue_;
      sent_at_ = now;
    }
  }

  void show(const sim::SimRunner& r, const OperatorSample& s, double t) {
    const auto now = Clock::now();
    const double wall = std::chrono::duration<double>(now - wall0_).count();
    const GcmscStatus& st = r.status();
    if (lo_.view && wall >= next_view_) {
      LiveFrame f;
      f.runner = &r;
      f.t_task = t;
      f.t_plant = r.time();
      f.wall_s = wall;
      f.reflected = st.contact_force;
      f.hand_torque = r.handTorques();
      f.cue = cue_;
      f.input = s;
      f.env = r.envValue();
      lo_.view->frame(f);
      next_view_ = wall + 1.0 / lo_.view_hz;
    }
    if (!status_ || wall < next_status_) return;
    next_status_ = wall + 0.2;
    const Vec6& w = st.contact_force;
    std::fprintf(stderr,
                 "\r t=%6.2f s %-7s env=%7.2f %s trDel %6.1f mm %5.1f deg  F=(%6.1f %6.1f %6.1f) "
                 "N  M=(%6.0f %6.0f %6.0f) N-mm  cue %.2f %s ",
                 t, toString(st.segment), r.envValue(), r.progress().env_unit.c_str(),
                 st.trDel.translation().norm() * 1000.0,
                 equivalentAxisAngle(st.trDel.linear()).angle * 180.0 / kPi, w(0), w(1), w(2),
                 w(3) * 1000.0, w(4) * 1000.0, w(5) * 1000.0, cue_,
                 s.engaged ? "[held]" : "[free]");
  }

  OperatorInput* in_;
  const LiveOptions& lo_;
  const double period_;
  const bool grip_axes_;
  const bool reflect_;
  const Vec6 max_reflect_;
  const ArmModel<6> hc_ = handControllerModel();
  double cue_force_ = 50.0;
  bool status_ = false;
  Clock::time_point wall0_, sent_at_;
  std::uint64_t ticks_ = 0;
  std::uint32_t cycles_ = 0;
  int edge_stops_ = 0;
  double cue_ = 0.0, sent_cue_ = 0.0, next_view_ = 0.0, next_status_ = 0.0;
  std::vector<double> delta_deg_;  ///< the segments' deltas as recorded [deg]
  taskfile::OperatorScript script_;
};

std::string trimmedStart(const std::string& l) {
  const auto i = l.find_first_not_of(" \t");
  return i == std::string::npos ? "" : l.substr(i);
}

bool readText(const std::string& path, std::string& out) {
  std::ifstream f(path);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

}  // namespace

bool gripJointStep(const ArmModel<6>& hc, const JointVec<6>& h, const Vec6& d, bool grip_axes,
                   JointVec<6>& dh) {
  dh.setZero();
  Transform grip;
  Jacobian<6> j;
  handControllerKinematics(hc, h, grip, j);
  if (std::abs(j.determinant()) < 1e-5) return false;
  Vec6 db = d;
  if (grip_axes) {
    db.head<3>() = grip.linear() * d.head<3>();
    db.tail<3>() = grip.linear() * d.tail<3>();
  }
  JointVec<6> step = j.partialPivLu().solve(db);
  // The solve's rounding noise (a grip roll is joint 6 alone) is no motion: it would record a
  // segment per joint and cycle.
  const double big = step.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i)
    if (std::abs(step(i)) < 1e-9 * big) step(i) = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double q = h(i) + step(i);
    if (!(q >= hc.dh[static_cast<std::size_t>(i)].q_min &&
          q <= hc.dh[static_cast<std::size_t>(i)].q_max))
      return false;
  }
  dh = step;
  return true;
}

std::string operatorSection(const taskfile::OperatorScript& s, const std::vector<double>& deg) {
  std::string out = "[operator]\n";
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "# recorded by gcmsc-sim --live: %zu segments, one per moving hand-controller joint "
      "and Cartesian cycle\nsegments = [\n",
      s.segments.size());
  out += buf;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const auto& g = s.segments[i];
    std::snprintf(buf, sizeof buf,
                  "  { t0_s = %.17g, t1_s = %.17g, joint = %d, delta_deg = %.17g },\n", g.t0, g.t1,
                  g.joint + 1, deg[i]);
    out += buf;
  }
  out += "]\n";
  auto key = [&](const char* k, const std::optional<double>& v) {
    if (!v) return;
    std::snprintf(buf, sizeof buf, "%s = %.17g\n", k, *v);
    out += buf;
  };
  key("stop_s", s.stop_time);
  key("end_s", s.end_time);
  key("abort_s", s.abort_time);
  return out;
}

std::string withOperatorSection(const std::string& task_text, const std::string& section) {
  std::istringstream in(task_text);
  std::string line, out;
  bool in_operator = false;
  while (std::getline(in, line)) {
    const std::string t = trimmedStart(line);
    if (!t.empty() && t[0] == '[') in_operator = t.rfind("[operator]", 0) == 0;
    if (!in_operator) out += line + "\n";
  }
  return out + "\n" + section;
}

namespace {

/// --record-operator FILE: the task file with the session's [operator] script.
bool writeRecord(const std::string& task_path, const std::vector<std::string>& overrides,
                 const LiveLoop& loop, const std::string& file) {
  std::string text;
  if (!readText(task_path, text)) {
    std::fprintf(stderr, "gcmsc-sim: --record-operator: cannot read %s\n", task_path.c_str());
    return false;
  }
  std::string head = "# A live session of gcmsc-sim --live on " + task_path +
                     ", recorded with --record-operator: replay it with gcmsc-sim on this file";
  for (const auto& o : overrides) head += " --set '" + o + "'";
  head += ".\n";
  std::ofstream f(file);
  f << head << withOperatorSection(text, operatorSection(loop.script(), loop.deltaDeg()));
  if (!f) {
    std::fprintf(stderr, "gcmsc-sim: --record-operator: cannot write %s\n", file.c_str());
    return false;
  }
  std::fprintf(stderr, "live: recorded the session as %s\n", file.c_str());
  return true;
}

}  // namespace

int runLive(const std::string& task_path, const std::vector<std::string>& overrides,
            const sim::SimTask& task, sim::RunOptions opt, const LiveOptions& lo) {
  std::string err;
  std::unique_ptr<OperatorInput> input;
  if (!lo.scripted) {
    input = OperatorInput::open(lo.input, &err);
    if (!input) {
      std::fprintf(stderr, "gcmsc-sim: --live: %s\n", err.c_str());
      return 2;
    }
  }
  sim::SimTask st = task;
  if (input) st.scene.operator_script = {};  // the live operator writes it
  const GcmscParams& p = st.task.params;
  const double period =
      opt.cartesian_period_s > 0 ? opt.cartesian_period_s : p.system.cartesianPeriod;
  if (input) {
    std::fprintf(
        stderr, "live: %s, %s mode%s; %.3gx wall clock\n", input->description().c_str(),
        toString(p.teleop.teleMode),
        p.fusion.teleop ? "" : " (the task does not teleoperate: the device moves nothing)",
        lo.speed);
  }
  LiveLoop loop(input.get(), lo, p, period);
  opt.progress = false;
  opt.between_ticks = [&loop](sim::SimRunner& r, bool cycle) { loop(r, cycle); };
  const sim::RunResult rr = sim::runTask(st, opt);
  loop.finish(rr);
  if (input && !lo.record.empty() && !writeRecord(task_path, overrides, loop, lo.record)) return 2;
  std::printf("%s", sim::resultJson(task.task.name, st.scene.env, rr, period).c_str());
  if (rr.result == "sim_diverged") return 3;
  if (!rr.started) {
    std::fprintf(stderr, "gcmsc-sim: %s\n", rr.error.c_str());
    return 4;
  }
  return 0;
}

}  // namespace gcmsc::live
