// gcmsc-replay end to end: the binary is run on hand-made inputs whose output can be derived by
// hand, and on malformed ones.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"

namespace {

struct ProcResult {
  int rc = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Replay : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/gcmsc_replay_test_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { (void)std::system(("rm -rf '" + dir_ + "'").c_str()); }

  std::string write(const std::string& name, const std::string& text) {
    std::string p = dir_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  ProcResult run(const std::string& args) {
    ProcResult r;
    std::string cmd = std::string("'") + GCMSC_REPLAY_BIN + "' " + args + " >'" + dir_ +
                      "/out' 2>'" + dir_ + "/err'";
    int st = std::system(cmd.c_str());
    r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(dir_ + "/out");
    r.err = slurp(dir_ + "/err");
    return r;
  }
  std::string dir_;
};

/// A free-space force-control task: every frame at TN, force control in Z only.
std::string forceTask(double setpoint_n, double gain_mm_per_n, double max_vel_mm_s,
                      const std::string& monitor_extra = "") {
  std::ostringstream s;
  s << "[task]\nname = \"replay_force\"\nenv = \"free\"\n"
    << "[fusion]\ntrajectory = false\nforce = true\ndither = false\nteleop = false\n"
    << "jointSensor = false\nsprings = false\n"
    << "[trajectory]\ntrNom = { translation_mm = [0, 0, 0] }\ntimeVelSel = \"time\"\n"
    << "timeVelVal = 5.0\n"
    << "[sensor.force]\ntrForce = { translation_mm = [0, 0, 0] }\n"
    << "selVectFc = [0, 0, 1, 0, 0, 0]\n"
    << "forceSetpoints = [0, 0, " << setpoint_n << ", 0, 0, 0]\n"
    << "forceGains = [0.02, 0.02, " << gain_mm_per_n << ", 0.00001, 0.00001, 0.00001]\n"
    << "maxForceVel = [30, 30, " << max_vel_mm_s << ", 5, 5, 5]\n"
    << "[monitor]\nselect = []\nendTime = 1.0\n"
    << monitor_extra;
  return s.str();
}

// A comfortable PUMA posture, away from limits and singularities [rad].
const double kQ[6] = {0.1, -0.6, 0.4, 0.2, 0.7, 0.1};

std::string header() {
  return "t,q1,q2,q3,q4,q5,q6,fx,fy,fz,tx,ty,tz,h1,h2,h3,h4,h5,h6\n";
}

/// n rows at 10 ms, joints at kQ, constant wrench fz in SENSOR.
std::string rows(int n, double fz) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < n; ++i) {
    s << 0.01 * i;
    for (double q : kQ) s << "," << q;
    s << ",0,0," << fz << ",0,0,0,0,0,0,0,0,0\n";
  }
  return s.str();
}

struct Csv {
  std::vector<std::string> cols;
  std::vector<std::vector<std::string>> rows;
  double num(size_t r, const std::string& c) const {
    for (size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == c) return std::stod(rows.at(r).at(i));
    }
    ADD_FAILURE() << "no column " << c;
    return NAN;
  }
  std::string str(size_t r, const std::string& c) const {
    for (size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == c) return rows.at(r).at(i);
    }
    ADD_FAILURE() << "no column " << c;
    return "";
  }
};

Csv parse(const std::string& text) {
  Csv c;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    if (first) {
      c.cols = f;
      first = false;
    } else {
      c.rows.push_back(f);
    }
  }
  return c;
}

TEST_F(Replay, OutputColumnsAreTheIssuesColumns) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string in = write("in.csv", header() + rows(3, 0.0));
  ProcResult r = run("'" + task + "' '" + in + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "t,segment,result,px,py,pz,rx,ry,rz,dpx,dpy,dpz,drx,dry,drz,wfx,wfy,wfz,wtx,wty,wtz,"
            "qd1,qd2,qd3,qd4,qd5,qd6");
  Csv c = parse(r.out);
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_EQ(c.str(0, "result"), "running");
  EXPECT_EQ(c.str(0, "segment"), "nominal");
  EXPECT_DOUBLE_EQ(c.num(2, "t"), 0.02);
  // No contact force: nothing moves; the setpoints are the measured joints, the pose their FK.
  const auto arm = gcmsc::puma560::model();
  gcmsc::JointVec<6> q;
  for (int i = 0; i < 6; ++i) q(i) = kQ[i];
  const gcmsc::Transform t = gcmsc::forwardKinematics(arm, q);
  for (size_t row = 0; row < 3; ++row) {
    EXPECT_NEAR(c.num(row, "px"), t.translation().x(), 1e-9);
    EXPECT_NEAR(c.num(row, "pz"), t.translation().z(), 1e-9);
    EXPECT_NEAR(c.num(row, "dpz"), 0.0, 1e-12);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(c.num(row, "qd" + std::to_string(i + 1)), kQ[i], 1e-9);
    }
  }
}

