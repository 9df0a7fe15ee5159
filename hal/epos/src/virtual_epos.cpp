#include "seactl/hal/epos/virtual_epos.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "seactl/hal/canopen/pdo.h"
#include "seactl/hal/epos/epos_device_tables.h"
#include "seactl/hal/epos/epos_homing.h"
#include "seactl/hal/epos/epos_objects.h"

namespace seactl::hal::epos {

using canopen::Access;
using canopen::cia402::State;
using Kind = VirtualEposFault::Kind;

std::string_view to_string(Kind k) {
  switch (k) {
    case Kind::kDropTpdo:
      return "drop-tpdo";
    case Kind::kLateTpdo:
      return "late-tpdo";
    case Kind::kEmcy:
      return "emcy";
    case Kind::kHeartbeatLoss:
      return "heartbeat-loss";
    case Kind::kBusOff:
      return "bus-off";
    case Kind::kSdoAbort:
      return "sdo-abort";
    case Kind::kPowerCycle:
      return "power-cycle";
    case Kind::kQuickStop:
      return "quick-stop";
    case Kind::kEncoderOffset:
      return "encoder-offset";
    case Kind::kHomingError:
      return "homing-error";
    case Kind::kEmergencyStopPress:
      return "estop-press";
  }
  return "unknown";
}

namespace {

std::uint64_t parse_number(std::string_view text, std::string_view what, std::string_view whole) {
  int base = 10;
  if (text.starts_with("0x") || text.starts_with("0X")) {
    text.remove_prefix(2);
    base = 16;
  }
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v, base);
  if (text.empty() || ec != std::errc() || p != text.data() + text.size()) {
    throw std::invalid_argument("fault '" + std::string(whole) + "': expected " +
                                std::string(what) + ", got '" + std::string(text) + "'");
  }
  return v;
}

std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

LatencyFigures figures(std::vector<double> v) {
  LatencyFigures f;
  f.count = v.size();
  if (v.empty()) return f;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  f.p50 = at(0.5);
  f.p99 = at(0.99);
  f.max = v.back();
  return f;
}

std::string hex4(std::uint32_t v) {
  char b[12];
  std::snprintf(b, sizeof(b), "0x%04X", static_cast<unsigned>(v));
  return b;
}

}  // namespace

VirtualEposFault parse_virtual_epos_fault(std::string_view text) {
  static constexpr std::pair<std::string_view, Kind> kinds[] = {
      {"drop-tpdo", Kind::kDropTpdo},
      {"late-tpdo", Kind::kLateTpdo},
      {"emcy", Kind::kEmcy},
      {"heartbeat-loss", Kind::kHeartbeatLoss},
      {"bus-off", Kind::kBusOff},
      {"sdo-abort", Kind::kSdoAbort},
      {"power-cycle", Kind::kPowerCycle},
      {"quick-stop", Kind::kQuickStop},
      {"encoder-offset", Kind::kEncoderOffset},
      {"homing-error", Kind::kHomingError},
      {"estop-press", Kind::kEmergencyStopPress}};
  const std::size_t end = text.find_first_of("@:");
  const std::string_view name = text.substr(0, end);
  VirtualEposFault f;
  bool known = false;
  for (const auto& [n, k] : kinds) {
    if (n == name) {
      f.kind = k;
      known = true;
    }
  }
  if (!known) {
    throw std::invalid_argument(
        "fault '" + std::string(text) +
        "': expected drop-tpdo, late-tpdo, emcy, heartbeat-loss, bus-off, "
        "sdo-abort, power-cycle, quick-stop, encoder-offset, homing-error or estop-press");
  }
  std::string_view rest = end == std::string_view::npos ? "" : text.substr(end);
  if (f.kind == Kind::kHomingError) {
    if (!rest.empty()) {
      throw std::invalid_argument("fault '" + std::string(text) + "': homing-error takes nothing");
    }
    return f;
  }
  if (f.kind == Kind::kEncoderOffset) {
    const std::string v(rest.starts_with(":") ? rest.substr(1) : std::string_view{});
    char* e = nullptr;
    f.amount = v.empty() ? 0.0 : std::strtod(v.c_str(), &e);
    if (v.empty() || e != v.c_str() + v.size() || !std::isfinite(f.amount) ||
        std::abs(f.amount) > 10.0) {
      throw std::invalid_argument("fault '" + std::string(text) +
                                  "': expected encoder-offset:RAD (radians of the ankle, "
                                  "|RAD| <= 10)");
    }
    return f;
  }
  if (f.kind == Kind::kSdoAbort) {
    if (!rest.starts_with(":")) {
      throw std::invalid_argument("fault '" + std::string(text) + "': expected sdo-abort:INDEX");
    }
    f.value = static_cast<std::uint32_t>(parse_number(rest.substr(1), "an object index", text));
    if (f.value > 0xFFFF)
      throw std::invalid_argument("fault '" + std::string(text) + "': index above 0xFFFF");
    return f;
  }
  if (!rest.starts_with("@")) {
    throw std::invalid_argument("fault '" + std::string(text) + "': expected " + std::string(name) +
                                "@SYNC (the SYNC count it starts at)");
  }
  rest.remove_prefix(1);
  const std::size_t colon = rest.find(':');
  f.at_sync = parse_number(rest.substr(0, colon), "a SYNC count", text);
  const bool needs_value = f.kind == Kind::kLateTpdo || f.kind == Kind::kEmcy;
  if (colon != std::string_view::npos) {
    if (f.kind != Kind::kDropTpdo && !needs_value) {
      throw std::invalid_argument("fault '" + std::string(text) + "': " + std::string(name) +
                                  " takes no value");
    }
    f.value = static_cast<std::uint32_t>(parse_number(rest.substr(colon + 1), "a value", text));
  } else if (needs_value) {
    throw std::invalid_argument("fault '" + std::string(text) + "': expected " + std::string(name) +
                                (f.kind == Kind::kEmcy ? "@SYNC:CODE" : "@SYNC:MICROSECONDS"));
  }
  if (f.kind == Kind::kEmcy && (f.value == 0 || f.value > 0xFFFF)) {
    throw std::invalid_argument("fault '" + std::string(text) + "': EMCY code 0x0001..0xFFFF");
  }
  return f;
}

