// The rotary joint's EPOS4 in Cyclic Synchronous Torque (mode 10): the torque axis's PDO
// layout, its units, and the EposBackend pieces that only that axis has (the rest of the
// CANopen master is shared with the SRPAR's velocity axis, epos_backend.cpp).
#include "seactl/hal/epos/epos_torque_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/epos_objects.h"

namespace seactl::hal::epos {

TorqueUnits TorqueUnits::of(const RotaryJoint& j) {
  TorqueUnits u;
  u.per_mille = j.gear_ratio * j.motor_rated_torque * 1e-3;
  u.amperes_per_torque = 1.0 / (j.gear_ratio * j.motor_torque_constant);
  u.rated_torque_unm = static_cast<std::uint32_t>(std::lround(j.motor_rated_torque * 1e6));
  return u;
}

std::int16_t TorqueUnits::to_target(double torque) const {
  const double v = std::round(torque / per_mille);
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  return static_cast<std::int16_t>(std::clamp(v, lo, hi));
}

std::vector<canopen::PdoConfig> torque_axis_pdos(const config::EposOptions& o) {
  const auto node = static_cast<canid_t>(o.node_id);
  canopen::PdoConfig rpdo1{false,
                           1,
                           canopen::kRpdoBase[0] + node,
                           1,
                           {{od::kControlword, 0, 16}, {od::kTargetTorque, 0, 16}}};
  canopen::PdoConfig tpdo1{
      true,
      1,
      canopen::kTpdoBase[0] + node,
      1,
      {{od::kStatusword, 0, 16}, {od::kPositionActual, 0, 32}, {od::kTorqueActual, 0, 16}}};
  canopen::PdoConfig tpdo2{
      true,
      2,
      canopen::kTpdoBase[1] + node,
      1,
      {{od::kAdditionalPositionActual, od::kLinkEncoderSensor, 32}, {od::kVelocityActual, 0, 32}}};
  std::vector<canopen::PdoConfig> pdos{rpdo1, tpdo1, tpdo2};
  add_emergency_stop_pdo(o, pdos);
  return pdos;
}

EposBackend::EposBackend(const config::RotaryRig& rig, const config::EposOptions& options,
                         bool lockstep)
    : o_(options),
      ts_(rig.joint.sample_time),
      lockstep_(lockstep),
      axis_(EposAxis::kTorque),
      torque_units_(TorqueUnits::of(rig.joint)),
      torque_constant_(rig.joint.gear_ratio * rig.joint.motor_torque_constant),
      profile_acceleration_(0.0),  // PVM only
      velocity_scale_(rad_per_s_per_unit(options.velocity_notation)),
      pdos_(torque_axis_pdos(options)),
      drive_(*this, rig.joint.max_torque, EposAxis::kTorque),
      encoder_(*this, rig.joint.motor_encoder.counts_per_rev),
      link_(std::in_place, *this, rig.joint.link_encoder.counts_per_rev),
      components_{&drive_, &encoder_, &*link_, nullptr} {
  init_emergency_stop();
  if (options.device != config::EposDevice::kEpos4) {
    throw std::invalid_argument("EposBackend: the torque axis (CST, mode 10) needs an EPOS4");
  }
  init_cycle_counts(rig.joint.sample_time);
  // 0x6085 by default: the deceleration the drive's torque limit gives the motor shaft,
  // max_torque / J_m at theta times N.
  init_startup(options.quick_stop_deceleration.value_or(
                   rig.joint.max_torque / rig.joint.motor_inertia * rig.joint.gear_ratio),
               rig.joint.max_torque, torque_units_.per_mille);
}

void EposBackend::check_rated_torque() {
  // Every torque on the bus is per mille of 0x6076: a drive whose motor data disagree with the
  // joint file would scale every command by their ratio. Refuse it, naming both.
  const std::uint32_t drive = sdo_->upload_u32(od::kMotorRatedTorque, 0);
  if (drive != torque_units_.rated_torque_unm) {
    throw std::runtime_error(
        "node " + std::to_string(o_.node_id) + ": 0x6076 (motor rated torque) is " +
        std::to_string(drive) + " uN m, the joint file's drive.motor_rated_torque is " +
        std::to_string(torque_units_.rated_torque_unm) +
        " uN m: every per-mille torque would be off by their ratio (set the motor data in EPOS "
        "Studio, or correct the joint file)");
  }
}

void EposBackend::decode_torque_tpdo2(const can::Frame& f) {
  const auto pos = static_cast<std::int32_t>(canopen::unpack(f.data, 0, 4));
  if (have_link_position_) {
    link_counts_ += static_cast<std::int32_t>(static_cast<std::uint32_t>(pos) -
                                              static_cast<std::uint32_t>(link_position_));
  } else {
    link_counts_ = pos;
    have_link_position_ = true;
  }
  link_position_ = pos;
  velocity_raw_ = static_cast<std::int32_t>(canopen::unpack(f.data, 4, 4));
}

HalStatus EposLinkEncoder::read(EncoderSample& s) {
  if (!active()) return HalStatus::kNotActive;
  b_.pump();
  const HalStatus link = b_.link_status();
  if (link != HalStatus::kOk) return link;
  s.counts = b_.link_counts_;
  s.angle = static_cast<double>(b_.link_counts_) * radians_per_count();
  s.sample = b_.tpdo2_cycle_;
  return HalStatus::kOk;
}

}  // namespace seactl::hal::epos