TEST_F(Replay, ConstantContactForceGrowsTrDelByGainTimesErrorPerSample) {
  // Setpoint 0, a constant -5 N along SENSOR Z (all frames coincide, no load mass): the error
  // is +5 N, so trDel grows along Z by 0.02 mm/N * 5 N = 0.1 mm every 10 ms sample (10 mm/s,
  // under the 30 mm/s limit).
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string in = write("in.csv", header() + rows(20, -5.0));
  ProcResult r = run("'" + task + "' '" + in + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  Csv c = parse(r.out);
  ASSERT_EQ(c.rows.size(), 20u);
  for (size_t k = 0; k < c.rows.size(); ++k) {
    EXPECT_NEAR(c.num(k, "wfz"), -5.0, 1e-12) << k;  // contact wrench as force control sees it
    EXPECT_NEAR(c.num(k, "dpx"), 0.0, 1e-12);
    if (k > 0) {
      EXPECT_NEAR(c.num(k, "dpz") - c.num(k - 1, "dpz"), 1e-4, 1e-9) << "sample " << k;
    }
  }
  EXPECT_NEAR(c.num(19, "dpz"), c.num(0, "dpz") + 19 * 1e-4, 1e-9);
  // The commanded TN origin moves by the same 0.1 mm per sample (trNom = identity, rotation
  // of trDel zero), and its orientation does not change.
  for (size_t k = 1; k < c.rows.size(); ++k) {
    double dx = c.num(k, "px") - c.num(k - 1, "px");
    double dy = c.num(k, "py") - c.num(k - 1, "py");
    double dz = c.num(k, "pz") - c.num(k - 1, "pz");
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 1e-4, 1e-8) << "sample " << k;
    EXPECT_NEAR(c.num(k, "rz"), c.num(0, "rz"), 1e-9);
  }
}

TEST_F(Replay, ForceDrivenVelocityIsCappedAtMaxForceVel) {
  // Error 30 N: 0.6 mm per sample uncapped; maxForceVel 30 mm/s caps it at 0.3 mm per sample.
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string in = write("in.csv", header() + rows(10, -30.0));
  ProcResult r = run("'" + task + "' '" + in + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  Csv c = parse(r.out);
  ASSERT_EQ(c.rows.size(), 10u);
  for (size_t k = 1; k < c.rows.size(); ++k) {
    EXPECT_NEAR(c.num(k, "dpz") - c.num(k - 1, "dpz"), 3e-4, 1e-9) << "sample " << k;
  }
}

TEST_F(Replay, StopsOnPosThresholdAndWritesNothingAfter) {
  // 0.1 mm per sample against a 0.55 mm posThreshold ("If the values grow larger than the
  // thresholds, then the motion stops"): trDel is 0.1 mm after the first sample, 0.6 mm after the
  // sixth, the first above 0.55 mm; that row carries the result code and is the last.
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30, "posThreshold = 0.55\n"));
  std::string in = write("in.csv", header() + rows(40, -5.0));
  ProcResult r = run("'" + task + "' '" + in + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  Csv c = parse(r.out);
  ASSERT_EQ(c.rows.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(std::abs(c.num(k, "dpz")), 1e-4 * static_cast<double>(k + 1), 1e-12) << k;
    EXPECT_EQ(c.str(k, "result"), k < 5 ? "running" : "pos_threshold") << k;
  }
  EXPECT_NE(r.err.find("not replayed"), std::string::npos) << r.err;
}

TEST_F(Replay, MalformedRowNamesItsLineAndWritesNothing) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string body = rows(5, -5.0);
  // Line 4 of the file (header is line 1): a field that is not a number.
  std::vector<std::string> lines;
  std::istringstream s(body);
  for (std::string l; std::getline(s, l);) lines.push_back(l);
  lines[2].replace(lines[2].find(",0,0,-5"), 7, ",0,0,abc");
  std::string text = header();
  for (auto& l : lines) text += l + "\n";
  std::string in = write("in.csv", text);
  ProcResult r = run("'" + task + "' '" + in + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("in.csv:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fz"), std::string::npos) << r.err;
}

TEST_F(Replay, ShortRowIsAnError) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string text = header() + rows(2, 0.0) + "0.02,0.1,0.2\n";
  ProcResult r = run("'" + task + "' '" + write("in.csv", text) + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("in.csv:4: expected 19 fields, got 3"), std::string::npos) << r.err;
}

TEST_F(Replay, MissingColumnIsAnError) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string h = header();
  h.replace(h.find(",tz"), 3, "");
  std::string text = h + "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  ProcResult r = run("'" + task + "' '" + write("in.csv", text) + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("in.csv:1: missing column \"tz\""), std::string::npos) << r.err;
}

TEST_F(Replay, UnknownOrRepeatedColumnIsAnError) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string h = header();
  h.replace(h.find(",tz"), 3, ",tq");
  ProcResult r = run("'" + task + "' '" + write("in.csv", h + rows(1, 0)) + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("unknown column \"tq\""), std::string::npos) << r.err;
  h = header();
  h.replace(h.find(",tz"), 3, ",tx");
  r = run("'" + task + "' '" + write("in2.csv", h + rows(1, 0)) + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("\"tx\" appears twice"), std::string::npos) << r.err;
}

