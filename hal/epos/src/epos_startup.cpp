// The EPOS master's start-up plan (epos_startup.h): what it writes and reads, as data.
#include "seactl/hal/epos/epos_startup.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo_client.h"
#include "seactl/hal/epos/epos_homing.h"
#include "seactl/hal/epos/epos_objects.h"

namespace seactl::hal::epos {

namespace {

using canopen::SdoRead;
using canopen::SdoWrite;

constexpr double kRpmPerRadPerS = 60.0 / (2.0 * std::numbers::pi);

std::uint32_t rpm_per_s(double rad_per_s2) {
  return static_cast<std::uint32_t>(std::lround(rad_per_s2 * kRpmPerRadPerS));
}

std::string number(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

}  // namespace

std::int8_t loop_mode(const config::EposOptions& o, bool torque_axis) {
  if (torque_axis) return kModeCyclicSynchronousTorque;
  return o.device == config::EposDevice::kEpos4 ? kModeCyclicSynchronousVelocity
                                                : kModeProfileVelocity;
}

std::vector<SdoWrite> startup_writes(const config::EposOptions& o, const StartupInputs& in) {
  const bool epos4 = o.device == config::EposDevice::kEpos4;
  std::vector<SdoWrite> w;
  // Heartbeats: the drive's own, and its consumer of ours. On the loss of ours the drive quick
  // stops (0x6007 = 3, CiA 402 "quick stop"): the motor ramps to rest at 0x6085 and stays under
  // control (0x605A = 6: quick stop active at standstill). Disable voltage (2) would leave the
  // motor free, and a patient pushing on a back-drivable ballscrew would move it; a fault (1)
  // would do the same after its reaction. With the SRPAR's velocity source at rest the spring
  // holds the ankle where it is: no motion the controller did not command continues.
  w.push_back({od::kProducerHeartbeat, 0, 2, static_cast<std::uint32_t>(o.drive_heartbeat_ms),
               "the drive's heartbeat every " + std::to_string(o.drive_heartbeat_ms) + " ms"});
  w.push_back({od::kConsumerHeartbeat, 1, 4,
               (static_cast<std::uint32_t>(o.master_node_id) << 16) |
                   static_cast<std::uint32_t>(o.drive_heartbeat_consumer_ms),
               "the drive watches node " + std::to_string(o.master_node_id) + "'s heartbeat, " +
                   std::to_string(o.drive_heartbeat_consumer_ms) + " ms"});
  w.push_back({od::kAbortConnectionOption, 0, 2, 3, "quick stop when our heartbeat is lost"});
  if (epos4) {
    // The EPOS2 has no 0x605A: its quick stop always ends in switch on disabled.
    w.push_back({od::kQuickStopOption, 0, 2, 6, "quick stop: stay in quick stop active at rest"});
  }
  w.push_back({od::kQuickStopDeceleration, 0, 4, rpm_per_s(in.quick_stop_deceleration),
               "quick-stop deceleration " + number("%.0f rad/s^2 (epos.quick_stop_deceleration)",
                                                   in.quick_stop_deceleration)});
  if (epos4) {
    w.push_back({od::kVelocityUnit, 0, 4, velocity_unit_object(o.velocity_notation),
                 "velocity unit 10^" + std::to_string(o.velocity_notation) + " rpm"});
    w.push_back({od::kInterpolationPeriod, 1, 1, 1, "interpolation period 1 x 10^-3 s"});
    w.push_back({od::kInterpolationPeriod, 2, 1, 0xFD, "interpolation period index -3"});
  } else {
    // PVM ramps every new target at 0x6083/0x6084. The EPOS2's factory 10,000 rpm/s would take
    // 48 ms to reach 50 rad/s; the platform's value is what the current limit allows.
    w.push_back({od::kProfileAcceleration, 0, 4, rpm_per_s(in.profile_acceleration),
                 "PVM profile acceleration"});
    w.push_back({od::kProfileDeceleration, 0, 4, rpm_per_s(in.profile_acceleration),
                 "PVM profile deceleration"});
  }
  const std::int8_t mode = loop_mode(o, in.torque_axis);
  w.push_back({od::kModesOfOperation, 0, 1, static_cast<std::uint8_t>(mode),
               "mode of operation " + std::to_string(mode)});
  const auto node = static_cast<canid_t>(o.node_id);
  for (int n = 2; n <= 4; ++n) {
    w.push_back(canopen::disable_pdo_write(false, n, canopen::kRpdoBase[n - 1] + node));
  }
  for (int n = 3; n <= 4; ++n) {
    w.push_back(canopen::disable_pdo_write(true, n, canopen::kTpdoBase[n - 1] + node));
  }
  for (const canopen::PdoConfig& p : in.pdos) {
    for (SdoWrite& x : canopen::pdo_writes(p)) w.push_back(std::move(x));
  }
  return w;
}

std::vector<SdoWrite> homing_writes(const HomingPlan& plan, config::EposDevice device) {
  const bool epos4 = device == config::EposDevice::kEpos4;
  const auto u32 = [](std::int32_t v) { return static_cast<std::uint32_t>(v); };
  std::vector<SdoWrite> w{{od::kHomingMethod, 0, 1, static_cast<std::uint8_t>(plan.method),
                           "homing method " + std::to_string(plan.method)}};
  const bool actual_position =
      plan.method == kHomingActualPositionEpos4 || plan.method == kHomingActualPositionEpos2;
  if (!actual_position) {
    // The hard-stop methods: the search and the move back to neutral (the actual-position
    // method uses none of these: the position where the drive stands becomes the home position).
    w.push_back({od::kHomingSpeeds, 1, 4, plan.search_speed,
                 "homing search speed (epos.homing.search_speed)"});
    w.push_back(
        {od::kHomingSpeeds, 2, 4, plan.zero_speed, "homing zero speed (epos.homing.zero_speed)"});
    w.push_back({od::kHomingAcceleration, 0, 4, plan.acceleration,
                 "homing acceleration (epos.homing.acceleration)"});
    w.push_back({epos4 ? od::kHomeOffsetMoveDistanceEpos4 : od::kHomeOffsetEpos2, 0, 4,
                 u32(plan.home_offset), "home offset: from the stop back to neutral"});
    w.push_back({epos4 ? od::kHomingCurrentThresholdEpos4 : od::kHomingCurrentThresholdEpos2, 0, 2,
                 plan.current_threshold,
                 "homing current threshold (epos.homing.current_threshold)"});
  }
  w.push_back({epos4 ? od::kHomePositionEpos4 : od::kHomePositionEpos2, 0, 4,
               u32(plan.home_position), "home position: what neutral reads"});
  return w;
}

std::pair<std::uint16_t, std::uint8_t> error_code_object(config::EposDevice device) {
  return device == config::EposDevice::kEpos4
             ? std::pair<std::uint16_t, std::uint8_t>{od::kErrorCode, 0}
             : std::pair<std::uint16_t, std::uint8_t>{od::kErrorHistory, 1};
}

std::vector<SdoRead> startup_reads(const config::EposOptions& o, bool torque_axis) {
  const auto [ei, es] = error_code_object(o.device);
  std::vector<SdoRead> r{
      {od::kDeviceType, 0, "device type: a CiA 402 drive"},
      {od::kIdentity, 1, "vendor ID"},
      {od::kIdentity, 2, "product code"},
      {od::kDeviceName, 0, "device name", true},
      {od::kModesOfOperationDisplay, 0, "the mode in force"},
      {od::kStatusword, 0, "the CiA 402 state"},
      {ei, es, "the drive's error code after a fault"},
  };
  if (torque_axis) r.push_back({od::kMotorRatedTorque, 0, "0x6076: the per-mille torque unit"});
  return r;
}

std::string check_startup(const canopen::DeviceDescription& d, const config::EposOptions& o,
                          const StartupInputs& in, const HomingPlan* homing) {
  std::vector<SdoWrite> writes = startup_writes(o, in);
  if (homing && homing->method != 0) {
    for (SdoWrite& w : homing_writes(*homing, o.device)) writes.push_back(std::move(w));
    writes.push_back({od::kModesOfOperation, 0, 1, static_cast<std::uint8_t>(kModeHoming),
                      "mode of operation 6 (homing)"});
  }
  const std::vector<SdoRead> reads = startup_reads(o, in.torque_axis);
  std::string why = canopen::check_plan(d, writes, reads);
  if (!why.empty()) return why;
  // The PDO layout: each entry exists, is mappable, has the mapped size; an RPDO's is writable.
  for (const canopen::PdoConfig& p : in.pdos) {
    const std::string pdo = std::string(p.transmit ? "TPDO" : "RPDO") + std::to_string(p.number);
    for (const canopen::PdoEntry& e : p.entries) {
      const canopen::ObjectDescription* x = d.find(e.index, e.subindex);
      const std::string what = "the master maps " + canopen::object_name(e.index, e.subindex) +
                               " (" + std::to_string(e.bits) + " bits) into " + pdo + ", but " +
                               d.title() + " ";
      if (!x) return what + "has no such object";
      if (!x->pdo_mappable) {
        return what + "holds " + canopen::describe_entry(d, e.index, e.subindex) +
               ": not PDO-mappable";
      }
      if (canopen::size_of(x->type) * 8 != e.bits) {
        return what + "holds " + canopen::describe_entry(d, e.index, e.subindex) + ": " +
               std::to_string(canopen::size_of(x->type) * 8) + " bits";
      }
      if (!p.transmit &&
          (x->access == canopen::Access::kRo || x->access == canopen::Access::kConst)) {
        return what + "holds " + canopen::describe_entry(d, e.index, e.subindex) +
               ": read only, it cannot be received";
      }
    }
  }
  // The command object's range must hold the largest command the loop may send.
  const std::uint16_t command = in.torque_axis ? od::kTargetTorque : od::kTargetVelocity;
  if (const canopen::ObjectDescription* x = d.find(command, 0); x && in.command_per_unit > 0.0) {
    const double units = std::ceil(in.max_command / in.command_per_unit);
    if ((x->high && units > static_cast<double>(*x->high)) ||
        (x->low && -units < static_cast<double>(*x->low))) {
      return "the loop's largest command " +
             number(in.torque_axis ? "%.2f N m" : "%.1f rad/s", in.max_command) + " is " +
             number("%.0f", units) + " units of " + canopen::describe_entry(d, command, 0) +
             " in " + d.title() +
             (in.torque_axis
                  ? std::string()
                  : ", with epos.velocity_notation " + std::to_string(o.velocity_notation) +
                        " (10^n rpm): choose a coarser notation (-1: 0.1 rpm)");
    }
  }
  return {};
}

}  // namespace seactl::hal::epos
