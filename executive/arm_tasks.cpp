#include "executive/arm_tasks.hpp"

namespace gcmsc::board {

void servoCycle(JointServo<6>& servo, SafetyLatch& safety, const JointVec<6>& q, JointVec<6>& tau) {
  if (safety.hold) {
    servo.reset(q);
    safety.hold = false;
  }
  (void)servo.step(q, tau);
  tau *= safety.scale;
}

GcmscResult perfectPlantCycle(Gcmsc& prim, JointServo<6>& servo, GcmscInputs& in, JointVec<6>& q) {
  in.q = q;
  GcmscOutputs out;
  const GcmscResult r = prim.step(in, out);
  servo.setTarget(out.q_cmd, prim.params().system.cartesianPeriod);
  q = out.q_cmd;
  return r;
}

}  // namespace gcmsc::board
