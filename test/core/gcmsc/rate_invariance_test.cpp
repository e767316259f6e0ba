// The same parameter set gives the same motion at 10 ms and 1 ms.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "gcmsc_test_util.hpp"

namespace gcmsc {
namespace {

using test::inputsAt;
using test::nominalQ;
using test::quietParams;

/// Displacement of the measured TN along its initial z axis [m], sampled every 10 ms for `t`
/// seconds, with a linear spring wall (k [N/m]) touching at x = 0 and contact lost (reading =
/// setpoint... i.e. zero contact) when `release` seconds have passed.
std::vector<double> run(double dt, const GcmscParams& base, double k, double release, double t) {
  GcmscParams p = base;
  p.system.cartesianPeriod = dt;
  Gcmsc g{puma560::model()};
  EXPECT_TRUE(g.start(p, nominalQ()).ok());
  const ArmModel<6> arm = puma560::model();
  const Transform tn0 = forwardKinematics(arm, nominalQ());
  GcmscInputs in = inputsAt(nominalQ());
  GcmscOutputs out;
  std::vector<double> xs;
  const int n = static_cast<int>(std::lround(t / dt));
  const int every = static_cast<int>(std::lround(0.01 / dt));
  for (int c = 1; c <= n; ++c) {
    const Transform tn = forwardKinematics(arm, in.q);
    const double x = (tn0.linear().transpose() * (tn.translation() - tn0.translation())).z();
    const double time = (c - 1) * dt;
    in.wrench.setZero();
    if (time < release) {
      in.wrench(2) = x > 0.0 ? -k * x : 0.0;  // the wall pushes back along -z
    } else {
      in.wrench(2) = p.force.forceSetpoints(2);  // no error any more: springs alone
    }
    EXPECT_EQ(g.step(in, out), GcmscResult::kRunning);
    in.q = out.q_cmd;  // perfect servo
    if (c % every == 0) {
      const Transform tc = forwardKinematics(arm, in.q);
      xs.push_back((tn0.linear().transpose() * (tc.translation() - tn0.translation())).z());
    }
  }
  return xs;
}

GcmscParams forceParams() {
  GcmscParams p = quietParams(10.0);
  p.fusion.force = true;
  p.force.selVectFc = {false, false, true, false, false, false};
  p.force.forceSetpoints(2) = -10.0;                         // push 10 N into the wall
  p.force.forceGains << 2e-5, 2e-5, 2e-5, 1e-4, 1e-4, 1e-4;  // ORU gains, 0.02 mm/N
  p.force.maxForceVel << 0.03, 0.03, 0.03, 0.1, 0.1, 0.1;
  return p;
}

TEST(RateInvariance, ForceStepResponseAgainstALinearSpringWithin1Percent) {
  const GcmscParams p = forceParams();
  const double k = 1000.0;  // 1 N/mm: gain * k = 0.02 per paper-sample
  const auto a = run(0.01, p, k, 1e9, 3.0);
  const auto b = run(0.001, p, k, 1e9, 3.0);
  ASSERT_EQ(a.size(), b.size());
  const double final_x = 10.0 / k;                 // 10 mm
  EXPECT_NEAR(a.back(), final_x, 0.01 * final_x);  // settled
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  std::printf("force step 10 ms vs 1 ms: worst difference %.4f %% of the 10 mm step\n",
              100.0 * worst / final_x);
  EXPECT_LE(worst, 0.01 * final_x) << "worst difference " << worst;
  EXPECT_GT(worst, 0.0);  // the two runs are genuinely different discretisations
}

TEST(RateInvariance, SpringDecayWithin1Percent) {
  GcmscParams p = forceParams();
  p.fusion.springs = true;
  p.springs.selVectSp = {true, true, true, false, false, false};
  p.springs.springGains = Vec4(0.007, 0.007, 0.007, 0.015);  // the paper's door task
  p.springs.maxSpringVel = Vec4(0.1, 0.1, 0.1, 1.0);
  // Free space: 0.2 s of pushing (constant error, 0.2 mm per 10 ms), then the springs alone.
  const auto a = run(0.01, p, 0.0, 0.2, 2.0);
  const auto b = run(0.001, p, 0.0, 0.2, 2.0);
  ASSERT_EQ(a.size(), b.size());
  double peak = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    peak = std::max(peak, std::abs(a[i]));
    worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  EXPECT_GT(peak, 3e-3);
  std::printf("spring decay 10 ms vs 1 ms: worst difference %.4f %% of the %.2f mm peak\n",
              100.0 * worst / peak, 1e3 * peak);
  EXPECT_LE(worst, 0.01 * peak) << "worst difference " << worst;
  // At the paper's period the decay after release is exactly (1 - 0.007) per sample.
  EXPECT_NEAR(a[120] / a[119], 1.0 - 0.007, 1e-6);
}

}  // namespace
}  // namespace gcmsc
