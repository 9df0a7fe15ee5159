#pragma once

// The EPOS objects this backend uses (maxon EPOS4 / EPOS2 firmware specifications; CiA 402),
// the PDO layout of one axis, and the unit conversions at the HAL edge. Pure.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "seactl/config/epos_options.h"
#include "seactl/hal/canopen/pdo.h"

namespace seactl::hal::epos {

namespace od {
constexpr std::uint16_t kDeviceType = 0x1000;  ///< 0x00020192: CiA 402 servo drive
constexpr std::uint16_t kErrorRegister = 0x1001;
constexpr std::uint16_t kDeviceName = 0x1008;
constexpr std::uint16_t kErrorHistory = 0x1003;       ///< :01 the newest error (EPOS2: no 0x603F)
constexpr std::uint16_t kConsumerHeartbeat = 0x1016;  ///< :01 = (node << 16) | time [ms]
constexpr std::uint16_t kProducerHeartbeat = 0x1017;  ///< [ms]
constexpr std::uint16_t kIdentity = 0x1018;  ///< :01 vendor, :02 product, :03 revision, :04 serial
constexpr std::uint16_t kCurrentActualEpos4 = 0x30D1;  ///< :02 current actual value [mA], int32
constexpr std::uint16_t kAnalogInputEpos4 = 0x3160;    ///< :01 analog input 1 voltage [mV], int16
constexpr std::uint16_t kAnalogInputEpos2 = 0x207C;    ///< :01 analog input 1 [mV], int16
constexpr std::uint16_t kErrorCode = 0x603F;
constexpr std::uint16_t kControlword = 0x6040;
constexpr std::uint16_t kStatusword = 0x6041;
constexpr std::uint16_t kQuickStopOption = 0x605A;
constexpr std::uint16_t kAbortConnectionOption = 0x6007;  ///< 3: quick stop on heartbeat loss
constexpr std::uint16_t kModesOfOperation = 0x6060;
constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
constexpr std::uint16_t kPositionActual = 0x6064;  ///< [inc]
constexpr std::uint16_t kVelocityActual = 0x606C;  ///< [10^n rpm]
constexpr std::uint16_t kTargetTorque = 0x6071;    ///< [per mille of 0x6076]
constexpr std::uint16_t kMotorRatedTorque = 0x6076;
constexpr std::uint16_t kTorqueActual = 0x6077;
constexpr std::uint16_t kCurrentActualEpos2 = 0x6078;   ///< [mA], int16
constexpr std::uint16_t kInterpolationPeriod = 0x60C2;  ///< :01 value, :02 index (10^x s)
constexpr std::uint16_t kTargetVelocity = 0x60FF;
constexpr std::uint16_t kProfileAcceleration = 0x6083;    ///< PVM [rpm/s] (EPOS2)
constexpr std::uint16_t kProfileDeceleration = 0x6084;    ///< PVM [rpm/s] (EPOS2)
constexpr std::uint16_t kQuickStopDeceleration = 0x6085;  ///< [rpm/s]
constexpr std::uint16_t kDigitalInputs = 0x60FD;          ///< EPOS4 (CiA 402 bit layout)
/// EPOS2: :01 digital input functionalities state (UNSIGNED16), PDO-mappable.
constexpr std::uint16_t kDigitalInputFunctionalitiesEpos2 = 0x2071;
constexpr std::uint16_t kVelocityUnit = 0x60A9;  ///< SI unit velocity
constexpr std::uint16_t kSupportedDriveModes = 0x6502;
}  // namespace od

constexpr std::uint32_t kCia402DeviceType = 0x00020192;
constexpr std::uint32_t kMaxonVendorId = 0x000000FB;

/// Modes of operation (0x6060).
constexpr std::int8_t kModeProfileVelocity = 3;
constexpr std::int8_t kModeCyclicSynchronousVelocity = 9;
constexpr std::int8_t kModeCyclicSynchronousTorque = 10;

/// 0x60A9 for a velocity unit of 10^n rpm (n = 0..-3): prefix byte n, then "rev/min" (0xB4 0x47).
constexpr std::uint32_t velocity_unit_object(int notation) {
  return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(static_cast<std::int8_t>(notation)))
          << 24) |
         0x00B44700u;
}

/// [rad/s] per unit of 0x60FF/0x606C with notation n.
inline double rad_per_s_per_unit(int notation) {
  return 2.0 * std::numbers::pi / 60.0 * std::pow(10.0, notation);
}

/// The PDO layout of one velocity axis: 4 frames per cycle with SYNC (README, rig-PC guide).
///   RPDO1: controlword 0x6040 (16) + target velocity 0x60FF (32)               6 bytes
///   TPDO1: statusword 0x6041 (16) + position actual 0x6064 (32) + analog (16)  8 bytes
///   TPDO2: velocity actual 0x606C (32) + current actual (32 EPOS4 / 16 EPOS2)  8 / 6 bytes
std::vector<canopen::PdoConfig> velocity_axis_pdos(const config::EposOptions& o);

/// The object that carries the drive's digital inputs (epos.emergency_stop_input): 0x60FD
/// (EPOS4, 32 bits) or 0x2071:01 (EPOS2, 16 bits).
canopen::PdoEntry digital_inputs_entry(config::EposDevice device);
/// TPDO3, on every SYNC, with the digital inputs alone, when an emergency-stop input is
/// configured (one more frame a cycle, 4 or 2 bytes): appended to either axis's layout.
void add_emergency_stop_pdo(const config::EposOptions& o, std::vector<canopen::PdoConfig>& pdos);

}  // namespace seactl::hal::epos