VirtualEpos::VirtualEpos(const config::SrparRig& rig, const config::SimOptions& sim,
                         can::CanBus& bus, VirtualEposOptions options)
    : rig_(rig),
      sim_options_(sim),
      bus_(bus),
      o_(std::move(options)),
      ts_(rig.platform.sample_time) {
  // The drive samples its sensors at each SYNC and applies the RPDO it had before it: the
  // CANopen exchange makes the one sample of delay (at SYNC k it sends the state at k, then
  // steps its plant with the command the master computed from the state at k - 1), so the
  // plant adds none of its own. The run file's sim.command_delay is the simulated backend's
  // stand-in for that exchange (run_default.yaml: 1); kept here, it counted the sample twice
  // (the identification over CANopen read 4.078 samples against the simulator's 3.100).
  sim_options_.measurement_delay = 0;
  sim_options_.command_delay = 0;
  sim_ = std::make_unique<sim::SrparSimBackend>(rig_, sim_options_);
  sim_->configure_all();
  sim_->activate_all();
  plant_backend_ = sim_.get();
  sim_drive_ = &sim_->sim_drive();
  sync_to_rpdo_us_.reserve(1 << 17);
  rpdo_to_sync_us_.reserve(1 << 17);
  sync_interval_us_.reserve(1 << 17);
  boot(true);
}

VirtualEpos::~VirtualEpos() = default;

void VirtualEpos::event(const std::string& text) {
  char stamp[32];
  std::snprintf(stamp, sizeof(stamp), "[sync %llu] ",
                static_cast<unsigned long long>(report_.syncs));
  report_.events.push_back(stamp + text);
  if (o_.log) {
    std::fprintf(o_.log, "virtual-epos: %s%s\n", stamp, text.c_str());
    std::fflush(o_.log);
  }
}

void VirtualEpos::send(const can::Frame& f) { bus_.write(f); }

