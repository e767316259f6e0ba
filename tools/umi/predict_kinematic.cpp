// The sequence on the kinematic plant (predict_kinematic.hpp).
#include "tools/umi/predict_kinematic.hpp"

#include <cstdio>

#include "host_sim/uplink/kinematic_plant.hpp"

namespace gcmsc::umi {

using namespace gcmsc::uplink;

int simulateKinematic(const Sequence& seq) {
  host::KinematicPlant plant;
  int i = 0;
  for (const auto& s : seq.steps) {
    ++i;
    if (s.is_gripper) {
      // The kinematic plant has no gripper: the MuJoCo prediction (simulate) runs gripper steps.
      std::printf("predict %d %s: gripper %s not simulated by the kinematic plant\n", i,
                  s.label.c_str(), toString(s.grip.op));
      continue;
    }
    const ValidationError e = plant.host().start(s.task.params);
    if (!e.ok()) {
      std::printf("predict %d %s: start refused (%s: %s); the rest would be flushed\n", i,
                  s.label.c_str(), toString(e.field), toString(e.reason));
      return 1;
    }
    const double dt = s.task.params.system.cartesianPeriod;
    const long max_steps = static_cast<long>(3600.0 / dt);
    for (long k = 0; k < max_steps && plant.primitive().running(); ++k) (void)plant.step();
    const auto& st = plant.primitive().status();
    std::printf("predict %d %s: %s after %.2f s (%u cycles)\n", i, s.label.c_str(),
                toString(st.result), st.time, unsigned(st.cycle));
    if (!(s.accept_mask & resultBit(st.result))) {
      std::printf(
          "predict: step %d's result is not accepted: the remote would flush the rest "
          "and hold\n",
          i);
      return 1;
    }
  }
  return 0;
}

}  // namespace gcmsc::umi
