#pragma once

// The rotary joint's EPOS4 in Cyclic Synchronous Torque (CiA 402 mode 10): its PDO layout and
// the unit conversions at the HAL edge, from the joint file (README, "EPOS backend"). Pure.

#include <cstdint>
#include <vector>

#include "seactl/config/epos_options.h"
#include "seactl/hal/canopen/pdo.h"
#include "seactl/model/rotary_joint.h"

namespace seactl::hal::epos {

namespace od {
/// CiA 402 additional position actual values [inc]: :01..:03 one per sensor slot of the EPOS4;
/// :02 is sensor 2 (digital incremental encoder 2 or SSI absolute), the link encoder here.
constexpr std::uint16_t kAdditionalPositionActual = 0x60E4;
constexpr std::uint8_t kLinkEncoderSensor = 2;
}  // namespace od

/// The torques of one joint in the drive's units. 0x6071 (target) and 0x6077 (actual) are
/// INTEGER16 per mille of 0x6076, the motor's rated torque at the motor shaft [uN m]; the loop's
/// torque acts on theta, after the gear: tau = N T_motor.
///
/// 0x6076 is in micro-newton metres on the EPOS4: maxon's DCF of the EPOS4 Module 50/15 (fw
/// 0x0170) holds 0x6076 = 512,871 for a motor with 0x3001:05 torque constant 107,746 (uN m/A)
/// and 0x3001:01 nominal current 4,760 mA: 107,746 x 4.760 = 512,871. (An earlier reading as
/// mN m was found by the independent drive, tools/canopen_peer/strict_epos.py.)
struct TorqueUnits {
  double per_mille = 0.0;  ///< [N m] at theta per unit of 0x6071 / 0x6077: N T_rated / 1000
  double amperes_per_torque = 0.0;     ///< motor current per N m at theta: 1 / (N K_t) [A/(N m)]
  std::uint32_t rated_torque_unm = 0;  ///< 0x6076 as the joint file gives it [uN m]

  static TorqueUnits of(const RotaryJoint& joint);
  /// The nearest per-mille value, clamped to INTEGER16 (the loader keeps max_torque inside it).
  std::int16_t to_target(double torque) const;
  double to_torque(std::int16_t value) const { return value * per_mille; }
};

/// The PDO layout of one torque axis: 4 frames per cycle with SYNC (README, "EPOS backend").
///   RPDO1: controlword 0x6040 (16) + target torque 0x6071 (16)                      4 bytes
///   TPDO1: statusword 0x6041 (16) + position actual 0x6064 (32) + torque actual 0x6077 (16)
///                                                                                   8 bytes
///   TPDO2: link encoder 0x60E4:02 (32) + velocity actual 0x606C (32)                8 bytes
std::vector<canopen::PdoConfig> torque_axis_pdos(const config::EposOptions& o);

}  // namespace seactl::hal::epos