void VirtualEpos::build_dictionary(bool communication_only) {
  const std::uint8_t n = o_.node_id;
  // Communication profile (CiA 301), EPOS4 defaults.
  od_.add(od::kDeviceType, 0, 4, Access::kConst, kCia402DeviceType);
  od_.add(od::kErrorRegister, 0, 1, Access::kRo, 0);
  const canopen::DeviceDescription& d = *o_.description;
  if (!communication_only) {
    od_.add_string(
        od::kDeviceName, 0,
        d.product + " (" + std::string(kVirtualDriveTag) +
            (o_.plant_hash.empty() ? std::string() : " " + o_.plant_hash + " of " + o_.plant_file) +
            ")");
  }
  od_.add(od::kErrorHistory, 0, 1, Access::kRw, 0);
  od_.add(od::kErrorHistory, 1, 4, Access::kRo, 0);
  od_.add(od::kConsumerHeartbeat, 0, 1, Access::kConst, 1);
  od_.add(od::kConsumerHeartbeat, 1, 4, Access::kRw, 0).check =
      [this](std::span<const std::uint8_t> v) {
        if (canopen::get_u32(v.data()) == 0 && consumer_armed_) {
          disarmed_by_master_ = true;  // a master ending its run on purpose
          consumer_armed_ = false;
        }
        return std::uint32_t{0};
      };
  od_.add(od::kProducerHeartbeat, 0, 2, Access::kRw, 0);
  od_.add(od::kIdentity, 0, 1, Access::kConst, 4);
  od_.add(od::kIdentity, 1, 4, Access::kConst, kMaxonVendorId);
  od_.add(od::kIdentity, 2, 4, Access::kConst, d.product_number);
  od_.add(od::kIdentity, 3, 4, Access::kConst, d.revision_number);
  od_.add(od::kIdentity, 4, 4, Access::kConst, 0x5EAC7100 + n);
  for (int p = 0; p < 4; ++p) {
    const auto ri = static_cast<std::uint16_t>(0x1400 + p);
    const auto rm = static_cast<std::uint16_t>(0x1600 + p);
    const auto ti = static_cast<std::uint16_t>(0x1800 + p);
    const auto tm = static_cast<std::uint16_t>(0x1A00 + p);
    od_.add(ri, 0, 1, Access::kConst, 2);
    od_.add(ri, 1, 4, Access::kRw, 0x80000000u | (canopen::kRpdoBase[p] + n));
    od_.add(ri, 2, 1, Access::kRw, 255);
    od_.add(ti, 0, 1, Access::kConst, 3);
    od_.add(ti, 1, 4, Access::kRw, 0x80000000u | (canopen::kTpdoBase[p] + n));
    od_.add(ti, 2, 1, Access::kRw, 255);
    od_.add(ti, 3, 2, Access::kRw, 10);  // inhibit time [100 us]: maxon's default, 1 ms
    for (std::uint16_t m : {rm, tm}) {
      od_.add(m, 0, 1, Access::kRw, 0).check = [this, m](std::span<const std::uint8_t> v) {
        return check_mapping(m, v, 0);
      };
      for (std::uint8_t s = 1; s <= 8; ++s) {
        od_.add(m, s, 4, Access::kRw, 0).check = [this, m, s](std::span<const std::uint8_t> v) {
          return check_mapping(m, v, s);
        };
      }
    }
  }
  if (communication_only) return;
  // Device profile (CiA 402) and the EPOS4 objects the backend uses.
  od_.add(od::kAbortConnectionOption, 0, 2, Access::kRw, 1);
  od_.add(od::kErrorCode, 0, 2, Access::kRo, 0);
  od_.add(od::kControlword, 0, 2, Access::kRw, 0, true).check =
      [this](std::span<const std::uint8_t>) {
        controlword_written_ = true;
        return std::uint32_t{0};
      };
  od_.add(od::kStatusword, 0, 2, Access::kRo, 0, true);
  od_.add(od::kQuickStopOption, 0, 2, Access::kRw, 6);
  od_.add(od::kModesOfOperation, 0, 1, Access::kRw, 0, true).check =
      [this](std::span<const std::uint8_t> v) {
        const auto m = static_cast<std::int8_t>(v[0]);
        // The plant behind this drive: the SRPAR's velocity-mode drive (and its homing), or the
        // rotary joint's torque drive.
        if (rotary_ ? m != kModeCyclicSynchronousTorque
                    : (m != kModeCyclicSynchronousVelocity && m != kModeProfileVelocity &&
                       m != kModeHoming))
          return canopen::sdo_abort::kValueRange;
        od_.set(od::kModesOfOperationDisplay, 0, static_cast<std::uint8_t>(m));
        return std::uint32_t{0};
      };
  od_.add(od::kModesOfOperationDisplay, 0, 1, Access::kRo, 0, true);
  od_.add(od::kPositionActual, 0, 4, Access::kRo, 0, true);
  od_.add(od::kVelocityActual, 0, 4, Access::kRo, 0, true);
  od_.add(od::kTargetVelocity, 0, 4, Access::kRw, 0, true);
  od_.add(od::kTargetTorque, 0, 2, Access::kRw, 0, true);
  od_.add(od::kMotorRatedTorque, 0, 4, Access::kRw, 177000);  // [uN m]: an RE 40's 177 mN m
  od_.add(od::kTorqueActual, 0, 2, Access::kRo, 0, true);
  od_.add(od::kVelocityUnit, 0, 4, Access::kRw, velocity_unit_object(0)).check =
      [](std::span<const std::uint8_t> v) {
        const std::uint32_t u = canopen::get_u32(v.data());
        const auto prefix = static_cast<std::int8_t>(u >> 24);
        return ((u & 0x00FFFFFF) == 0x00B44700 && prefix <= 0 && prefix >= -3)
                   ? std::uint32_t{0}
                   : canopen::sdo_abort::kValueRange;
      };
  od_.add(od::kInterpolationPeriod, 0, 1, Access::kConst, 2);
  od_.add(od::kInterpolationPeriod, 1, 1, Access::kRw, 1);
  od_.add(od::kInterpolationPeriod, 2, 1, Access::kRw, 0xFD);
  od_.add(od::kCurrentActualEpos4, 0, 1, Access::kConst, 2);
  od_.add(od::kCurrentActualEpos4, 1, 4, Access::kRo, 0, true);
  od_.add(od::kCurrentActualEpos4, 2, 4, Access::kRo, 0, true);
  od_.add(od::kAnalogInputEpos4, 0, 1, Access::kConst, 2);
  od_.add(od::kAnalogInputEpos4, 1, 2, Access::kRo, 0, true);
  od_.add(od::kAnalogInputEpos4, 2, 2, Access::kRo, 0, true);
  // The EPOS2's own objects, so that the same drive answers a master configured for either:
  // current actual [mA] and analog input 1 [mV] (int16), PVM's profile ramp [rpm/s].
  od_.add(od::kCurrentActualEpos2, 0, 2, Access::kRo, 0, true);
  od_.add(od::kAnalogInputEpos2, 0, 1, Access::kConst, 1);
  od_.add(od::kAnalogInputEpos2, 1, 2, Access::kRo, 0, true);
  od_.add(od::kProfileAcceleration, 0, 4, Access::kRw, 10000);  // the EPOS2's factory value
  od_.add(od::kProfileDeceleration, 0, 4, Access::kRw, 10000);
  od_.add(od::kQuickStopDeceleration, 0, 4, Access::kRw, 10000);  // [rpm/s], the factory value
  od_.add(od::kDigitalInputs, 0, 4, Access::kRo, 0, true);
  od_.add(od::kDigitalInputFunctionalitiesEpos2, 0, 1, Access::kConst, 4);
  od_.add(od::kDigitalInputFunctionalitiesEpos2, 1, 2, Access::kRo, 0, true);
  od_.add(od::kSupportedDriveModes, 0, 4, Access::kConst, 0x00000384);  // pp, pv, hm, csp, csv, cst
  if (rotary_) {
    build_rotary_dictionary();
  } else {
    add_homing_objects();
  }
  for (const VirtualEposFault& f : o_.faults) {
    if (f.kind == Kind::kSdoAbort) {
      od_.force_abort(static_cast<std::uint16_t>(f.value), 0x08000020);
    }
  }
}

