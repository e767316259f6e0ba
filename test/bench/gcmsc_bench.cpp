// BM_GcmscStep_AllSources: one Cartesian step of the GCMSC primitive on the firmware's
// all-sources scenario (executive/scenario.hpp, the worst path the WCET harness counts as
// "worst_path"): all six motion sources (trajectory, force control with gravity compensation and
// dead zone, dither, camera-mode teleoperation with force reflection, joint sensor, all four
// springs), every threshold monitor including jSafetyLimit, FK and Jacobians of arm and hand
// controller, and the PUMA 560 IK. Closed loop through a perfect servo (measured = last
// setpoint) with the scenario's scripted sensor inputs; a primitive that ends is restarted
// (outside the timing). Target: <= 1.5 us median.
#include <benchmark/benchmark.h>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/gcmsc.hpp"
#include "executive/scenario.hpp"

namespace {

using namespace gcmsc;

void BM_GcmscStep_AllSources(benchmark::State& state) {
  namespace scenario = board::scenario;
  static Gcmsc g{puma560::model()};
  const GcmscParams p = scenario::params();
  if (!g.start(p, scenario::startQ()).ok()) {
    state.SkipWithError("start() rejected the scenario's parameters");
    return;
  }
  state.SetLabel(scenario::kName);
  GcmscInputs in;
  in.q = scenario::startQ();
  GcmscOutputs out;
  int k = 0;
  for (auto _ : state) {
    scenario::inputs(k, in);
    k = (k + 1) % scenario::kSteps;
    const GcmscResult r = g.step(in, out);
    benchmark::DoNotOptimize(out);
    if (r != GcmscResult::kRunning) {
      state.PauseTiming();
      if (!g.start(p, scenario::startQ()).ok()) {
        state.SkipWithError("restart failed");
        break;
      }
      in.q = scenario::startQ();
      k = 0;
      state.ResumeTiming();
    } else {
      in.q = out.q_cmd;
    }
  }
}
BENCHMARK(BM_GcmscStep_AllSources)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
