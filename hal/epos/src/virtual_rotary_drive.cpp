// The virtual EPOS4's rotary-joint personality: Cyclic Synchronous Torque (mode 10) in front of
// the simulated FourByThree joint. The CANopen side (SDO server, NMT, heartbeats, EMCY, PDOs,
// the CiA 402 state machine, fault injection) is the SRPAR drive's (virtual_epos.cpp); what
// differs is the plant, the objects the joint's sensors fill, and what the RPDO commands.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/epos_torque_axis.h"
#include "seactl/hal/epos/virtual_epos.h"

namespace seactl::hal::epos {

VirtualEpos::VirtualEpos(const config::RotaryRig& rig, const config::SimOptions& sim,
                         can::CanBus& bus, VirtualEposOptions options)
    : sim_options_(sim),
      bus_(bus),
      o_(std::move(options)),
      rotary_rig_(rig),
      ts_(rig.joint.sample_time) {
  // Homing is the SRPAR drive's (mode 6 is refused here): its faults would inject nothing.
  for (const VirtualEposFault& f : o_.faults) {
    if (f.kind == VirtualEposFault::Kind::kEncoderOffset ||
        f.kind == VirtualEposFault::Kind::kHomingError) {
      throw std::invalid_argument(
          "virtual-epos: the faults encoder-offset and homing-error are the SRPAR drive's "
          "(homing); the rotary joint's torque drive is not homed");
    }
  }
  // The drive samples its sensors at each SYNC and applies the RPDO it had before it: the
  // CANopen exchange makes the one sample of delay, the plant adds none of its own.
  sim_options_.measurement_delay = 0;
  sim_options_.command_delay = 0;
  rotary_ = std::make_unique<sim::RotarySimBackend>(rotary_rig_, sim_options_);
  rotary_->configure_all();
  rotary_->activate_all();
  plant_backend_ = rotary_.get();
  sim_drive_ = &rotary_->sim_drive();
  sync_to_rpdo_us_.reserve(1 << 17);
  rpdo_to_sync_us_.reserve(1 << 17);
  sync_interval_us_.reserve(1 << 17);
  boot(true);
}

void VirtualEpos::build_rotary_dictionary() {
  using canopen::Access;
  // The motor data as EPOS Studio stored them: 0x6076 [uN m] from the joint file.
  od_.set(od::kMotorRatedTorque, 0, TorqueUnits::of(rotary_rig_.joint).rated_torque_unm);
  od_.add(od::kAdditionalPositionActual, 0, 1, Access::kConst, 3);
  for (std::uint8_t s = 1; s <= 3; ++s) {
    od_.add(od::kAdditionalPositionActual, s, 4, Access::kRo, 0, true);
  }
}

void VirtualEpos::refresh_rotary_measurements() {
  EncoderSample motor, link;
  DriveStatus ds;
  rotary_->motor_encoder().read(motor);
  rotary_->link_encoder()->read(link);
  sim_drive_->read(ds);
  const RotaryJoint& j = rotary_rig_.joint;
  // Torques per mille of the rated torque this drive holds in 0x6076 (what the master checked).
  const double rated =
      std::max<std::uint32_t>(1, od_.get(od::kMotorRatedTorque, 0)) * 1e-6;  // [uN m]
  const double per_mille = j.gear_ratio * rated * 1e-3;
  const double scale =
      rad_per_s_per_unit(static_cast<std::int8_t>(od_.get(od::kVelocityUnit, 0) >> 24));
  od_.set(od::kPositionActual, 0,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(motor.counts)));
  od_.set(od::kAdditionalPositionActual, od::kLinkEncoderSensor,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(link.counts)));
  od_.set(od::kVelocityActual, 0,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(ds.velocity / scale))));
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  od_.set(od::kTorqueActual, 0,
          static_cast<std::uint16_t>(
              static_cast<std::int16_t>(std::clamp(std::round(ds.torque / per_mille), lo, hi))));
  // The current the torque took (unit-gain current loop): tau / (N K_t).
  const auto ma = static_cast<std::int32_t>(
      std::lround(ds.torque / (j.gear_ratio * j.motor_torque_constant) * 1e3));
  od_.set(od::kCurrentActualEpos4, 1, static_cast<std::uint32_t>(ma));
  od_.set(od::kCurrentActualEpos4, 2, static_cast<std::uint32_t>(ma));
}

void VirtualEpos::apply_target_torque() {
  // 0x6071 [per mille of 0x6076 at the motor shaft] to the torque at theta, N T_motor.
  const double rated =
      std::max<std::uint32_t>(1, od_.get(od::kMotorRatedTorque, 0)) * 1e-6;  // [uN m]
  const double per_mille = rotary_rig_.joint.gear_ratio * rated * 1e-3;
  sim_drive_->write({od_.get_signed(od::kTargetTorque, 0) * per_mille});
}

}  // namespace seactl::hal::epos
