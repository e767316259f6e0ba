// The CAN path: every servo cycle the plant state goes through the device emulators and the
// simulated buses of host_sim/can (CanRig) to the drivers (CanMaster), and the torque commands
// back over the bus to the amplifier emulators, whose applied torques drive the plant.
#include <algorithm>
#include <cstdio>

#include "host_sim/can/can_rig.hpp"
#include "host_sim/can/candump_log.hpp"
#include "host_sim/sim/arm_io.hpp"

namespace gcmsc::sim {
namespace {

class CanArmIo final : public ArmIo {
 public:
  CanArmIo(ArmPlant& plant, std::function<void(hostsim::CanRig&, double t)> on_tick)
      : plant_(plant), on_tick_(std::move(on_tick)), rig_(hostsim::exampleForceCalibration()) {}
  ~CanArmIo() override { (void)closeLog(); }

  /// Writes every frame to path in candump log format. False: it cannot be opened.
  bool openLog(const std::string& path) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) return false;
    logger_ = std::make_unique<hostsim::CandumpLogger>(file_);
    rig_.setSink(logger_.get());
    return true;
  }

  void sense(const JointVec<6>& hand_q, std::uint8_t hand_buttons, Sample& smp) override {
    if (on_tick_) on_tick_(rig_, plant_.time());
    hostsim::CanPlantState ps;
    const JointVec<6> qm = plant_.measuredJoints();
    const JointVec<6> qd = plant_.trueRates();
    const Vec6& w = plant_.ftReading();
    for (int i = 0; i < 6; ++i) {
      ps.q[i] = qm(i);
      ps.qd[i] = qd(i);
      ps.wrench_sensor[i] = w(i);
      ps.hc_q[i] = hand_q(i);
    }
    ps.hc_buttons = hand_buttons;
    rig_.beginCycle(t_ns_, ps);
    ++cycles_;
    const can::CanMaster& m = rig_.master();
    const can::FaultSet& f = rig_.faults();
    for (int i = 0; i < 6; ++i) {
      smp.q(i) = m.encoder(i).angle_rad;
      smp.ft(i) = m.force().wrench[i];
      smp.hand(i) = m.hand().angles_rad[i];
    }
    const double delivery = static_cast<double>(rig_.now() - t_ns_) * 1e-9;
    smp.ft_ok = !f.has(can::kFaultForceStale) && !m.force().saturated() && !m.force().raw.error;
    smp.ft_age = plant_.ftAge() + delivery;
    smp.hand_ok = m.hand().dead_man && !m.hand().error && !f.has(can::kFaultHandControllerStale) &&
                  !f.has(can::kFaultHandControllerLost);
    smp.hand_age = delivery;
    smp.hand_buttons = m.hand().buttons;
  }

  JointVec<6> command(const JointVec<6>& tau, const JointVec<6>& hand_torque,
                      bool reflect) override {
    can::AmplifierCommand amps[6];
    // Within the amplifier's limit (also inside TargetTorque's wire range); beyond it the
    // amplifier would clamp anyway.
    for (int j = 0; j < 6; ++j) {
      amps[j] = can::amplifierCommand(rig_.master().amplifier(j).statusword, tau(j), true,
                                      hostsim::AmplifierEmu::kTorqueLimitNm);
    }
    can::HandCommand hc;  // disabled, zero torques unless the primitive reflects forces
    hc.enable = reflect;
    for (int i = 0; i < 6; ++i) hc.torques_nm[i] = reflect ? hand_torque(i) : 0.0;
    rig_.endCycle(amps, hc);
    t_ns_ += hostsim::CanRig::kPeriodNs;
    const hostsim::CanActuation a = rig_.actuation();
    JointVec<6> applied;
    for (int j = 0; j < 6; ++j) applied(j) = a.joint_torque_nm[j];
    return applied;
  }

  JointVec<6> handTorques() const override {
    const hostsim::CanActuation a = rig_.actuation();
    JointVec<6> t;
    for (int i = 0; i < 6; ++i) t(i) = a.hc_torque_nm[i];
    return t;
  }

  JointVec<6> joints() const override {
    JointVec<6> q = JointVec<6>::Zero();
    for (int j = 0; j < 6; ++j) q(j) = rig_.master().encoder(j).angle_rad;
    return q;
  }

  bool devicesReady() const override {
    bool ready = true;
    for (int j = 0; j < 6; ++j) ready = ready && rig_.master().amplifier(j).enabled();
    return ready;
  }

  const can::FaultSet& busFaults() const override { return rig_.faults(); }
  std::uint32_t busCycles() const override { return cycles_; }
  hostsim::CanRig* rig() override { return &rig_; }

  unsigned long closeLog() override {
    rig_.setSink(nullptr);
    if (file_) std::fclose(file_);
    file_ = nullptr;
    return logger_ ? logger_->lines() : 0;
  }

 private:
  ArmPlant& plant_;
  std::function<void(hostsim::CanRig&, double t)> on_tick_;
  hostsim::CanRig rig_;
  std::unique_ptr<hostsim::CandumpLogger> logger_;
  std::FILE* file_ = nullptr;
  std::int64_t t_ns_ = 0;  ///< bus time of the next SYNC
  std::uint32_t cycles_ = 0;
};

}  // namespace

std::unique_ptr<ArmIo> makeCanArmIo(ArmPlant& plant, const std::string& can_log,
                                    std::function<void(hostsim::CanRig&, double t)> on_tick,
                                    std::string* error) {
  auto io = std::make_unique<CanArmIo>(plant, std::move(on_tick));
  if (!can_log.empty() && !io->openLog(can_log)) {
    if (error) *error = "cannot write CAN log " + can_log;
    return nullptr;
  }
  return io;
}

}  // namespace gcmsc::sim
