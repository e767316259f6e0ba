// gcmsc against Orocos KDL on the same PUMA 560 model (core/arm/puma560.cpp; the KDL chain is
// built by test/core/oracle/kdl_chain.hpp, the one the oracle tests use). Each iteration takes the
// next of 256 precomputed random configurations so that branch prediction cannot learn one input.
//
// IK: gcmsc's closed form puma560::ik against KDL's joint-limited Newton-Raphson
// (ChainIkSolverPos_NR_JL with ChainIkSolverVel_pinv, its defaults: 100 iterations, eps 1e-6)
// from a seed 0.05 rad per joint away from the answer. The run ends with a summary line: the
// target is FK + Jacobian + IK together at least 20x faster than KDL's, in one run.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <string>
#include <vector>

#include "core/arm/dynamics.hpp"
#include "core/arm/kinematics.hpp"
#include "core/arm/puma560.hpp"
#include "test/core/oracle/kdl_chain.hpp"
#if __has_include("core/arm/puma560_ik.hpp")
#include "core/arm/puma560_ik.hpp"
#define GCMSC_BENCH_HAVE_IK 1
#endif

namespace {

using gcmsc::JointVec;
constexpr int kN = 6;
constexpr std::size_t kPool = 256;

struct Data {
  gcmsc::ArmModel<kN> arm = gcmsc::puma560::model();
  KDL::Chain chain = gcmsc::oracle::kdlChain(arm);
  std::vector<JointVec<kN>> q, qd, qdd, seed;
  std::vector<gcmsc::Transform> target;
  std::vector<KDL::JntArray> kq, kqd, kqdd, kseed;
  std::vector<KDL::Frame> ktarget;
  KDL::JntArray qmin{kN}, qmax{kN};