std::uint32_t VirtualEpos::check_mapping(std::uint16_t mapping_index,
                                         std::span<const std::uint8_t> v, std::uint8_t sub) {
  const bool tx = mapping_index >= 0x1A00;
  const auto comm = static_cast<std::uint16_t>(mapping_index - 0x200);
  if (nmt_ != canopen::NmtState::kPreOperational) return canopen::sdo_abort::kDeviceState;
  if ((od_.get(comm, 1) & 0x80000000u) == 0) return 0x06040043;  // change a valid PDO: no
  if (sub == 0) {
    const std::uint8_t count = v[0];
    if (count > 8) return canopen::sdo_abort::kValueRange;
    unsigned bits = 0;
    for (std::uint8_t s = 1; s <= count; ++s) bits += od_.get(mapping_index, s) & 0xFF;
    return bits > 64 ? canopen::sdo_abort::kPdoLength : 0;
  }
  const std::uint32_t word = canopen::get_u32(v.data());
  const auto index = static_cast<std::uint16_t>(word >> 16);
  const auto s = static_cast<std::uint8_t>(word >> 8);
  const unsigned bits = word & 0xFF;
  const canopen::ObjectDictionary::Entry* e = od_.find(index, s);
  if (!e)
    return od_.has_index(index) ? canopen::sdo_abort::kNoSubindex : canopen::sdo_abort::kNoObject;
  if (!e->mappable || bits != e->value.size() * 8) return canopen::sdo_abort::kNotMappable;
  // An RPDO maps only writable objects, a TPDO readable ones.
  if (!tx && e->access == Access::kRo) return canopen::sdo_abort::kNotMappable;
  return 0;
}

void VirtualEpos::boot(bool full_reset) {
  if (!o_.description) {
    o_.description = std::shared_ptr<const canopen::DeviceDescription>(
        &builtin_description(config::EposDevice::kEpos4), [](const canopen::DeviceDescription*) {});
  }
  if (full_reset) {
    // Power on: the incremental counter starts at 0 where the motor stands (plus the fault's
    // offset), and homing is undone.
    double offset = 0.0;
    for (const VirtualEposFault& f : o_.faults) {
      if (f.kind == Kind::kEncoderOffset) offset = f.amount;
    }
    // (The rotary personality reports its encoders as the plant has them: no homing there.)
    position_offset_ =
        rotary_ ? 0 : std::llround(offset * counts_per_ankle_radian(rig_.platform)) - raw_counts();
    homing_ = Homing{};
    od_ = canopen::ObjectDictionary();
    build_dictionary(false);
    set_state(State::kSwitchOnDisabled);
  } else {
    build_dictionary(true);  // reset communication: the 0x1000-0x1FFF objects to defaults
  }
  // The dictionary of the drive this one plays: what it lacks, it aborts on, as that drive would.
  const auto [removed, added] = od_.conform_to(o_.description);
  if (full_reset) {
    char b[160];
    std::snprintf(b, sizeof(b),
                  "object dictionary: %s (%zu modelled objects it lacks removed, %zu of its added)",
                  o_.description->title().c_str(), removed, added);
    event(b);
  }
  sdo_ = std::make_unique<canopen::SdoServer>(od_, o_.node_id);
  consumer_armed_ = false;
  master_heartbeat_ns_ = -1;
  rpdo_has_ = {};
  delayed_.clear();
  send(canopen::encode_heartbeat(o_.node_id, canopen::NmtState::kBootUp));
  nmt_ = canopen::NmtState::kPreOperational;
  next_heartbeat_ns_ = drive_ns_;
}

void VirtualEpos::set_state(State s) {
  state_ = s;
  hal::sim::SimDrive& d = *sim_drive_;
  switch (s) {
    case State::kOperationEnabled:
      if (d.power_state() != DriveState::kEnabled) d.enable();
      break;
    case State::kQuickStopActive:
      if (d.power_state() == DriveState::kEnabled) {
        d.quick_stop();
        quick_stop_reported_ = false;
        quick_stop_start_ns_ = drive_ns_;
      }
      break;
    case State::kFault:
    case State::kFaultReactionActive:
      break;  // enter_fault() set the drive
    default:
      if (d.power_state() == DriveState::kFault) d.reset_fault();
      d.disable();
  }
  if (od_.find(od::kStatusword, 0)) {
    // Bit 9 remote, bit 4 voltage enabled (in the encoded word), bit 10 target reached unused.
    od_.set(od::kStatusword, 0, canopen::cia402::encode_statusword(s) | 0x0200);
  }
}

