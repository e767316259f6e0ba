// A full Cartesian step (all six sources, all monitors, FK, Jacobians, IK) allocates nothing:
// Eigen's runtime check is off (EIGEN_RUNTIME_NO_MALLOC) and malloc/calloc/realloc/operator new
// are counted. Random parameter sets never give NaN.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>

#include "executive/scenario.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "gcmsc_test_util.hpp"

// glibc lets a program replace malloc and friends (glibc manual, "Replacing malloc"); these
// forward to the real allocator and count.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}
namespace {
volatile long g_allocs = 0;
}
extern "C" void* malloc(std::size_t n) {
  g_allocs = g_allocs + 1;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  g_allocs = g_allocs + 1;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocs = g_allocs + 1;
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) {
  __libc_free(p);
}

namespace gcmsc {
namespace {

using test::inputsAt;
using test::nominalQ;

// The worst-path scenario of the firmware self-test (every source and monitor on, 1 ms period):
// one parameter set, shared, so the host no-alloc proof and the target run cover the same path.
GcmscParams allSources() {
  return board::scenario::params();
}

/// Runs up to n steps of a started g with Eigen's malloc check on; returns the steps that ran and
/// the allocations counted meanwhile.
int stepsWithoutHeap(Gcmsc& g, int n, long& allocs) {
  GcmscInputs in = inputsAt(nominalQ());
  in.hand = handControllerHome();
  GcmscOutputs out;
  const long before = g_allocs;
  Eigen::internal::set_is_malloc_allowed(false);
  int ran = 0;
  for (int k = 0; k < n; ++k) {
    in.wrench(2) = 3.0 + 0.01 * k;
    in.hand(1) += 1e-4;
    if (g.step(in, out) != GcmscResult::kRunning) break;
    in.q = out.q_cmd;
    ++ran;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  allocs = g_allocs - before;
  return ran;
}

// The worst path plus the virtual force field (not in the shared scenario: see
// core/gcmsc/README.md) with every shape, field and monitor on.
TEST(NoAlloc, StepWithTheForceFieldAllocatesNothing) {
  GcmscParams p = allSources();
  const Vec3 tn = forwardKinematics(puma560::model(), nominalQ()).translation();
  p.fusion.field = true;
  p.field.count = 3;
  p.field.obstacles[0].center = tn + Vec3(0.03, 0.0, 0.0);
  p.field.obstacles[0].radius = 0.01;
  p.field.obstacles[1].shape = ObstacleShape::kBox;
  p.field.obstacles[1].center = tn + Vec3(0.0, 0.05, 0.0);
  p.field.obstacles[1].halfSize = Vec3(0.01, 0.01, 0.01);
  p.field.obstacles[2].shape = ObstacleShape::kPlane;
  p.field.obstacles[2].frame = ObstacleFrame::kNom;
  p.field.obstacles[2].center = Vec3(0.0, 0.0, 0.04);
  p.field.obstacles[2].normal = -Vec3::UnitZ();
  p.field.fieldGain = 1e-6;
  p.field.maxFieldVel = 0.02;
  p.field.fieldMonitor = true;
  p.field.safetyDistance = 0.001;
  ASSERT_TRUE(validate(p).ok());
  static Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  long allocs = -1;
  EXPECT_EQ(stepsWithoutHeap(g, 100, allocs), 100);
  EXPECT_EQ(allocs, 0);
  EXPECT_LT(g.status().obstacle_distance, 0.05);  // the field was near an obstacle
  EXPECT_GT(g.status().field_vel.norm(), 0.0);
}

TEST(NoAlloc, FullStepWithEverySourceAllocatesNothing) {
  const GcmscParams p = allSources();
  ASSERT_TRUE(validate(p).ok());
  static Gcmsc g{puma560::model()};
  ASSERT_TRUE(g.start(p, nominalQ()).ok());
  long allocs = -1;
  EXPECT_EQ(stepsWithoutHeap(g, 200, allocs), 200);  // nominal and ending segments
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(g.status().segment, GcmscSegment::kEnding);
  // The counter works (the test can fail).
  const long before = g_allocs;
  void* m = std::malloc(16);
  EXPECT_EQ(g_allocs - before, 1);
  std::free(m);
}

TEST(NoAlloc, RandomParameterSetsNeverYieldNaN) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int started = 0;
  for (int trial = 0; trial < 60; ++trial) {
    GcmscParams p = allSources();
    p.system.cartesianPeriod = 0.001 * (1 + static_cast<int>(u(rng) * 20));
    p.fusion = FusionParams{u(rng) < 0.5, u(rng) < 0.7, u(rng) < 0.5,
                            u(rng) < 0.5, u(rng) < 0.5, u(rng) < 0.7};
    for (int i = 0; i < 6; ++i) {
      p.force.selVectFc[static_cast<std::size_t>(i)] = u(rng) < 0.6;
      p.springs.selVectSp[static_cast<std::size_t>(i)] = u(rng) < 0.5;
      p.teleop.selVectTp[static_cast<std::size_t>(i)] = u(rng) < 0.5;
      p.force.forceGains(i) = (i < 3 ? 1e-4 : 1e-3) * (0.01 + u(rng));
      p.force.forceSetpoints(i) = (u(rng) - 0.5) * (i < 3 ? 60 : 6);
      p.force.deadZone(i) = u(rng);
      p.dither.ditherMag(i) = (i < 3 ? 0.003 : 0.03) * u(rng);
      p.dither.ditherPeriod(i) = 0.05 + u(rng);
    }
    p.force.selVectFc[2] = true;
    p.teleop.selVectTp[0] = true;
    p.springs.springGains = Vec4(u(rng) * 0.5, u(rng) * 0.5, u(rng) * 0.5, u(rng) * 0.5);
    p.dither.ditherWave = static_cast<DitherWave>(trial % 3);
    p.teleop.teleMode = static_cast<TeleMode>((trial / 3) % 3);
    p.trajectory.timeVelVal = 0.02 + 0.2 * u(rng);
    p.trajectory.accTime = 0.0;
    p.monitor.select = static_cast<std::uint8_t>(u(rng) * 255);
    p.monitor.endTime = 0.3;
    ASSERT_TRUE(validate(p).ok()) << toString(validate(p).field);
    Gcmsc g{puma560::model()};
    if (!g.start(p, nominalQ()).ok()) continue;
    ++started;
    GcmscInputs in = inputsAt(nominalQ());
    in.hand = handControllerHome();
    GcmscOutputs out;
    for (int k = 0; k < 150; ++k) {
      for (int i = 0; i < 6; ++i) in.wrench(i) = (u(rng) - 0.5) * (i < 3 ? 40 : 4);
      for (int i = 0; i < 6; ++i) in.hand(i) += (u(rng) - 0.5) * 0.004;
      const GcmscResult r = g.step(in, out);
      ASSERT_TRUE(out.q_cmd.allFinite());
      ASSERT_TRUE(out.trTn.matrix().allFinite());
      ASSERT_TRUE(out.trDel.matrix().allFinite());
      ASSERT_TRUE(out.hand_torque.allFinite());
      ASSERT_TRUE(std::isfinite(g.status().nearest_ratio));
      if (r != GcmscResult::kRunning) break;
      in.q = out.q_cmd;
    }
  }
  EXPECT_GT(started, 50);
}

}  // namespace
}  // namespace gcmsc
