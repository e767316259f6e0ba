// The arm's safety outputs as plain state (ArmSafetyPort): the amplifier switch, the safe stop's
// torque scale and a hold request, read by the servo task of the target that owns them. Used by
// the card, the firmware self-test and the WCET programs.
#pragma once

#include "executive/executive.hpp"

namespace gcmsc::board {

struct SafetyLatch final : ArmSafetyPort {
  bool enabled = false;  ///< amplifiers enabled
  double scale = 0.0;    ///< torque scale, 1 = full, 0 = none
  bool hold = false;     ///< the servo latches the measured joints as its setpoint (then clears)
  void setAmplifiersEnabled(bool on) override { enabled = on; }
  void holdPosition() override { hold = true; }
  void setTorqueScale(double s) override { scale = s; }
};

}  // namespace gcmsc::board