void VirtualEpos::enter_fault(std::uint16_t code) {
  sim_drive_->inject_fault(code);
  state_ = State::kFault;
  od_.set(od::kStatusword, 0, canopen::cia402::encode_statusword(State::kFault) | 0x0200);
  od_.set(od::kErrorCode, 0, code);
  od_.set(od::kErrorRegister, 0, 0x01);
  canopen::Emcy e;
  e.node = o_.node_id;
  e.error_code = code;
  e.error_register = 0x01;
  send(canopen::encode_emcy(e));
  ++report_.emcy_sent;
  event("fault " + hex4(code) + " (" + std::string(canopen::emcy_name(code)) + "): EMCY sent");
}

void VirtualEpos::apply_controlword() {
  const auto word = static_cast<std::uint16_t>(od_.get(od::kControlword, 0));
  const bool rising7 = (word & 0x80) && !(last_controlword_ & 0x80);
  last_controlword_ = word;
  const State before = state_;
  const State after =
      canopen::cia402::transition(state_, canopen::cia402::decode_controlword(word, rising7));
  if (after == before) return;
  if (before == State::kFault) {
    od_.set(od::kErrorCode, 0, 0);
    od_.set(od::kErrorRegister, 0, 0);
    canopen::Emcy e;
    e.node = o_.node_id;
    send(canopen::encode_emcy(e));  // error reset
    ++report_.emcy_sent;
  }
  set_state(after);
  event(std::string(canopen::cia402::to_string(before)) + " -> " +
        std::string(canopen::cia402::to_string(after)));
}

bool VirtualEpos::fault_active(Kind k, std::uint32_t* value) const {
  for (const VirtualEposFault& f : o_.faults) {
    if (f.kind != k || report_.syncs < f.at_sync) continue;
    if (k == Kind::kDropTpdo && f.value != 0 && report_.syncs >= f.at_sync + f.value) continue;
    if (value) *value = f.value;
    return true;
  }
  return false;
}

void VirtualEpos::refresh_measurements() {
  if (rotary_) {
    refresh_rotary_measurements();
    return;
  }
  EncoderSample enc;
  PotentiometerSample pot;
  DriveStatus ds;
  sim_->motor_encoder().read(enc);
  sim_->spring_potentiometer()->read(pot);
  sim_->drive().read(ds);
  const double scale =
      rad_per_s_per_unit(static_cast<std::int8_t>(od_.get(od::kVelocityUnit, 0) >> 24));
  od_.set(od::kPositionActual, 0,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(enc.counts + position_offset_)));
  od_.set(od::kVelocityActual, 0,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(ds.velocity / scale))));
  const auto ma = static_cast<std::int32_t>(std::lround(ds.current * 1e3));
  od_.set(od::kCurrentActualEpos4, 1, static_cast<std::uint32_t>(ma));
  od_.set(od::kCurrentActualEpos4, 2, static_cast<std::uint32_t>(ma));
  const auto mv = static_cast<std::int16_t>(std::lround(pot.voltage * 1e3));
  od_.set(od::kAnalogInputEpos4, 1, static_cast<std::uint16_t>(mv));
  od_.set(od::kCurrentActualEpos2, 0,
          static_cast<std::uint16_t>(static_cast<std::int16_t>(
              std::clamp<std::int32_t>(ma, std::numeric_limits<std::int16_t>::min(),
                                       std::numeric_limits<std::int16_t>::max()))));
  od_.set(od::kAnalogInputEpos2, 1, static_cast<std::uint16_t>(mv));
  const double rated =
      std::max<std::uint32_t>(1, od_.get(od::kMotorRatedTorque, 0)) * 1e-6;  // [uN m]
  od_.set(
      od::kTorqueActual, 0,
      static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(ds.torque / rated * 1e3))));
}

void VirtualEpos::send_tpdos(std::int64_t now_ns) {
  std::uint32_t late_us = 0;
  const bool drop = fault_active(Kind::kDropTpdo);
  const bool late = fault_active(Kind::kLateTpdo, &late_us);
  for (int p = 0; p < 4; ++p) {
    const auto comm = static_cast<std::uint16_t>(0x1800 + p);
    const auto map = static_cast<std::uint16_t>(0x1A00 + p);
    const std::uint32_t cob = od_.get(comm, 1);
    const std::uint32_t type = od_.get(comm, 2);
    if ((cob & 0x80000000u) || type == 0 || type > 240 || report_.syncs % type != 0) continue;
    if (emergency_stop_lost()) {
      // The switch's data lost (sim.emergency_stop.lost_at): the PDO that carries it stops.
      const std::uint32_t first = od_.get(map, 1) >> 16;
      if (first == od::kDigitalInputs || first == od::kDigitalInputFunctionalitiesEpos2) continue;
    }
    can::Frame f{};
    f.can_id = cob & CAN_SFF_MASK;
    std::size_t off = 0;
    for (std::uint8_t s = 1; s <= od_.get(map, 0); ++s) {
      const std::uint32_t w = od_.get(map, s);
      const canopen::ObjectDictionary::Entry* e =
          od_.find(static_cast<std::uint16_t>(w >> 16), static_cast<std::uint8_t>(w >> 8));
      const std::size_t bytes = (w & 0xFF) / 8;
      if (!e || off + bytes > 8) break;
      std::copy_n(e->value.begin(), std::min(bytes, e->value.size()), f.data + off);
      off += bytes;
    }
    f.len = static_cast<std::uint8_t>(off);
    if (drop) continue;
    if (late) {
      delayed_.push_back({f, now_ns + std::int64_t{late_us} * 1000});
      continue;
    }
    send(f);
    ++report_.tpdos_sent;
  }
}