TEST_F(Replay, TimeStepMustBeTheCartesianPeriod) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string text = header() + rows(2, 0.0);
  text += "0.03";  // skips 0.02
  for (double q : kQ) text += "," + std::to_string(q);
  text += ",0,0,0,0,0,0,0,0,0,0,0,0\n";
  ProcResult r = run("'" + task + "' '" + write("in.csv", text) + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("in.csv:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cartesianPeriod"), std::string::npos) << r.err;
}

TEST_F(Replay, ColumnsInAnyOrder) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  // fz first, t last.
  std::string text = "fz,q1,q2,q3,q4,q5,q6,fx,fy,tx,ty,tz,h1,h2,h3,h4,h5,h6,t\n";
  for (int i = 0; i < 3; ++i) {
    text += "-5";
    for (double q : kQ) text += "," + std::to_string(q);
    text += ",0,0,0,0,0,0,0,0,0,0,0," + std::to_string(0.01 * i) + "\n";
  }
  ProcResult r = run("'" + task + "' '" + write("in.csv", text) + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  Csv c = parse(r.out);
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_NEAR(c.num(2, "wfz"), -5.0, 1e-12);
  EXPECT_NEAR(c.num(2, "t"), 0.02, 1e-12);
}

TEST_F(Replay, BadTaskFileAndUsage) {
  std::string bad = forceTask(0.0, 0.02, 30);
  bad.replace(bad.find("selVectFc"), 9, "selVectFx");
  ProcResult r =
      run("'" + write("bad.toml", bad) + "' '" + write("in.csv", header() + rows(1, 0)) + "'");
  EXPECT_EQ(r.rc, 3);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("bad.toml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sensor.force.selVectFx: unknown key"), std::string::npos) << r.err;
  r = run("");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("usage"), std::string::npos);
  r = run("'" + write("t.toml", forceTask(0, 0.02, 30)) + "' '" + dir_ + "/nonexistent.csv'");
  EXPECT_EQ(r.rc, 1);
}

TEST_F(Replay, StartRejectedOutsideJointLimits) {
  std::string task = write("t.toml", forceTask(0.0, 0.02, 30));
  std::string text = header() + "0,0,0,0,0,0,12.0,0,0,0,0,0,0,0,0,0,0,0,0\n";  // q6 = 12 rad
  ProcResult r = run("'" + task + "' '" + write("in.csv", text) + "'");
  EXPECT_EQ(r.rc, 4) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("start() rejected"), std::string::npos) << r.err;
}

}  // namespace

namespace {

TEST_F(Replay, OruLoadAloneReadsZeroContactWrench) {
  // The paper's ORU task file, a recorded F/T reading that is exactly the 4.87 kg load's weight
  // at (-90.3, -4.5, 336.6) mm in TN (SENSOR = TN): after gravity compensation the contact
  // wrench force control sees is zero, and nothing moves.
  const auto arm = gcmsc::puma560::model();
  gcmsc::JointVec<6> q;
  for (int i = 0; i < 6; ++i) q(i) = kQ[i];
  const gcmsc::Transform t = gcmsc::forwardKinematics(arm, q);
  const gcmsc::Vec3 f_tn = t.linear().transpose() * gcmsc::Vec3(0, 0, -4.87 * 9.81);
  const gcmsc::Vec3 m_tn = gcmsc::Vec3(-0.0903, -0.0045, 0.3366).cross(f_tn);
  std::ostringstream s;
  s.precision(17);
  s << header();
  for (int i = 0; i < 5; ++i) {
    s << 0.01 * i;
    for (double qi : kQ) s << "," << qi;
    s << "," << f_tn.x() << "," << f_tn.y() << "," << f_tn.z() << "," << m_tn.x() << "," << m_tn.y()
      << "," << m_tn.z() << ",0,0,0,0,0,0\n";
  }
  ProcResult r = run(std::string("'") + GCMSC_SOURCE_DIR + "/tasks/paper/oru_removal.toml' '" +
                     write("in.csv", s.str()) + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  Csv c = parse(r.out);
  ASSERT_EQ(c.rows.size(), 5u);
  for (size_t k = 0; k < c.rows.size(); ++k) {
    for (const char* w : {"wfx", "wfy", "wfz"}) EXPECT_NEAR(c.num(k, w), 0.0, 1e-6) << w;
    for (const char* w : {"wtx", "wty", "wtz"}) EXPECT_NEAR(c.num(k, w), 0.0, 1e-6) << w;
  }
  // The 15 N setpoint error alone drives trDel: 0.02 mm/N * 15 N = 0.3 mm per sample, exactly
  // the 30 mm/s cap.
  EXPECT_NEAR(c.num(4, "dpz") - c.num(3, "dpz"), 3e-4, 1e-9);
}

}  // namespace