  Data() {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> frac(0.1, 0.9);
    std::uniform_real_distribution<double> s(-1.0, 1.0);
    for (int j = 0; j < kN; ++j) {
      qmin(static_cast<unsigned>(j)) = arm.dh[static_cast<std::size_t>(j)].q_min;
      qmax(static_cast<unsigned>(j)) = arm.dh[static_cast<std::size_t>(j)].q_max;
    }
    for (std::size_t k = 0; k < kPool; ++k) {
      JointVec<kN> a, b, c, sd;
      for (int j = 0; j < kN; ++j) {
        const auto& l = arm.dh[static_cast<std::size_t>(j)];
        a(j) = l.q_min + frac(rng) * (l.q_max - l.q_min);  // inside the limits
        b(j) = 2.0 * s(rng);
        c(j) = 5.0 * s(rng);
        sd(j) = a(j) + 0.05 * (s(rng) > 0 ? 1.0 : -1.0);
      }
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
      seed.push_back(sd);
      target.push_back(gcmsc::forwardKinematics(arm, a));
      kq.push_back(gcmsc::oracle::toKdl<kN>(a));
      kqd.push_back(gcmsc::oracle::toKdl<kN>(b));
      kqdd.push_back(gcmsc::oracle::toKdl<kN>(c));
      kseed.push_back(gcmsc::oracle::toKdl<kN>(sd));
      KDL::ChainFkSolverPos_recursive fk(chain);
      KDL::Frame f;
      fk.JntToCart(kq.back(), f);
      ktarget.push_back(f);
    }
  }
};

const Data& data() {
  static const Data d;
  return d;
}

void BM_Fk_Gcmsc(benchmark::State& st) {
  const Data& d = data();
  std::size_t k = 0;
  for (auto _ : st) {
    gcmsc::Transform t = gcmsc::forwardKinematics(d.arm, d.q[k++ % kPool]);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_Fk_Gcmsc);

void BM_Fk_Kdl(benchmark::State& st) {
  const Data& d = data();
  KDL::ChainFkSolverPos_recursive fk(d.chain);
  KDL::Frame f;
  std::size_t k = 0;
  for (auto _ : st) {
    fk.JntToCart(d.kq[k++ % kPool], f);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_Fk_Kdl);

void BM_Jacobian_Gcmsc(benchmark::State& st) {
  const Data& d = data();
  std::size_t k = 0;
  for (auto _ : st) {
    gcmsc::Jacobian<kN> j = gcmsc::jacobian(d.arm, d.q[k++ % kPool]);
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_Jacobian_Gcmsc);

void BM_Jacobian_Kdl(benchmark::State& st) {
  const Data& d = data();
  KDL::ChainJntToJacSolver js(d.chain);
  KDL::Jacobian j(kN);
  std::size_t k = 0;
  for (auto _ : st) {
    js.JntToJac(d.kq[k++ % kPool], j);
    benchmark::DoNotOptimize(j.data);
  }
}
BENCHMARK(BM_Jacobian_Kdl);

#ifdef GCMSC_BENCH_HAVE_IK
void BM_Ik_Gcmsc(benchmark::State& st) {
  const Data& d = data();
  JointVec<kN> out;
  std::size_t k = 0;
  long failed = 0;
  for (auto _ : st) {
    const std::size_t i = k++ % kPool;
    if (gcmsc::puma560::ik(d.arm, d.target[i], d.seed[i], out) != gcmsc::puma560::IkStatus::kOk) {
      ++failed;
    }
    benchmark::DoNotOptimize(out);
  }
  st.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_Ik_Gcmsc);
#endif

void BM_Ik_KdlNrJl(benchmark::State& st) {
  const Data& d = data();
  KDL::ChainFkSolverPos_recursive fk(d.chain);
  KDL::ChainIkSolverVel_pinv vel(d.chain);
  KDL::ChainIkSolverPos_NR_JL ik(d.chain, d.qmin, d.qmax, fk, vel);
  KDL::JntArray out(kN);
  std::size_t k = 0;
  long failed = 0;
  for (auto _ : st) {
    const std::size_t i = k++ % kPool;
    if (ik.CartToJnt(d.kseed[i], d.ktarget[i], out) < 0) {
      ++failed;
    }
    benchmark::DoNotOptimize(out.data);
  }
  st.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_Ik_KdlNrJl);

void BM_Gravity_Gcmsc(benchmark::State& st) {
  const Data& d = data();
  std::size_t k = 0;
  for (auto _ : st) {
    JointVec<kN> tau = gcmsc::gravityTorques(d.arm, d.q[k++ % kPool]);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_Gravity_Gcmsc);

void BM_Gravity_Kdl(benchmark::State& st) {
  const Data& d = data();
  KDL::ChainDynParam dyn(d.chain, KDL::Vector(0.0, 0.0, -9.81));
  KDL::JntArray g(kN);
  std::size_t k = 0;
  for (auto _ : st) {
    dyn.JntToGravity(d.kq[k++ % kPool], g);
    benchmark::DoNotOptimize(g.data);
  }
}
BENCHMARK(BM_Gravity_Kdl);

void BM_InverseDynamics_Gcmsc(benchmark::State& st) {
  const Data& d = data();
  std::size_t k = 0;
  for (auto _ : st) {
    const std::size_t i = k++ % kPool;
    JointVec<kN> tau = gcmsc::inverseDynamics(d.arm, d.q[i], d.qd[i], d.qdd[i]);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_InverseDynamics_Gcmsc);

void BM_InverseDynamics_Kdl(benchmark::State& st) {
  const Data& d = data();
  KDL::ChainIdSolver_RNE id(d.chain, KDL::Vector(0.0, 0.0, -9.81));
  KDL::Wrenches none(kN, KDL::Wrench::Zero());
  KDL::JntArray tau(kN);
  std::size_t k = 0;
  for (auto _ : st) {
    const std::size_t i = k++ % kPool;
    id.CartToJnt(d.kq[i], d.kqd[i], d.kqdd[i], none, tau);
    benchmark::DoNotOptimize(tau.data);
  }
}
BENCHMARK(BM_InverseDynamics_Kdl);

void BM_Inertia_Gcmsc(benchmark::State& st) {
  const Data& d = data();
  std::size_t k = 0;
  for (auto _ : st) {
    Eigen::Matrix<double, kN, kN> m = gcmsc::inertiaMatrix(d.arm, d.q[k++ % kPool]);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_Inertia_Gcmsc);

void BM_Inertia_Kdl(benchmark::State& st) {
  const Data& d = data();
  KDL::ChainDynParam dyn(d.chain, KDL::Vector(0.0, 0.0, -9.81));
  KDL::JntSpaceInertiaMatrix m(kN);
  std::size_t k = 0;
  for (auto _ : st) {
    dyn.JntToMass(d.kq[k++ % kPool], m);
    benchmark::DoNotOptimize(m.data);
  }
}
BENCHMARK(BM_Inertia_Kdl);

/// Console output as usual, plus the per-benchmark mean time per iteration for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}
  std::map<std::string, double> ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        // CPU time: on a shared machine the wall time also counts the time other processes
        // hold the core; the CPU time is what the computation costs.
        ns[r.benchmark_name()] = r.GetAdjustedCPUTime() *
                                 benchmark::GetTimeUnitMultiplier(benchmark::kNanosecond) /
                                 benchmark::GetTimeUnitMultiplier(r.time_unit);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

double get(const SummaryReporter& r, const char* name, bool& ok) {
  const auto it = r.ns.find(name);
  if (it == r.ns.end()) {
    ok = false;
    return 0.0;
  }
  return it->second;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  SummaryReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  bool ok = true;
  const double g =
      get(rep, "BM_Fk_Gcmsc", ok) + get(rep, "BM_Jacobian_Gcmsc", ok) + get(rep, "BM_Ik_Gcmsc", ok);
  const double k =
      get(rep, "BM_Fk_Kdl", ok) + get(rep, "BM_Jacobian_Kdl", ok) + get(rep, "BM_Ik_KdlNrJl", ok);
  if (ok && g > 0.0) {
    std::printf(
        "FK + Jacobian + IK (CPU time per call): gcmsc %.1f ns, KDL %.1f ns, "
        "speed-up %.1fx (target >= 20x: %s)\n",
        g, k, k / g, k / g >= 20.0 ? "met" : "NOT met");
  } else {
    std::printf(
        "FK + Jacobian + IK summary: not all six benchmarks ran (filter, or no "
        "core/arm/puma560_ik.hpp for BM_Ik_Gcmsc)\n");
  }
  return 0;
}
