// SimRunner's state and steps (runner.hpp), shared by runner_setup.cpp (setup(): scene, outputs,
// arm I/O, settle, executive) and runner.cpp (start, the frames, finish). Internal to
// host_sim/sim.
#pragma once

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "core/arm/puma560.hpp"
#include "core/gcmsc/hand_controller.hpp"
#include "core/servo/joint_servo.hpp"
#include "drivers/devices/protocol.hpp"
#include "executive/driver_faults.hpp"
#include "executive/executive.hpp"
#include "executive/gripper_command.hpp"
#include "host_sim/sim/arm_io.hpp"
#include "host_sim/sim/run_stats.hpp"
#include "host_sim/sim/runner.hpp"
#include "host_sim/sim/sim_ports.hpp"

namespace gcmsc::sim {

// The runner's state, so that the loop can be stepped one servo tick at a time (gcmsc-sim
// --remote, gcmsc-umi simulate) as well as run to the end.
struct SimRunner::Impl {
  const taskfile::Task& task;    ///< the scene task's name and parameter set
  const taskfile::Scene& scene;  ///< what the plant is built from
  RunOptions opt;
  RunResult rr;
  const ArmModel<6> arm = puma560::model();
  double period = 0.0;  ///< Cartesian period of the current (or last) primitive [s]
  std::unique_ptr<TaskEnv> env;
  std::unique_ptr<ArmPlant> plant;
  std::unique_ptr<ArmIo> io;
  CsvLog log;
  // The scripted operator moves the hand controller from its home posture (tasks/README.md):
  // the scene task's [operator] script, or the one setOperator() gave.
  const JointVec<6> hand0 = handControllerHome();
  taskfile::OperatorScript op;
  std::unique_ptr<JointServo<6>> servo;
  std::chrono::steady_clock::time_point wall0;
  SimFault fault = SimFault::kNone;
  Vec6 settle_mean = Vec6::Zero();
  bool have_settle_mean = false;
  bool biased = false;
  bool hand_in_use = true;  ///< the running primitive teleoperates (hand-controller faults stop it)
  Vec6 bias = Vec6::Zero();
  std::unique_ptr<Gcmsc> prim;
  // The cyclic executive (executive/, the board's code): one task per 1 ms frame; driver
  // faults and deadline overruns stop the primitive through it.
  SimClock clock;
  SimSafety safety;
  board::TaskSpec tasks[1] = {};
  std::unique_ptr<board::Executive> exec;
  std::uint64_t frame = 0;
  // Per primitive.
  int ticks_per_cycle = 1;
  RunStats stats;
  GcmscOutputs out;
  GcmscResult res = GcmscResult::kIdle;
  double next_progress = 0.0;
  std::uint64_t tick = 0;
  bool timed_out = false;
  /// The gripper command of the scene's gripper action (CAN path, a scene with fingers): the
  /// executive's GripperCommand on the rig's gripper device, which drives the fingers.
  board::GripperCommand grip;
  bool grip_fitted = false;
  bool cycle = false;  ///< the last tick() ran a Cartesian cycle
  /// The tick in which a primitive ended stopped after its sensing (runTask ends there); the
  /// next step() or start() completes it (servo, bus cycle, plant step) with this sample.
  bool pending = false;
  Sample pending_smp;
  JointVec<6> last_good_q = JointVec<6>::Zero();  ///< the last finite joint sample [rad]

  Impl(const SimTask& t, const RunOptions& o)
      : task(t.task), scene(t.scene), opt(o), op(t.scene.operator_script) {
    period =
        opt.cartesian_period_s > 0.0 ? opt.cartesian_period_s : task.params.system.cartesianPeriod;
  }
  ~Impl() { closeFiles(); }

  /// This cycle's typed faults that concern the primitive (board::relevantFaults: hand-controller
  /// faults only while it teleoperates).
  can::FaultSet faults() const { return board::relevantFaults(io->busFaults(), hand_in_use); }

  // Sensors of one servo cycle, the scripted operator at primitive time t_task; returns true
  // when the bus supervisor reports a typed fault that concerns the primitive.
  bool sense(double t_task, Sample& smp) {
    const bool end = op.end_time.has_value() && t_task >= *op.end_time;
    io->sense(hand0 + op.offsetAt(t_task), end ? can::protocol::kHandButtonEnd : std::uint8_t{0},
              smp);
    rr.can_cycles = io->busCycles();
    return faults().any();
  }
  void closeFiles() {
    if (io) rr.can_frames = io->closeLog();
    log.close();
  }
  /// Ends a failed setup or start: files closed, result.json written.
  void failEarly() {
    closeFiles();
    writeResult(opt.out_dir, resultJson(task.name, scene.env, rr, period));
  }
  /// A setup step that failed: why, and the result name.
  bool fail(const std::string& error, const std::string& result) {
    rr.error = error;
    rr.result = result;
    return false;
  }
  /// A CAN fault before the primitive could start (sensor_fault): result.json written.
  bool failOnCanFault(const std::string& before, const char* after) {
    rr.can_fault_bits = io->busFaults().bits;
    rr.can_fault = canFaultNames(rr.can_fault_bits);
    rr.error = before + rr.can_fault + after;
    rr.result = toString(GcmscResult::kSensorFault);
    rr.code = GcmscResult::kSensorFault;
    failEarly();
    return false;
  }

  // setup(), in its order.
  bool setup();
  bool buildScene();
  bool openOutputs();
  bool connectArm();
  bool settle();
  bool startExecutive();

  ValidationError start(const GcmscParams& p);
  void step();
  void actuate(const Sample& smp);
  void startGripper();
  void gripperTick();
  void completePending() {
    if (!pending) return;
    pending = false;
    actuate(pending_smp);
  }
  void frameTask();
  bool stopOnCanFault(bool running, const Sample& smp);
  bool stopOnBadSample(bool running, Sample& smp);
  bool makeExecutive();
  void restartCard();
  bool cartesianCycle(const Sample& smp, double t_task);
  void recordCycle(const GcmscInputs& in, const GcmscStatus& st);
  void endInThisFrame(const Sample& smp) {
    rr.stop_frame = frame + 1;
    // The servo, bus cycle and plant of this frame run at the start of the next tick
    // (completePending), so a run that ends here stops on this frame's state.
    pending = true;
    pending_smp = smp;
  }
  static void servoTask(void* ctx) { static_cast<Impl*>(ctx)->frameTask(); }
  RunResult finish();
};

}  // namespace gcmsc::sim