void VirtualEpos::step_plant() {
  plant_backend_->sync();
  if (state_ == State::kQuickStopActive && !quick_stop_reported_) {
    DriveStatus ds;
    sim_drive_->read(ds);
    // At rest: the SRPAR's motor (hundreds of rad/s) below 1 rad/s; the joint's theta, which
    // coasts from ~1 rad/s once its torque is gone, below 0.05 rad/s.
    if (std::abs(ds.velocity) < (rotary_ ? 0.05 : 1.0)) {
      quick_stop_reported_ = true;
      char b[96];
      std::snprintf(b, sizeof(b),
                    "quick stop complete: motor at %.3f rad/s, %.1f ms after it began", ds.velocity,
                    static_cast<double>(drive_ns_ - quick_stop_start_ns_) * 1e-6);
      event(b);
    }
  }
}

void VirtualEpos::reset_plant() {
  oe_first_sync_ = -1;  // a new run: the switch's clock starts at its first enabled SYNC
  estop_reported_ = false;
  if (rotary_) {
    rotary_ = std::make_unique<sim::RotarySimBackend>(rotary_rig_, sim_options_);
    rotary_->configure_all();
    rotary_->activate_all();
    plant_backend_ = rotary_.get();
    sim_drive_ = &rotary_->sim_drive();
  } else {
    sim_ = std::make_unique<sim::SrparSimBackend>(rig_, sim_options_);
    sim_->configure_all();
    sim_->activate_all();
    plant_backend_ = sim_.get();
    sim_drive_ = &sim_->sim_drive();
  }
  homing_ = Homing{};
}

void VirtualEpos::on_sync(const can::Received& r, std::int64_t now_ns) {
  ++report_.syncs;
  if (state_ == State::kOperationEnabled) ran_ = true;
  const std::int64_t ts = r.timestamp_ns != 0 ? r.timestamp_ns : realtime_ns();
  if (last_sync_ts_ != 0) {
    if (sync_interval_us_.size() < sync_interval_us_.capacity()) {
      sync_interval_us_.push_back(static_cast<double>(ts - last_sync_ts_) * 1e-3);
    }
    if (!rpdo_since_sync_) {
      ++report_.missed_rpdos;
    } else if (rpdo_to_sync_us_.size() < rpdo_to_sync_us_.capacity()) {
      rpdo_to_sync_us_.push_back(static_cast<double>(ts - last_rpdo_ts_) * 1e-3);
    }
  }
  last_sync_ts_ = ts;
  rpdo_since_sync_ = false;
  awaiting_first_rpdo_ = true;
  drive_ns_ += static_cast<std::int64_t>(std::llround(ts_ * 1e9));
  last_tick_wall_ns_ = now_ns;
  free_running_ = false;

  for (const VirtualEposFault& f : o_.faults) {
    if (f.at_sync != report_.syncs) continue;
    event("injecting " + std::string(to_string(f.kind)));
    switch (f.kind) {
      case Kind::kEmcy:
        enter_fault(static_cast<std::uint16_t>(f.value));
        break;
      case Kind::kBusOff: {
        can::Frame e{};
        e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
        e.len = CAN_ERR_DLC;
        send(e);
        break;
      }
      case Kind::kPowerCycle:
        boot(true);
        return;
      case Kind::kQuickStop:
        if (state_ == State::kOperationEnabled) set_state(State::kQuickStopActive);
        break;
      case Kind::kEmergencyStopPress:
        estop_forced_ = true;
        break;
      default:
        break;
    }
  }
  // The RPDOs received since the last SYNC take effect now (transmission type 1..240).
  for (int p = 0; p < 4; ++p) {
    if (!rpdo_has_[static_cast<std::size_t>(p)]) continue;
    rpdo_has_[static_cast<std::size_t>(p)] = false;
    const can::Frame& f = rpdo_pending_[static_cast<std::size_t>(p)];
    const auto map = static_cast<std::uint16_t>(0x1600 + p);
    std::size_t off = 0;
    for (std::uint8_t s = 1; s <= od_.get(map, 0); ++s) {
      const std::uint32_t w = od_.get(map, s);
      canopen::ObjectDictionary::Entry* e =
          od_.find(static_cast<std::uint16_t>(w >> 16), static_cast<std::uint8_t>(w >> 8));
      const std::size_t bytes = (w & 0xFF) / 8;
      if (!e || off + bytes > f.len) break;
      std::copy_n(f.data + off, bytes, e->value.begin());
      off += bytes;
    }
  }
  apply_controlword();
  if (state_ == State::kOperationEnabled && rotary_) {
    apply_target_torque();
  } else if (!rotary_ &&
             static_cast<std::int8_t>(od_.get(od::kModesOfOperationDisplay, 0)) == kModeHoming) {
    step_homing();
  } else if (state_ == State::kOperationEnabled) {
    const double scale =
        rad_per_s_per_unit(static_cast<std::int8_t>(od_.get(od::kVelocityUnit, 0) >> 24));
    sim_drive_->write({od_.get_signed(od::kTargetVelocity, 0) * scale});
  }
  update_digital_inputs();
  refresh_measurements();
  send_tpdos(now_ns);
  step_plant();
}

