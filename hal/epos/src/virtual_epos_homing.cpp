// The virtual EPOS4's homing mode (CiA 402 mode 6): actual-position homing, and the current-
// threshold methods against the platform's hard stops. The simulated SRPAR has no end stop of
// its own: the drive takes the platform reaching the URDF limit (its true angle) for the current
// threshold, i.e. a rigid stop found at the instant of contact (a real stop also compresses the
// spring until the current reaches the threshold: HomingPlan::expected_error).
#include <cmath>
#include <cstdio>
#include <numbers>

#include "seactl/hal/epos/epos_homing.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/virtual_epos.h"

namespace seactl::hal::epos {

using canopen::Access;
using canopen::cia402::State;

void VirtualEpos::add_homing_objects() {
  od_.add(od::kHomingMethod, 0, 1, Access::kRw, static_cast<std::uint8_t>(7));
  od_.add(od::kHomingSpeeds, 0, 1, Access::kConst, 2);
  od_.add(od::kHomingSpeeds, 1, 4, Access::kRw, 100);  // maxon's defaults
  od_.add(od::kHomingSpeeds, 2, 4, Access::kRw, 10);
  od_.add(od::kHomingAcceleration, 0, 4, Access::kRw, 1000);  // [rpm/s]
  od_.add(od::kHomeOffsetMoveDistanceEpos4, 0, 4, Access::kRw, 0);
  od_.add(od::kHomePositionEpos4, 0, 4, Access::kRw, 0);
  od_.add(od::kHomingCurrentThresholdEpos4, 0, 2, Access::kRw, 500);  // [mA]
  // The EPOS2's, so that a master configured for either meets its objects (the description the
  // drive conforms to keeps one device's).
  od_.add(od::kHomeOffsetEpos2, 0, 4, Access::kRw, 0);
  od_.add(od::kHomingCurrentThresholdEpos2, 0, 2, Access::kRw, 500);
  od_.add(od::kHomePositionEpos2, 0, 4, Access::kRw, 0);
}

std::int32_t VirtualEpos::home_offset() const {
  return od_.find(od::kHomeOffsetMoveDistanceEpos4, 0)
             ? od_.get_signed(od::kHomeOffsetMoveDistanceEpos4, 0)
             : od_.get_signed(od::kHomeOffsetEpos2, 0);
}

std::int64_t VirtualEpos::raw_counts() const {
  EncoderSample enc;
  sim_->motor_encoder().read(enc);
  return enc.counts;
}

void VirtualEpos::set_counter(std::int64_t value) { position_offset_ = value - raw_counts(); }

void VirtualEpos::step_homing() {
  using Phase = Homing::Phase;
  const std::uint16_t word = last_controlword_;
  const bool bit4 = (word & kControlwordHomingStart) != 0;
  const bool rising = bit4 && !homing_.bit4;
  homing_.bit4 = bit4;
  const bool enabled = state_ == State::kOperationEnabled;
  const bool moving = homing_.phase == Phase::kSearch || homing_.phase == Phase::kOffsetMove;
  const std::int64_t counter = raw_counts() + position_offset_;
  const auto method = static_cast<std::int8_t>(od_.get(od::kHomingMethod, 0));
  char text[160];
  if (enabled && rising && !moving) {
    homing_.syncs = 0;
    homing_.command = 0.0;
    if (fault_active(VirtualEposFault::Kind::kHomingError)) {
      homing_.phase = Phase::kError;
      event("homing error (injected)");
    } else if (method == kHomingActualPositionEpos4 || method == kHomingActualPositionEpos2) {
      const auto home = static_cast<std::int32_t>(od_.get(
          method == kHomingActualPositionEpos4 ? od::kHomePositionEpos4 : od::kHomePositionEpos2,
          0));
      set_counter(home);
      homing_.phase = Phase::kAttained;
      std::snprintf(text, sizeof(text), "homing (actual position): counter set to %d", home);
      event(text);
    } else if (method == kHomingCurrentThresholdNegative ||
               method == kHomingCurrentThresholdPositive) {
      homing_.direction = method == kHomingCurrentThresholdNegative ? -1 : 1;
      homing_.phase = Phase::kSearch;
      std::snprintf(text, sizeof(text), "homing (method %d): searching the %s stop", method,
                    homing_.direction < 0 ? "lower" : "upper");
      event(text);
    } else {
      homing_.phase = Phase::kError;
      std::snprintf(text, sizeof(text), "homing method %d not simulated: homing error", method);
      event(text);
    }
  } else if (moving && (!enabled || !bit4)) {
    homing_.phase = Phase::kIdle;  // bit 4 low or the drive disabled: homing interrupted
    homing_.command = 0.0;
  }
  const double unit =
      rad_per_s_per_unit(static_cast<std::int8_t>(od_.get(od::kVelocityUnit, 0) >> 24));
  const double acc = std::max(1.0, static_cast<double>(od_.get(od::kHomingAcceleration, 0))) * 2.0 *
                     std::numbers::pi / 60.0;
  const double rad_per_count =
      2.0 * std::numbers::pi / static_cast<double>(rig_.platform.motor_encoder.counts_per_rev);
  double target = 0.0;
  if (homing_.phase == Phase::kSearch) {
    ++homing_.syncs;
    target = homing_.direction * static_cast<double>(od_.get(od::kHomingSpeeds, 1)) * unit;
    const double angle = sim_->ground_truth()->angle;
    if ((homing_.direction < 0 && angle <= rig_.ankle.lower) ||
        (homing_.direction > 0 && angle >= rig_.ankle.upper)) {
      homing_.target = counter + home_offset();
      homing_.phase = Phase::kOffsetMove;
      std::snprintf(text, sizeof(text),
                    "homing: hard stop at phi_l %.4f rad after %llu SYNCs (counter %lld); "
                    "offset move of %d inc",
                    angle, static_cast<unsigned long long>(homing_.syncs),
                    static_cast<long long>(counter), static_cast<int>(home_offset()));
      event(text);
      target = 0.0;
    }
  } else if (homing_.phase == Phase::kOffsetMove) {
    const double rest = static_cast<double>(homing_.target - counter) * rad_per_count;
    const double speed = static_cast<double>(od_.get(od::kHomingSpeeds, 2)) * unit;
    // Toward the target at the zero-search speed, braking at the homing acceleration.
    target = std::copysign(std::min(speed, std::sqrt(2.0 * acc * std::abs(rest))), rest);
    if (std::abs(homing_.target - counter) <= 1 && std::abs(homing_.command) < acc * ts_ * 2.0) {
      const auto home = static_cast<std::int32_t>(od_.get(od::kHomePositionEpos4, 0));
      set_counter(home);
      homing_.phase = Phase::kAttained;
      target = 0.0;
      homing_.command = 0.0;
      std::snprintf(text, sizeof(text), "homing attained at phi_l %.4f rad: counter set to %d",
                    sim_->ground_truth()->angle, home);
      event(text);
    }
  }
  const double step = acc * ts_;
  homing_.command += std::clamp(target - homing_.command, -step, step);
  if (word & kControlwordHalt) homing_.command = 0.0;
  if (enabled) sim_->sim_drive().write({homing_.command});
  std::uint16_t bits = 0;
  if (homing_.phase == Phase::kAttained)
    bits = homing_status::kAttained | homing_status::kTargetReached;
  if (homing_.phase == Phase::kError) bits = homing_status::kError;
  od_.set(od::kStatusword, 0, canopen::cia402::encode_statusword(state_) | 0x0200 | bits);
}

}  // namespace seactl::hal::epos
