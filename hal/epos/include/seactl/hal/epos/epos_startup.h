#pragma once

// The EPOS master's start-up as data: every object it writes at configure time (heartbeats and
// their reaction, quick stop, units, mode, PDO mapping) and at homing, in the order it sends
// them, and every object it reads. `seactl check-config` checks the plan against the drive's
// device description (epos.device_description, or the built-in table of epos.device) before
// anything is sent; the backend checks it again at configure and then sends exactly this list.
//
// Velocity units (EPOS4 0x60A9): maxon's description gives the ranges of the velocity objects
// (0x60FF +-100,000, 0x6099 1..50,000) with 0x60A9 = rpm, and does not say whether the firmware
// rescales them when 0x60A9 changes. seactl reads them literally: every velocity it sends must
// fit as a raw number. Hence the default notation 10^-1 rpm (0.0105 rad/s): 5,000 rpm is
// 50,000; at 10^-3 rpm the SRPAR's 523.6 rad/s would be 5,000,000 and is refused at load.

#include <string>
#include <vector>

#include "seactl/config/epos_options.h"
#include "seactl/hal/canopen/device_description.h"
#include "seactl/hal/canopen/pdo.h"
#include "seactl/hal/canopen/sdo_plan.h"

namespace seactl::hal::epos {

struct HomingPlan;

/// What the start-up plan needs besides the `epos:` options, in SI units at the motor shaft.
struct StartupInputs {
  bool torque_axis = false;              ///< CST (the rotary joint) or a velocity axis
  double quick_stop_deceleration = 0.0;  ///< 0x6085 [rad/s^2] of the motor
  double profile_acceleration = 0.0;     ///< EPOS2 PVM 0x6083/0x6084 [rad/s^2]
  double max_command = 0.0;              ///< the largest command the loop sends (rad/s or N m)
  double command_per_unit = 0.0;         ///< the command's SI value per unit of its object
  std::vector<canopen::PdoConfig> pdos;  ///< the axis's PDO layout
};

/// The mode of operation the loop runs in (0x6060): CST 10, CSV 9 (EPOS4) or PVM 3 (EPOS2).
std::int8_t loop_mode(const config::EposOptions& o, bool torque_axis);

/// Configure-time writes, in order (after the boot, before the CiA 402 state machine).
std::vector<canopen::SdoWrite> startup_writes(const config::EposOptions& o,
                                              const StartupInputs& in);
/// Homing writes for `plan` (mode 6 is set after them), per device: the EPOS4's home offset
/// move distance is 0x30B1 and its current threshold 0x30B2 UNSIGNED16; the EPOS2's are 0x607C
/// and 0x2080 UNSIGNED16.
std::vector<canopen::SdoWrite> homing_writes(const HomingPlan& plan, config::EposDevice device);
/// Every object the master reads at start-up and homing.
std::vector<canopen::SdoRead> startup_reads(const config::EposOptions& o, bool torque_axis);
/// The object holding the drive's last error code: 0x603F, or (EPOS2, which lacks it) the
/// newest entry of the error history 0x1003:01.
std::pair<std::uint16_t, std::uint8_t> error_code_object(config::EposDevice device);

/// The whole plan against description `d`: every write and read, every PDO entry (it exists, is
/// mappable, has the mapped size, and an RPDO's is writable), the largest command within the
/// command object's range. Empty if `d` accepts it all, else the first refusal, whole.
std::string check_startup(const canopen::DeviceDescription& d, const config::EposOptions& o,
                          const StartupInputs& in, const HomingPlan* homing);

}  // namespace seactl::hal::epos
