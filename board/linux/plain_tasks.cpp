// gcmsc-board without --can: the arm on a perfect plant (measured = commanded) running the
// firmware's all-sources scenario (executive/scenario.hpp). The servo and Cartesian bodies are
// executive/arm_tasks.hpp's, the ones the WCET programs time.
#include "board/linux/app.hpp"
#include "executive/arm_tasks.hpp"
#include "executive/frame_plan.hpp"

namespace gcmsc::board {
namespace {

void cartesianTask(void* p) {
  auto* a = static_cast<App*>(p);
  if (!a->prim.running()) return;
  GcmscInputs in;
  scenario::inputs(a->step < scenario::kSteps ? a->step : scenario::kSteps - 1, in);
  const GcmscResult r = perfectPlantCycle(a->prim, a->servo, in, a->q);
  ++a->step;
  if (r != GcmscResult::kRunning) {
    a->exec->reportFault(StopCause::kPrimitiveEnded, static_cast<std::uint32_t>(r));
  }
}

}  // namespace

void servoTask(void* p) {
  auto* a = static_cast<App*>(p);
  servoCycle(a->servo, a->arm, a->q, a->tau);
}

std::size_t perfectPlantTasks(App& a, const frame_plan::ArmPlan& plan, void (*cartesian)(void*),
                              void (*command)(void*), TaskSpec (&t)[kMaxTasks]) {
  t[0] = frame_plan::task(plan.servo, servoTask, &a);
  t[1] = frame_plan::task(plan.cartesian, cartesian, &a);
  t[2] = frame_plan::task(plan.command, command, &a);
  t[3] = frame_plan::task(plan.telemetry, telemetryTask, &a);
  t[4] = frame_plan::task(plan.housekeeping, housekeepingTask, &a);
  a.servo_task = 0;
  a.cart_task = 1;
  return 5;
}

std::size_t plainTasks(App& a, TaskSpec (&t)[kMaxTasks]) {
  return perfectPlantTasks(a, frame_plan::kPlain, cartesianTask, commandTask, t);
}

void warmUpPlain(App& a) {
  a.servo.reset(a.q);
  (void)a.servo.step(a.q, a.tau);
  if (a.prim.start(scenario::params(), a.q).ok()) {
    GcmscInputs in;
    in.q = a.q;
    scenario::inputs(0, in);
    GcmscOutputs out;
    (void)a.prim.step(in, out);
    a.prim.abort(GcmscResult::kAborted);
  }
  a.q = scenario::startQ();
  a.tau.setZero();
  a.servo.reset(a.q);
}

}  // namespace gcmsc::board
