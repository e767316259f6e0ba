// The direct path (gcmsc-sim --direct): no bus between the plant and the controller.
#include <cstdint>

#include "host_sim/sim/arm_io.hpp"

namespace gcmsc::sim {
namespace {

class DirectArmIo final : public ArmIo {
 public:
  explicit DirectArmIo(ArmPlant& plant) : plant_(plant) {}
  void sense(const JointVec<6>& hand_q, std::uint8_t hand_buttons, Sample& smp) override {
    smp.q = plant_.measuredJoints();
    smp.ft = plant_.ftReading();
    smp.ft_ok = smp.ft.allFinite() && !plant_.ftSaturated();
    smp.ft_age = plant_.ftAge();
    smp.hand = hand_q;
    smp.hand_ok = true;
    smp.hand_age = 0.0;
    smp.hand_buttons = hand_buttons;
  }
  JointVec<6> command(const JointVec<6>& tau, const JointVec<6>& hand_torque,
                      bool reflect) override {
    hand_ = reflect ? hand_torque : JointVec<6>::Zero();
    return tau;
  }
  JointVec<6> handTorques() const override { return hand_; }
  JointVec<6> joints() const override { return plant_.measuredJoints(); }
  bool devicesReady() const override { return true; }
  const can::FaultSet& busFaults() const override { return none_; }
  std::uint32_t busCycles() const override { return 0; }
  unsigned long closeLog() override { return 0; }

 private:
  ArmPlant& plant_;
  can::FaultSet none_;
  JointVec<6> hand_ = JointVec<6>::Zero();
};

}  // namespace

std::unique_ptr<ArmIo> makeDirectArmIo(ArmPlant& plant) {
  return std::make_unique<DirectArmIo>(plant);
}

}  // namespace gcmsc::sim
