#pragma once

// Homing the SRPAR's motor encoder on a maxon EPOS (CiA 402 homing mode 6) and the plausibility
// check that follows it: the objects, the conversions from the ankle's SI units to the drive's,
// and the homing bits of the statusword. Pure; the backend runs the sequence (epos_homing.cpp).

#include <cstdint>
#include <string>

#include "seactl/config/epos_options.h"
#include "seactl/model/srpar_platform.h"
#include "seactl/model/urdf_joint.h"

namespace seactl::hal::epos {

namespace od {
/// The move from the homing position back to neutral [inc]: the EPOS4's "home offset move
/// distance" 0x30B1 (it has no 0x607C), the EPOS2's "home offset" 0x607C.
constexpr std::uint16_t kHomeOffsetMoveDistanceEpos4 = 0x30B1;
constexpr std::uint16_t kHomeOffsetEpos2 = 0x607C;
constexpr std::uint16_t kHomingMethod = 0x6098;
constexpr std::uint16_t kHomingSpeeds = 0x6099;  ///< :01 switch search, :02 zero search
constexpr std::uint16_t kHomingAcceleration = 0x609A;
constexpr std::uint16_t kHomePositionEpos4 = 0x30B0;            ///< [inc] the position set at home
constexpr std::uint16_t kHomingCurrentThresholdEpos4 = 0x30B2;  ///< [mA], UNSIGNED16 0..30000
constexpr std::uint16_t kHomingCurrentThresholdEpos2 = 0x2080;  ///< [mA], UNSIGNED16
constexpr std::uint16_t kHomePositionEpos2 = 0x2081;            ///< [inc]
}  // namespace od

constexpr std::int8_t kModeHoming = 6;

/// 0x6098 codes (maxon EPOS4 and EPOS2 firmware specifications, CiA 402 homing mode).
constexpr std::int8_t kHomingCurrentThresholdPositive = -3;
constexpr std::int8_t kHomingCurrentThresholdNegative = -4;
constexpr std::int8_t kHomingActualPositionEpos4 = 37;
constexpr std::int8_t kHomingActualPositionEpos2 = 35;

/// Statusword bits of homing mode: 10 target reached, 12 homing attained, 13 homing error.
namespace homing_status {
constexpr std::uint16_t kTargetReached = 1u << 10;
constexpr std::uint16_t kAttained = 1u << 12;
constexpr std::uint16_t kError = 1u << 13;
}  // namespace homing_status
/// Controlword bit 4 starts homing on its rising edge; bit 8 halts it.
constexpr std::uint16_t kControlwordHomingStart = 1u << 4;
constexpr std::uint16_t kControlwordHalt = 1u << 8;

/// Motor encoder increments per radian of the ankle (phi_l = X_w / J with the spring relaxed,
/// X_w = phi_m / (rho N_p)): J rho N_p counts_per_rev / (2 pi). SRPAR: 48,000 inc/rad.
double counts_per_ankle_radian(const SrparPlatform& p);

/// What the backend writes for a homing, in the drive's units.
struct HomingPlan {
  std::int8_t method = 0;               ///< 0x6098
  double stop_angle = 0.0;              ///< [rad] of the ankle (the hard-stop methods)
  std::int32_t home_offset = 0;         ///< 0x30B1 / 0x607C [inc]: from the stop to neutral
  std::int32_t home_position = 0;       ///< 0x30B0 / 0x2081 [inc]: neutral reads this
  std::uint32_t search_speed = 0;       ///< 0x6099:01 [velocity unit]
  std::uint32_t zero_speed = 0;         ///< 0x6099:02 [velocity unit]
  std::uint32_t acceleration = 0;       ///< 0x609A [rpm/s]
  std::uint16_t current_threshold = 0;  ///< 0x30B2 / 0x2080 [mA], UNSIGNED16 on both
  /// Where a hard-stop homing leaves the zero, for the report: the spring is compressed
  /// against the stop until the current reaches the threshold, (K_t i - C_m w) rho N_p / K_s,
  /// which the drive counts as travel: phi_l reads this much [rad] toward the stop's side.
  double expected_error = 0.0;
};

/// The plan for `method` (the options' one unless a restart overrides it). Throws
/// std::invalid_argument naming the key for a stop outside the URDF range or on the wrong
/// side, or a current threshold above the platform's current limit.
HomingPlan plan_homing(const SrparPlatform& platform, const UrdfJoint& ankle,
                       const config::EposOptions& options, config::EposHomingMethod method);

/// What the plausibility check measured (and, for the report, how homing went).
struct HomeReport {
  bool done = false;
  config::EposHomingMethod method = config::EposHomingMethod::kNone;
  bool restored = false;          ///< the zero was restored after a power cycle
  double homing_time = 0.0;       ///< [s] from the homing start to homing attained
  double ankle_angle = 0.0;       ///< mean phi_l over the check window [rad]
  double motion = 0.0;            ///< max - min of phi_l over it [rad]
  double max_spring_force = 0.0;  ///< max |F_s| over it [N]
  double expected_error = 0.0;    ///< HomingPlan::expected_error
  double homing_max_force = 0.0;  ///< max |F_s| while the drive homed [N]
  std::uint64_t syncs = 0;        ///< SYNCs homing and the check sent before the loop
};

/// Two report lines ("homing", "home check") once the check has passed; empty before.
std::string home_report_line(const HomeReport& r);

/// The check's verdict: empty if the rig may go on, else the reason, naming the key.
std::string judge_home_check(const HomeReport& r, const UrdfJoint& ankle,
                             const config::EposHomeCheckOptions& o, config::EposHomingMethod m);

}  // namespace seactl::hal::epos