bool VirtualEpos::emergency_stop_lost() const {
  const config::SimEmergencyStopOptions& e = sim_options_.emergency_stop;
  return o_.emergency_stop_bit && oe_first_sync_ >= 0 &&
         static_cast<double>(static_cast<std::int64_t>(report_.syncs) - oe_first_sync_) * ts_ >=
             e.lost_at - 1e-12;
}

void VirtualEpos::update_digital_inputs() {
  if (!o_.emergency_stop_bit) return;
  if (oe_first_sync_ < 0 && state_ == State::kOperationEnabled &&
      static_cast<std::int8_t>(od_.get(od::kModesOfOperationDisplay, 0)) != kModeHoming) {
    oe_first_sync_ = static_cast<std::int64_t>(report_.syncs);
  }
  const double t =
      oe_first_sync_ < 0
          ? -1.0
          : static_cast<double>(static_cast<std::int64_t>(report_.syncs) - oe_first_sync_) * ts_;
  // press_at 0: pressed from power-on (the master's start-up must refuse to enable).
  const double press_at = sim_options_.emergency_stop.press_at;
  const bool released = !estop_forced_ && press_at > 0.0 && t < press_at - 1e-12;
  if (!released && !estop_reported_) {
    estop_reported_ = true;
    event("emergency stop pressed at SYNC " + std::to_string(report_.syncs) + " (" +
          std::to_string(t) + " s after the first enabled SYNC)");
  }
  const std::uint32_t bit = 1u << *o_.emergency_stop_bit;
  const std::uint32_t v = released ? bit : 0u;
  od_.set(od::kDigitalInputs, 0, v);
  od_.set(od::kDigitalInputFunctionalitiesEpos2, 1, static_cast<std::uint16_t>(v & 0xFFFFu));
}

void VirtualEpos::heartbeat_timers(std::int64_t) {
  const std::uint32_t producer_ms = od_.get(od::kProducerHeartbeat, 0);
  if (producer_ms != 0 && drive_ns_ >= next_heartbeat_ns_ && !fault_active(Kind::kHeartbeatLoss)) {
    send(canopen::encode_heartbeat(o_.node_id, nmt_));
    next_heartbeat_ns_ = drive_ns_ + std::int64_t{producer_ms} * 1'000'000;
  }
  const std::uint32_t consumer = od_.get(od::kConsumerHeartbeat, 1);
  const std::int64_t time_ms = consumer & 0xFFFF;
  if (consumer_armed_ && time_ms != 0 && drive_ns_ - master_heartbeat_ns_ > time_ms * 1'000'000) {
    consumer_armed_ = false;
    report_.heartbeat_lost = true;
    report_.heartbeat_silence_ms = static_cast<double>(drive_ns_ - master_heartbeat_ns_) * 1e-6;
    const auto option = static_cast<std::int16_t>(od_.get(od::kAbortConnectionOption, 0));
    char b[160];
    std::snprintf(b, sizeof(b),
                  "heartbeat of node %u lost: none for %.1f ms (0x1016:01 = %lld ms); 0x6007 = %d",
                  static_cast<unsigned>(consumer >> 16), report_.heartbeat_silence_ms,
                  static_cast<long long>(time_ms), option);
    event(b);
    canopen::Emcy e;
    e.node = o_.node_id;
    e.error_code = 0x8130;
    e.error_register = 0x10;
    send(canopen::encode_emcy(e));
    ++report_.emcy_sent;
    if (state_ == State::kOperationEnabled) {
      if (option == 1) {
        enter_fault(0x8130);
      } else if (option == 2) {
        set_state(State::kSwitchOnDisabled);
      } else if (option == 3) {
        set_state(State::kQuickStopActive);
        event("quick stop (abort connection option 3)");
      }
    }
  }
}

