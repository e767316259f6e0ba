// The executive's ports in host_sim: a clock in simulated time and the arm's safety outputs.
#pragma once

#include <cstdint>

#include "core/servo/joint_servo.hpp"
#include "executive/executive.hpp"

namespace gcmsc::sim {

constexpr double kServoPeriod = 0.001;  // [s] paper Sec. VII
// The executive's minor frame = one servo tick; the sim's one task (sense, primitive, servo,
// plant) must finish within it. Lockstep: the task takes no simulated time unless a test adds
// some (RunOptions::extra_task_ns), so only a forced overrun misses the deadline.
constexpr std::uint32_t kFrameNs = 1'000'000;

/// The executive's clock in simulated time: frame starts come from the frame number, a task's
/// execution time is whatever a test hook adds.
struct SimClock final : board::TimeSource {
  std::uint64_t t = 0;
  std::uint64_t nowNs() override { return t; }
  void waitUntilNs(std::uint64_t t_ns) override {
    if (t_ns > t) t = t_ns;
  }
};

/// The executive's safety outputs in host_sim. holdPosition() freezes the servo's setpoint where
/// it is (the arm comes to rest there). The torque scale and the amplifier switch are recorded,
/// not applied: the plant has no brake model, so host_sim keeps the servo holding after the
/// executive's safe stop where the real arm's brakes would hold it.
struct SimSafety final : board::ArmSafetyPort {
  JointServo<6>* servo = nullptr;
  bool amps_enabled = false;
  double torque_scale = 0.0;
  void setAmplifiersEnabled(bool on) override { amps_enabled = on; }
  void holdPosition() override {
    if (servo) servo->setTarget(servo->reference(), kServoPeriod);
  }
  void setTorqueScale(double scale) override { torque_scale = scale; }
};

}  // namespace gcmsc::sim
