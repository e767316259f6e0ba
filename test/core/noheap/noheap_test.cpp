// No heap at run time: this binary replaces the C allocator (malloc, calloc,
// realloc, free, memalign, aligned_alloc, posix_memalign) and every global operator new /
// delete with counting versions that forward to glibc's __libc_* entry points, switches Eigen's
// runtime malloc check off (set_is_malloc_allowed(false); tests are built with
// -DEIGEN_RUNTIME_NO_MALLOC) and runs the core arm functions at many configurations. The
// counter must read zero. Planted allocations show that the counter and Eigen's check do see a
// heap use, so the zero is not vacuous.
//
// Replacing malloc in the main program is glibc's documented way to interpose the allocator
// ("Replacing malloc", glibc manual 3.2.5): every allocation in the process, including those
// made inside shared libraries, goes through these definitions.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "core/arm/dynamics.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
// IK and the singularity measures are other modules of core/arm; they are covered as soon as
// their headers exist (the checksum below then includes them).
#if __has_include("core/arm/puma560_ik.hpp")
#include "core/arm/puma560_ik.hpp"
#define GCMSC_NOHEAP_HAVE_IK 1
#endif
#include "core/arm/arm_interface.hpp"
#include "core/arm/iiwa14.hpp"
#include "core/gcmsc/gcmsc.hpp"
#if __has_include("core/arm/puma560_singularity.hpp")
#include "core/arm/puma560_singularity.hpp"
#define GCMSC_NOHEAP_HAVE_SINGULARITY 1
#endif