void VirtualEpos::on_frame(const can::Received& r, std::int64_t now_ns) {
  const can::Frame& f = r.frame;
  if (f.can_id & CAN_ERR_FLAG) return;
  if (const auto nmt = canopen::decode_nmt(f)) {
    if (nmt->node != 0 && nmt->node != o_.node_id) return;
    event("NMT " + std::string(canopen::to_string(nmt->command)));
    switch (nmt->command) {
      case canopen::NmtCommand::kStart:
        nmt_ = canopen::NmtState::kOperational;
        break;
      case canopen::NmtCommand::kStop:
        nmt_ = canopen::NmtState::kStopped;
        break;
      case canopen::NmtCommand::kEnterPreOperational:
        nmt_ = canopen::NmtState::kPreOperational;
        ended_quietly_ = ran_ && disarmed_by_master_ && state_ == State::kSwitchOnDisabled;
        break;
      case canopen::NmtCommand::kResetNode:
      case canopen::NmtCommand::kResetCommunication:
        // A new master's boot after a run that ended normally: the rig is set up again (the
        // patient relaxed at neutral, as before the first run), so that runs repeat. After a
        // run that did not end so (a killed master, a fault) the plant stays as it was left.
        if (ended_quietly_) {
          reset_plant();
          event("new run: the simulated plant starts again from its initial state");
        }
        ran_ = disarmed_by_master_ = ended_quietly_ = false;
        boot(nmt->command == canopen::NmtCommand::kResetNode);
        break;
    }
    send(canopen::encode_heartbeat(o_.node_id, nmt_));  // answer with the new state at once
    return;
  }
  if (canopen::is_sync(f)) {
    if (nmt_ == canopen::NmtState::kOperational) on_sync(r, now_ns);
    heartbeat_timers(now_ns);
    return;
  }
  const canopen::CobId c = canopen::classify(f);
  if (c.function == canopen::Function::kHeartbeat) {
    const std::uint32_t consumer = od_.get(od::kConsumerHeartbeat, 1);
    if ((consumer >> 16) == c.node && (consumer & 0xFFFF) != 0) {
      master_heartbeat_ns_ = drive_ns_;
      consumer_armed_ = true;  // CiA 301: monitoring starts with the first heartbeat
    }
    return;
  }
  if (c.node != o_.node_id) return;
  if (c.function == canopen::Function::kSdoRx && nmt_ != canopen::NmtState::kStopped) {
    ++report_.sdo_requests;
    controlword_written_ = false;
    if (const auto resp = sdo_->handle(f)) send(*resp);
    if (controlword_written_) {
      apply_controlword();
      if (od_.find(od::kStatusword, 0)) refresh_measurements();
    }
    return;
  }
  const int rpdo = c.function == canopen::Function::kRpdo1   ? 0
                   : c.function == canopen::Function::kRpdo2 ? 1
                   : c.function == canopen::Function::kRpdo3 ? 2
                   : c.function == canopen::Function::kRpdo4 ? 3
                                                             : -1;
  if (rpdo >= 0 && nmt_ == canopen::NmtState::kOperational) {
    const auto comm = static_cast<std::uint16_t>(0x1400 + rpdo);
    if (od_.get(comm, 1) & 0x80000000u) return;
    ++report_.rpdos;
    const std::int64_t ts = r.timestamp_ns != 0 ? r.timestamp_ns : realtime_ns();
    if (awaiting_first_rpdo_ && sync_to_rpdo_us_.size() < sync_to_rpdo_us_.capacity()) {
      sync_to_rpdo_us_.push_back(static_cast<double>(ts - last_sync_ts_) * 1e-3);
    }
    awaiting_first_rpdo_ = false;
    rpdo_since_sync_ = true;
    last_rpdo_ts_ = ts;
    rpdo_pending_[static_cast<std::size_t>(rpdo)] = f;
    rpdo_has_[static_cast<std::size_t>(rpdo)] = true;
  }
}

void VirtualEpos::on_idle(std::int64_t now_ns) {
  for (auto it = delayed_.begin(); it != delayed_.end();) {
    if (it->due_ns <= now_ns) {
      send(it->frame);
      ++report_.tpdos_sent;
      it = delayed_.erase(it);
    } else {
      ++it;
    }
  }
  // No SYNC for 20 samples: the drive's own clock runs, so that its timers go on (the heartbeat
  // consumer fires when the master is gone). The plant moves on it only once the master is
  // declared lost (a quick stop then completes); while the master lives, only SYNCs move it, so
  // that a stalled master (a simulated clock, start-up) does not shift the plant in time.
  const auto period = static_cast<std::int64_t>(std::llround(ts_ * 1e9));
  if (last_tick_wall_ns_ == 0) last_tick_wall_ns_ = now_ns;
  if (now_ns - last_tick_wall_ns_ >= 20 * period) free_running_ = true;
  if (free_running_) {
    while (now_ns - last_tick_wall_ns_ >= period) {
      last_tick_wall_ns_ += period;
      drive_ns_ += period;
      if (report_.heartbeat_lost &&
          (state_ == State::kOperationEnabled || state_ == State::kQuickStopActive)) {
        step_plant();
        // A drive's actual values follow its motor between SYNCs too: a master that reads
        // 0x606C by SDO (start-up from quick stop active) sees the ramp, not its first sample.
        refresh_measurements();
      }
      heartbeat_timers(now_ns);
    }
  } else {
    heartbeat_timers(now_ns);
  }
}

void VirtualEpos::run(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    can::Received r;
    const can::BusStatus st = bus_.read(r, 1);
    const std::int64_t now = monotonic_ns();
    if (st == can::BusStatus::kOk) {
      on_frame(r, now);
    } else if (st == can::BusStatus::kClosed || st == can::BusStatus::kError) {
      event("bus " + std::string(can::to_string(st)) + ": stopping");
      return;
    }
    on_idle(now);
  }
}

VirtualEposReport VirtualEpos::report() const {
  VirtualEposReport r = report_;
  r.sync_to_rpdo = figures(sync_to_rpdo_us_);
  r.rpdo_to_sync = figures(rpdo_to_sync_us_);
  r.sync_interval = figures(sync_interval_us_);
  return r;
}

}  // namespace seactl::hal::epos
