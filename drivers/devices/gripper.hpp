// The gripper's thin driver (paper Sec. VII: a servoed gripper): the command the master sends
// in every cycle's GRIP_RPDO1, and the gripper's faults from what the master received from it
// (GRIP_TPDO1, GRIP_EMCY, GRIP_HB). The gripper is a tool the arm carries, not part of the arm:
// its faults are its own bitset for the gripper command (executive/gripper_command.hpp), not the
// arm's can::FaultSet, so a task without a gripper is not stopped by a gripper's absence.
#pragma once

#include <cstdint>

#include "drivers/devices/can_master.hpp"

namespace gcmsc::can {

enum GripperFaultBit : std::uint32_t {
  kGripperStale = 1u << 0,      ///< no GRIP_TPDO1 with this cycle's SYNC counter
  kGripperEmcy = 1u << 1,       ///< an EMCY with a code other than 0 (error reset)
  kGripperHeartbeat = 1u << 2,  ///< no heartbeat within the consumer time, or not operational
  kGripperDevice = 1u << 3,     ///< the gripper reports its fault state or its Error flag
  kGripperBusOff = 1u << 4,     ///< its bus is bus-off
};

class GripperDriver {
 public:
  /// @param now_ns the time the gripper is fitted; its heartbeat timer starts here [ns]
  GripperDriver(CanMaster& master, std::int64_t now_ns) noexcept
      : master_(&master), fitted_ns_(now_ns) {}

  /// The command sent from now on in every cycle (the gripper's RPDO timeout needs one each
  /// cycle while it is enabled).
  void command(const GripperCommand& c) noexcept { cmd_ = c; }
  [[nodiscard]] const GripperCommand& commanded() const noexcept { return cmd_; }
  /// Sends this cycle's GRIP_RPDO1 (after CanMaster::poll, beside sendCommands).
  void send() noexcept { master_->sendGripper(cmd_); }
  /// The gripper's faults in this cycle (GripperFaultBit); call after CanMaster::poll().
  /// @param now_ns current time [ns]
  [[nodiscard]] std::uint32_t check(std::int64_t now_ns) const noexcept;
  /// The last accepted status (its sync_counter tells its cycle).
  [[nodiscard]] const GripperStatus& status() const noexcept { return master_->gripper().status; }
  /// The last EMCY error code (0 = none).
  [[nodiscard]] std::uint16_t emcyCode() const noexcept { return master_->gripper().emcy; }

 private:
  CanMaster* master_;
  std::int64_t fitted_ns_;
  GripperCommand cmd_;
};

}  // namespace gcmsc::can
