// Names of the typed CAN faults (can_master.hpp FaultBit), as result files and logs print them.
#pragma once

#include <cstdint>

#include "drivers/devices/can_master.hpp"

namespace gcmsc::can {

struct FaultName {
  FaultBit bit;
  const char* name;
};

/// Every FaultBit with its name, in bit order.
inline constexpr FaultName kFaultNames[] = {
    {kFaultEncoderStale, "encoder_stale"},
    {kFaultAmplifierStale, "amplifier_stale"},
    {kFaultAmplifierFault, "amplifier_fault"},
    {kFaultForceStale, "force_stale"},
    {kFaultForceSaturated, "force_saturated"},
    {kFaultHeartbeatMissing, "heartbeat_missing"},
    {kFaultNodeNotOperational, "node_not_operational"},
    {kFaultBusOff, "bus_off"},
    {kFaultHandControllerLost, "hand_controller_lost"},
    {kFaultHandControllerStale, "hand_controller_stale"},
    {kFaultDeviceEmcy, "device_emcy"},
};

}  // namespace gcmsc::can