// ---- the counting allocator -------------------------------------------------------------------
namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocs{0};
std::atomic<long> g_frees{0};
inline void countAlloc() {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_allocs.fetch_add(1, std::memory_order_relaxed);
  }
}
inline void countFree(void* p) {
  if (p != nullptr && g_armed.load(std::memory_order_relaxed)) {
    g_frees.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) {
  countAlloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  countAlloc();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  countAlloc();
  return __libc_realloc(p, n);
}
void free(void* p) {
  countFree(p);
  __libc_free(p);
}
void* memalign(std::size_t a, std::size_t n) {
  countAlloc();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  countAlloc();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  countAlloc();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) {
    return ENOMEM;
  }
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
void* newImpl(std::size_t n) {
  countAlloc();
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    std::abort();  // the test binary has no use for bad_alloc
  }
  return p;
}
void* newAligned(std::size_t n, std::align_val_t a) {
  countAlloc();
  void* p = __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) {
    std::abort();
  }
  return p;
}
void deleteImpl(void* p) {
  countFree(p);
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t n) {
  return newImpl(n);
}
void* operator new[](std::size_t n) {
  return newImpl(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return newImpl(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return newImpl(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return newAligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return newAligned(n, a);
}
void operator delete(void* p) noexcept {
  deleteImpl(p);
}
void operator delete[](void* p) noexcept {
  deleteImpl(p);
}
void operator delete(void* p, std::size_t) noexcept {
  deleteImpl(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  deleteImpl(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  deleteImpl(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  deleteImpl(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  deleteImpl(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  deleteImpl(p);
}

namespace gcmsc {
namespace {

/// Arms the counter and Eigen's check for the lifetime of the object. Nothing that may allocate
/// (gtest assertions, streams) may run while one is alive.
class NoHeapRegion {
 public:
  NoHeapRegion() {
    g_allocs = 0;
    g_frees = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_armed = true;
  }
  ~NoHeapRegion() { stop(); }
  void stop() {
    g_armed = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  NoHeapRegion(const NoHeapRegion&) = delete;
  NoHeapRegion& operator=(const NoHeapRegion&) = delete;
};

volatile double g_sink = 0.0;

struct Inputs6 {
  JointVec<6> q, qd, qdd;
  Vec3 tool;
  Vec6 wrench;
};

std::vector<Inputs6> makeInputs(int n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Inputs6> v(static_cast<std::size_t>(n));
  for (auto& in : v) {
    for (int i = 0; i < 6; ++i) {
      in.q(i) = 2.5 * u(rng);
      in.qd(i) = 2.0 * u(rng);
      in.qdd(i) = 5.0 * u(rng);
      in.wrench(i) = 10.0 * u(rng);
    }
    in.tool = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2 * u(rng));
  }
  return v;
}

/// Everything core offers for the arm, 6 joints; returns a checksum so nothing is optimised out.
double runArmFunctions(const ArmModel<6>& arm, const Inputs6& in) {
  double s = 0.0;
  const Transform t = forwardKinematics(arm, in.q);
  s += t.matrix().sum();
  std::array<Transform, 7> frames;
  forwardKinematicsAll(arm, in.q, frames);
  s += frames[3].translation().sum();
  s += jacobian(arm, in.q).sum() + jacobian(arm, in.q, in.tool).sum();
  s += withinJointLimits(arm, in.q) ? 1.0 : 0.0;
  s += gravityTorques(arm, in.q).sum();
  s += inverseDynamics(arm, in.q, in.qd, in.qdd).sum();
  s += inverseDynamics(arm, in.q, in.qd, in.qdd, Vec3(0.1, 0.0, -9.81), in.wrench).sum();
  s += driveTorques(arm, in.qd, in.qdd).sum();
  s += inertiaMatrix(arm, in.q).sum();
#ifdef GCMSC_NOHEAP_HAVE_IK
  JointVec<6> q_out;
  if (puma560::ik(arm, t, in.q, q_out) == puma560::IkStatus::kOk) {
    s += q_out.sum();
  }
  std::array<JointVec<6>, 8> sols;
  std::array<bool, 8> valid;
  s += puma560::ikAll(t, sols, valid);
  // Unreachable target: the failure path must not allocate either.
  Transform far = t;
  far.translation() = Vec3(5.0, 0.0, 0.0);
  s += static_cast<double>(puma560::ik(arm, far, in.q, q_out));
#endif
#ifdef GCMSC_NOHEAP_HAVE_SINGULARITY
  for (const auto& a : puma560::singularApproaches(in.q)) {
    s += a.distance;
  }
#endif
  return s;
}

TEST(NoHeap, ArmKinematicsAndDynamicsAllocateNothing) {
  const ArmModel<6> arm = puma560::model();
  const std::vector<Inputs6> inputs = makeInputs(200);
  double s = 0.0;
  long allocs = 0, frees = 0;
  {
    NoHeapRegion region;
    for (const auto& in : inputs) {
      s += runArmFunctions(arm, in);
    }
    region.stop();
    allocs = g_allocs;
    frees = g_frees;
  }
  g_sink = s;
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(frees, 0);
}

// The templates instantiated for a 7-joint arm are allocation-free as well.
TEST(NoHeap, SevenJointArmAllocatesNothing) {
  ArmModel<7> arm{};
  for (std::size_t i = 0; i < 7; ++i) {
    arm.dh[i] = {0.1 * static_cast<double>(i), 0.5, 0.05, 0.0, -3.0, 3.0};
    arm.dyn[i] = {1.0,
                  {0.01, 0.02, 0.03},
                  {0.01, 0.02, 0.03, 0.001, 0.002, 0.003},
                  1e-4,
                  50.0,
                  1e-3,
                  0.1,
                  -0.1,
                  50.0};
  }
  JointVec<7> q, qd, qdd;
  for (int i = 0; i < 7; ++i) {
    q(i) = 0.3 * i;
    qd(i) = 0.1 * i - 0.3;
    qdd(i) = 1.0 - 0.2 * i;
  }
  double s = 0.0;
  long allocs = 0;
  {
    NoHeapRegion region;
    s += forwardKinematics(arm, q).matrix().sum() + jacobian(arm, q).sum();
    s += gravityTorques(arm, q).sum() + inverseDynamics(arm, q, qd, qdd).sum();
    s += driveTorques(arm, qd, qdd).sum() + inertiaMatrix(arm, q).sum();
    region.stop();
    allocs = g_allocs;
  }
  g_sink = s;
  EXPECT_EQ(allocs, 0);
}

// A general arm: the DLS IK (converging, at its iteration bound, at a singular pose), the
// manipulability and its gradient, the null-space projection, and steps of the 7-joint
// primitive with the null-space motion, the joint sensor and its monitor on.
TEST(NoHeap, GeneralArmAndItsPrimitiveAllocateNothing) {
  const ArmModel<7> arm = iiwa14::model();
  JointVec<7> q = iiwa14::homeQ();
  q(5) = 1.0;
  JointVec<7> q_far = q;
  q_far(0) += 0.5;
  q_far(3) += 0.3;
  gcmsc::GcmscParamsT<7> p;
  p.trajectory.trTnDest = Transform(Eigen::Translation3d(0.02, 0.0, 0.0));
  p.fusion.jointSensor = true;
  p.jointSensor.jointSensorGain = JointVec<7>::Constant(1e-4);
  p.monitor.jSafetyMonitor = true;
  p.monitor.jSafetyLimit = JointVec<7>::Constant(0.01);
  p.redundancy.nullSpace = true;
  p.redundancy.armAngleJoint = 2;
  p.redundancy.armAngleGain = 1.0;
  gcmsc::GcmscT<GeneralArm<7>> prim{arm};
  ASSERT_TRUE(prim.start(p, q).ok());
  double s = 0.0;
  long allocs = 0;
  int steps = 0;
  {
    NoHeapRegion region;
    JointVec<7> out;
    DlsParams one;
    one.maxIterations = 1;
    s += static_cast<double>(dlsIk(arm, forwardKinematics(arm, q_far), q, DlsParams{}, out).status);
    s += static_cast<double>(dlsIk(arm, forwardKinematics(arm, q_far), q, one, out).status);
    JointVec<7> q_sing = q;
    q_sing(3) = 0.0;  // stretched elbow
    s += static_cast<double>(dlsIk(arm, forwardKinematics(arm, q_far), q_sing, one, out).status);
    std::array<Transform, 8> f;
    forwardKinematicsAll(arm, q, f);
    const Manipulability<7> m = manipulability<7>(f);
    s += m.w + m.grad.sum();
    for (const auto& a : singularApproachesFromManipulability<7>(q, m)) s += a.distance;
    s += nullSpaceProjection<7>(jacobian(arm, q), JointVec<7>::Ones()).sum();
    gcmsc::GcmscT<GeneralArm<7>>::Inputs in;
    in.q = q;
    gcmsc::GcmscT<GeneralArm<7>>::Outputs o;
    for (int k = 0; k < 20; ++k) {
      if (prim.step(in, o) != gcmsc::GcmscResult::kRunning) break;
      in.q = o.q_cmd;
      ++steps;
    }
    s += o.q_cmd.sum();
    region.stop();
    allocs = g_allocs;
  }
  g_sink = s;
  EXPECT_EQ(steps, 20);
  EXPECT_EQ(allocs, 0);
}

// ---- the checks can fail ------------------------------------------------------------------------

int* volatile g_planted = nullptr;
void* volatile g_planted_c = nullptr;
using PlantFn = void (*)();
void plantNew() {
  g_planted = new int(7);
}
void plantMalloc() {
  g_planted_c = std::malloc(32);
}
// Called through volatile pointers so the compiler cannot see (and elide) the allocation.
volatile PlantFn g_plant_new = &plantNew;
volatile PlantFn g_plant_malloc = &plantMalloc;

TEST(NoHeap, CounterSeesAPlantedNew) {
  long allocs = 0;
  {
    NoHeapRegion region;
    g_plant_new();
    region.stop();
    allocs = g_allocs;
  }
  EXPECT_EQ(allocs, 1);
  delete g_planted;
}

TEST(NoHeap, CounterSeesAPlantedMalloc) {
  long allocs = 0, frees = 0;
  {
    NoHeapRegion region;
    g_plant_malloc();
    std::free(g_planted_c);
    region.stop();
    allocs = g_allocs;
    frees = g_frees;
  }
  EXPECT_EQ(allocs, 1);
  EXPECT_EQ(frees, 1);
}

// Eigen's own runtime check is live in this build: a dynamic-size matrix inside the region
// trips eigen_assert (routed to gcmsc::assertFailed, which aborts on the host).
TEST(NoHeapDeathTest, EigenRuntimeCheckCatchesADynamicMatrix) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd m(8, 8);
        m.setOnes();
        g_sink = m.sum();
      },
      "heap allocation is forbidden");
}

}  // namespace
}  // namespace gcmsc
