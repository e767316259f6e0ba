// What host_sim's speed is made of (the target: the door task at least 200x faster than real
// time through the whole stack; docs/performance.md). Two families, run by `make bench`:
//
//  * WholeStack/<task>/<path>: gcmsc-sim's engine (sim::runTask) on a paper task, the CAN path
//    and the direct path. Counter x_real_time = simulated seconds (settle included) per CPU
//    second: the real-time factor of the whole stack.
//  * MujocoStep/door/<variant>: mj_step alone (MujocoSim::step) on the door scene's MJCF as
//    gcmsc-sim builds it, the arm held against gravity (qfrc_applied = qfrc_bias), and on the
//    same MJCF with parts of the model taken out, to show which part of the physics costs what:
//      full            the scene as simulated (6 arm joints with Coulomb friction rows, the
//                      6-DOF grasp compliance, the door hinge, the grasp weld)
//      no_friction     frictionloss 0 everywhere (no friction rows)
//      no_weld         the grasp weld removed (door and arm no longer a closed loop)
//      no_compliance   the grasp compliance joints removed (gripper rigid on the sensor)
//      bare_arm        all three removed: the 6-DOF arm and a free-swinging door, no constraints
//    Only `full` is physics gcmsc-sim runs; the others are ablations for the budget, not models.
// Run from the repository root (the task files are read from tasks/paper/).
//    At 1 ms a step, 200x real time leaves 5 us for everything a step does, the plant included.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <regex>
#include <string>

#include "host_sim/envs/envs.hpp"
#include "host_sim/plant/arm_plant.hpp"
#include "host_sim/plant/mujoco_sim.hpp"
#include "host_sim/sim/runner.hpp"
#include "core/arm/puma560.hpp"
#include "host_sim/taskfile/taskfile.hpp"

namespace {

using gcmsc::sim::MujocoSim;

std::string doorMjcf() {
  static const std::string xml = [] {
    std::string err;
    gcmsc::sim::EnvOptions o;
    o.task = "door_open_auto";
    auto env = gcmsc::sim::makeEnv("door", o, &err);
    if (!env) {
      std::fprintf(stderr, "door scene: %s\n", err.c_str());
      return std::string();
    }
    auto plant = gcmsc::sim::ArmPlant::create(gcmsc::puma560::model(), *env,
                                              gcmsc::sim::defaultPlantSpec(), &err);
    if (!plant) {
      std::fprintf(stderr, "door plant: %s\n", err.c_str());
      return std::string();
    }
    return plant->mjcf();
  }();
  return xml;
}

enum Strip : unsigned { kFriction = 1, kWeld = 2, kCompliance = 4 };

std::string stripped(std::string xml, unsigned what) {
  if (what & kFriction)
    xml = std::regex_replace(xml, std::regex("frictionloss=\"[^\"]*\""), "frictionloss=\"0\"");
  if (what & kWeld) xml = std::regex_replace(xml, std::regex("<weld[^>]*/>"), "");
  if (what & kCompliance)
    xml = std::regex_replace(xml, std::regex("[^\n]*<joint name=\"grip_[^\n]*\n"), "");
  return xml;
}

void MujocoStep(benchmark::State& state, unsigned what) {
  const std::string base = doorMjcf();
  std::string err;
  auto sim = base.empty() ? nullptr : MujocoSim::fromXml(stripped(base, what), &err);
  if (!sim) {
    state.SkipWithError(("MJCF: " + err).c_str());
    return;
  }
  const int nv = sim->nv();
  long steps = 0;
  for (auto _ : state) {
    for (int k = 0; k < nv; ++k) sim->qfrcApplied()[k] = sim->qfrcBias()[k];
    if (sim->step() != gcmsc::sim::SimFault::kNone) {
      state.SkipWithError(sim->lastMessage().c_str());
      return;
    }
    if (++steps == 20000) {  // stay near the start posture
      state.PauseTiming();
      sim->resetToQpos0();
      steps = 0;
      state.ResumeTiming();
    }
  }
  state.counters["nv"] = nv;
}

void WholeStack(benchmark::State& state, const char* task, bool direct) {
  const std::string path = std::string("tasks/paper/") + task + ".toml";
  auto loaded = gcmsc::taskfile::loadFile(path);
  if (!loaded.ok()) {
    state.SkipWithError(loaded.errorText().c_str());
    return;
  }
  double sim_s = 0.0;
  std::string result;
  for (auto _ : state) {
    gcmsc::sim::RunOptions opt;
    opt.direct = direct;
    const gcmsc::sim::RunResult r = gcmsc::sim::runTask(*gcmsc::sim::simTaskOf(loaded), opt);
    if (!r.started) {
      state.SkipWithError(r.error.c_str());
      return;
    }
    sim_s += r.sim_s;
    result = r.result;
  }
  state.counters["x_real_time"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.SetLabel(result);
}

BENCHMARK_CAPTURE(MujocoStep, door / full, 0u);
BENCHMARK_CAPTURE(MujocoStep, door / no_friction, unsigned{kFriction});
BENCHMARK_CAPTURE(MujocoStep, door / no_weld, unsigned{kWeld});
BENCHMARK_CAPTURE(MujocoStep, door / no_compliance, unsigned{kCompliance});
BENCHMARK_CAPTURE(MujocoStep, door / bare_arm, unsigned{kFriction | kWeld | kCompliance});
BENCHMARK_CAPTURE(WholeStack, door_open_auto_nosprings / can, "door_open_auto_nosprings", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(WholeStack, door_open_auto_nosprings / direct, "door_open_auto_nosprings", true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(WholeStack, door_open_auto / can, "door_open_auto", false)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
