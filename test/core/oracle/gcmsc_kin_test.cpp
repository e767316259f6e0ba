// gcmsc-kin's JSON (fk, jacobian, gravity) against KDL built from the same model, to 1e-9:
// gcmsc-kin agrees with an independent computation of the same model. The binary is found next to
// this test: <host>/test/core_oracle_tests -> <host>/bin/gcmsc-kin (make test builds it first); a
// missing binary is a failure, not a skip.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <string>
#include <vector>

#include "core/arm/puma560.hpp"
#include "test/core/oracle/kdl_chain.hpp"

namespace gcmsc {
namespace {

std::string kinBinary() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) {
    return "gcmsc-kin";
  }
  std::string self(buf, static_cast<std::size_t>(n));
  const std::string dir = self.substr(0, self.rfind('/'));
  return dir + "/../bin/gcmsc-kin";
}

struct KinRun {
  int status = -1;
  std::string out;
};

KinRun runKin(const std::string& args) {
  KinRun r;
  const std::string cmd = "'" + kinBinary() + "' " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  char buf[1024];
  std::size_t got;
  while ((got = fread(buf, 1, sizeof buf, p)) > 0) {
    r.out.append(buf, got);
  }
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// Every number in a JSON text after `"key": `, in order (the output is flat nested arrays).
std::vector<double> numbersAfter(const std::string& json, const std::string& key) {
  std::vector<double> v;
  const std::size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) {
    return v;
  }
  const char* s = json.c_str() + at + key.size() + 3;
  while (*s != '\0') {
    if ((*s >= '0' && *s <= '9') || *s == '-' || *s == '+' || *s == '.') {
      char* end = nullptr;
      v.push_back(std::strtod(s, &end));
      s = end;
    } else {
      ++s;
    }
  }
  return v;
}

std::string args(const JointVec<6>& q) {
  std::string a;
  char b[64];
  for (int i = 0; i < 6; ++i) {
    std::snprintf(b, sizeof b, " %.17g", q(i));
    a += b;
  }
  return a;
}

class GcmscKin : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(access(kinBinary().c_str(), X_OK), 0)
        << "gcmsc-kin not found at " << kinBinary() << " (make test builds it)";
  }
  ArmModel<6> arm_ = puma560::model();
  KDL::Chain chain_ = oracle::kdlChain(arm_);
  std::vector<JointVec<6>> configs() {
    std::mt19937 rng(42);
    std::vector<JointVec<6>> qs;
    qs.push_back(JointVec<6>::Zero());
    qs.push_back((JointVec<6>() << 0, M_PI / 4, -M_PI, 1, M_PI / 4, 0).finished());
    for (int i = 0; i < 6; ++i) {
      qs.push_back(oracle::randomJoints<6>(rng, -M_PI, M_PI));
    }
    return qs;
  }
};

TEST_F(GcmscKin, FkMatchesKdl) {
  KDL::ChainFkSolverPos_recursive fk(chain_);
  for (const auto& q : configs()) {
    const KinRun r = runKin("fk" + args(q));
    ASSERT_EQ(r.status, 0) << r.out;
    const std::vector<double> t = numbersAfter(r.out, "T");
    ASSERT_EQ(t.size(), 16u) << r.out;
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(oracle::toKdl<6>(q), f), 0);
    const Eigen::Matrix4d k = oracle::fromKdl(f);
    for (int i = 0; i < 16; ++i) {
      EXPECT_NEAR(t[static_cast<std::size_t>(i)], k(i / 4, i % 4), 1e-9) << "entry " << i;
    }
  }
}

TEST_F(GcmscKin, JacobianMatchesKdl) {
  KDL::ChainJntToJacSolver js(chain_);
  for (const auto& q : configs()) {
    const KinRun r = runKin("jacobian" + args(q));
    ASSERT_EQ(r.status, 0) << r.out;
    const std::vector<double> j = numbersAfter(r.out, "J");
    ASSERT_EQ(j.size(), 36u) << r.out;
    KDL::Jacobian kj(6);
    ASSERT_GE(js.JntToJac(oracle::toKdl<6>(q), kj), 0);
    for (int i = 0; i < 36; ++i) {
      EXPECT_NEAR(j[static_cast<std::size_t>(i)],
                  kj(static_cast<unsigned>(i / 6), static_cast<unsigned>(i % 6)), 1e-9)
          << "row " << i / 6 << " col " << i % 6;
    }
  }
}

TEST_F(GcmscKin, GravityMatchesKdl) {
  KDL::ChainDynParam dyn(chain_, KDL::Vector(0.0, 0.0, -9.81));
  for (const auto& q : configs()) {
    const KinRun r = runKin("gravity" + args(q));
    ASSERT_EQ(r.status, 0) << r.out;
    const std::vector<double> tau = numbersAfter(r.out, "tau");
    ASSERT_EQ(tau.size(), 6u) << r.out;
    KDL::JntArray kg(6);
    ASSERT_GE(dyn.JntToGravity(oracle::toKdl<6>(q), kg), 0);
    for (unsigned i = 0; i < 6; ++i) {
      EXPECT_NEAR(tau[i], kg(i), 1e-9) << "joint " << i + 1;
    }
  }
}

TEST_F(GcmscKin, GravityRejectsBadArgumentsWithExit2) {
  for (const char* bad : {"gravity", "gravity 0 0 0 0 0", "gravity 0 0 0 0 0 0 0",
                          "gravity 0 0 x 0 0 0", "gravity 0 0 nan 0 0 0", "gravity 0 0 0 inf 0 0",
                          "gravity 0 0 0 0 0 1e999", "gravity 0 0 0 0 0 0.5rad"}) {
    const KinRun r = runKin(bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_TRUE(r.out.empty()) << bad << " printed to stdout: " << r.out;
  }
}

}  // namespace
}  // namespace gcmsc
