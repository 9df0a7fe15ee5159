#include "seactl/hal/epos/epos_backend.h"

#include <poll.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <sstream>
#include <thread>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo_plan.h"
#include "seactl/hal/epos/epos_device_tables.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/virtual_epos.h"

namespace seactl::hal::epos {

using canopen::cia402::State;
namespace cw = canopen::cia402::controlword;

namespace {

std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%0*X", digits, static_cast<unsigned>(v));
  return b;
}

}  // namespace

EposBackend::EposBackend(const config::SrparRig& rig, const config::EposOptions& options,
                         bool lockstep)
    : o_(options),
      platform_(rig.platform),
      ankle_(rig.ankle),
      ts_(rig.platform.sample_time),
      lockstep_(lockstep),
      torque_constant_(rig.platform.torque_constant),
      profile_acceleration_(rig.platform.drive.profile_acceleration),
      velocity_scale_(rad_per_s_per_unit(options.velocity_notation)),
      pdos_(velocity_axis_pdos(options)),
      drive_(*this, rig.platform.drive.max_speed, EposAxis::kVelocity),
      encoder_(*this, rig.platform.motor_encoder.counts_per_rev),
      pot_(std::in_place, *this,
           LogTaperCalibration(rig.platform.spring_potentiometer.supply_voltage,
                               rig.platform.spring_potentiometer.travel,
                               rig.platform.spring_potentiometer.taper_base)),
      components_{&drive_, &encoder_, &*pot_, nullptr} {
  init_emergency_stop();
  init_cycle_counts(rig.platform.sample_time);
  init_startup(options.quick_stop_deceleration.value_or(rig.platform.drive.quick_stop_deceleration),
               rig.platform.drive.max_speed, velocity_scale_);
}

void EposBackend::init_emergency_stop() {
  if (!o_.emergency_stop_bit) return;
  estop_.emplace(*this, *o_.emergency_stop_bit);
  components_[3] = &*estop_;
}

bool EposBackend::emergency_stop_pressed() const {
  return estop_ && tpdo3_cycle_ != ~std::uint64_t{0} &&
         ((digital_inputs_ >> *o_.emergency_stop_bit) & 1u) == 0;
}

void EposBackend::require_emergency_stop_released(const char* when) {
  if (!emergency_stop_pressed()) return;
  const canopen::PdoEntry e = digital_inputs_entry(o_.device);
  throw std::runtime_error(
      "node " + std::to_string(o_.node_id) +
      ": the emergency stop is pressed (or its circuit is "
      "open) " +
      when + ": " + hex(e.index, 4) + (e.subindex ? ":" + std::to_string(e.subindex) : "") + " = " +
      hex(digital_inputs_, e.bits / 4) + ", bit " + std::to_string(*o_.emergency_stop_bit) +
      " (epos.emergency_stop_input) is 0; release it (and check its wiring) before the start");
}

void EposBackend::init_startup(double quick_stop_deceleration, double max_command,
                               double command_per_unit) {
  // The description every object the master touches is checked against: the drive's own
  // (epos.device_description) or the built-in table of its kind. Parsed once, here, so that a
  // file that cannot be read fails the construction (check-config, the run) with its name.
  description_ = drive_description(o_);
  startup_.torque_axis = axis_ == EposAxis::kTorque;
  startup_.quick_stop_deceleration = quick_stop_deceleration;
  startup_.profile_acceleration = profile_acceleration_;
  startup_.max_command = max_command;
  startup_.command_per_unit = command_per_unit;
  startup_.pdos = pdos_;
}

std::string EposBackend::check_startup_plan() const {
  std::optional<HomingPlan> plan;
  if (axis_ == EposAxis::kVelocity) plan = plan_homing(platform_, ankle_, o_, o_.homing.method);
  return check_startup(*description_, o_, startup_, plan ? &*plan : nullptr);
}

void EposBackend::init_cycle_counts(double ts) {
  stats_.bus_load = canopen::cycle_bus_load(pdos_, ts, 1e6);
  const auto cycles = [ts](int ms) {
    return static_cast<std::uint64_t>(std::max(1.0, std::round(ms * 1e-3 / ts)));
  };
  heartbeat_timeout_cycles_ = cycles(o_.heartbeat_timeout_ms);
  heartbeat_every_ = cycles(o_.heartbeat_producer_ms);
  window_ns_ = lockstep_ ? std::int64_t{o_.lockstep_window_ms} * 1'000'000
                         : std::int64_t{o_.sync_window_us} * 1'000;
}

// Whatever ended the backend's life, the drive is not left watching a master that is gone.
EposBackend::~EposBackend() {
  if (consumer_armed_) stop_node();
}

void EposBackend::stop_after_failed_start() noexcept {
  // A component in error is not deactivated by the lifecycle: stop the node here, quietly
  // (heartbeat consumer cleared, voltage off, pre-operational), keeping the reason it failed.
  const std::string why = last_error_;
  stop_node();
  last_error_ = why;
}

// ------------------------------------------------------------------ configure time

void EposBackend::collect(const can::Received& r) { handle(r); }

void EposBackend::keep_alive() {
  if (!bus_ || looping_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_keep_alive_ < std::chrono::milliseconds(o_.heartbeat_producer_ms)) return;
  last_keep_alive_ = now;
  bus_->write(canopen::encode_heartbeat(static_cast<std::uint8_t>(o_.master_node_id),
                                        canopen::NmtState::kOperational));
}

void EposBackend::open_and_boot() {
  // A (re)configuration starts from nothing: after a power cycle the drive has lost its
  // configuration and its position counter, and our loop state belongs to the last run.
  sdo_.reset();
  bus_.reset();
  configured_ = looping_ = boot_seen_ = have_position_ = have_link_position_ = false;
  want_enabled_ = want_quick_stop_ = fault_reset_ = reached_enabled_ = false;
  cycle_ = 0;
  pumped_cycle_ = ~std::uint64_t{0};
  emcy_code_ = 0;
  const auto node = static_cast<canid_t>(o_.node_id);
  can::BusOptions bo;
  for (canid_t id :
       {canopen::kSdoTxBase + node, canopen::kTpdoBase[0] + node, canopen::kTpdoBase[1] + node,
        canopen::kEmcyBase + node, canopen::kHeartbeatBase + node}) {
    bo.filters.push_back({id, CAN_SFF_MASK | CAN_EFF_FLAG});
  }
  if (estop_) bo.filters.push_back({canopen::kTpdoBase[2] + node, CAN_SFF_MASK | CAN_EFF_FLAG});
  bus_ = can::open_bus(o_.bus, bo);
  sdo_ = std::make_unique<canopen::SdoClient>(
      *bus_, static_cast<std::uint8_t>(o_.node_id),
      canopen::SdoClientOptions{o_.sdo_timeout_ms, o_.sdo_retries},
      [this](const can::Received& r) { collect(r); });
  sdo_->set_before_request([this] { keep_alive(); });
  // Boot: reset communication, wait for the boot-up message (CiA 301 heartbeat state 0).
  bool booted = false;
  for (int attempt = 0; attempt < o_.boot_attempts && !booted; ++attempt) {
    boot_seen_ = false;
    if (bus_->write(canopen::encode_nmt(canopen::NmtCommand::kResetCommunication,
                                        static_cast<std::uint8_t>(o_.node_id))) !=
        can::BusStatus::kOk) {
      throw std::runtime_error(bus_->name() + ": cannot send NMT reset communication");
    }
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(o_.boot_timeout_ms);
    while (!boot_seen_ && std::chrono::steady_clock::now() < deadline) {
      if (stop_requested()) {
        throw std::runtime_error("node " + std::to_string(o_.node_id) +
                                 ": a stop was requested (a signal) while waiting for the "
                                 "drive's boot-up");
      }
      can::Received r;
      if (bus_->read(r, 10) == can::BusStatus::kOk) handle(r);
    }
    booted = boot_seen_;
    // A boot-up may have been queued before our reset (the drive's power-on one): the answer to
    // ours follows it. Take the last one, after a quiet 20 ms.
    for (auto quiet = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
         booted && std::chrono::steady_clock::now() < quiet;) {
      boot_seen_ = false;
      can::Received r;
      if (bus_->read(r, 5) == can::BusStatus::kOk) handle(r);
      if (boot_seen_) quiet = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
    }
  }
  if (!booted) {
    throw std::runtime_error(
        "node " + std::to_string(o_.node_id) + ": no boot-up message within " +
        std::to_string(o_.boot_timeout_ms) + " ms of NMT reset communication (" +
        std::to_string(o_.boot_attempts) + " attempts) on " + bus_->name() +
        ": is the drive powered, at node-ID " + std::to_string(o_.node_id) + " and 1 Mbit/s?");
  }
  boot_seen_ = false;
  const std::uint32_t type = sdo_->upload_u32(od::kDeviceType, 0);
  if (type != kCia402DeviceType) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) + ": device type " +
                             hex(type, 8) + " at 0x1000, expected " + hex(kCia402DeviceType, 8) +
                             " (a CiA 402 drive)");
  }
  const std::uint32_t vendor = sdo_->upload_u32(od::kIdentity, 1);
  const std::uint32_t product = sdo_->upload_u32(od::kIdentity, 2);
  std::string name;
  try {
    name = sdo_->upload_string(od::kDeviceName, 0);
  } catch (const canopen::SdoError&) {
    name = "(no 0x1008)";
  }
  stats_.identity = "device type " + hex(type, 8) + ", vendor " + hex(vendor, 8) + ", product " +
                    hex(product, 8) + ", name '" + name + "'";
  if (o_.require_virtual_drive && name.find(kVirtualDriveTag) == std::string::npos) {
    throw std::runtime_error(
        "node " + std::to_string(o_.node_id) + ": '" + name +
        "' is not the seactl virtual drive, and supervisor.watchdogs.action: report is for the "
        "paper's idealized drive only: a real motor's run stops on a watchdog (action: stop)");
  }
  // A virtual drive names the plant it simulates: it must be this run file's (the README's
  // walkthrough once ran the paper's gains against another run file's plant, without a word).
  if (const std::size_t at = name.find(kVirtualDriveTag);
      at != std::string::npos && !o_.plant_hash.empty()) {
    std::istringstream rest(name.substr(at + kVirtualDriveTag.size()));
    std::string hash;
    rest >> hash;  // "HASH of FILE)" or "HASH)"
    if (!hash.empty() && hash.back() == ')') hash.pop_back();
    if (hash != o_.plant_hash) {
      throw std::runtime_error(
          "node " + std::to_string(o_.node_id) + ": the virtual drive simulates another plant ('" +
          name + "'), this run file's plant is " + o_.plant_hash +
          " (its platform, patient or payload, URDF and sim section): start the drive with "
          "`seactl virtual-epos --config` this run file");
    }
  }
}

State EposBackend::read_drive_state() {
  statusword_ = static_cast<std::uint16_t>(sdo_->upload_u32(od::kStatusword, 0));
  return drive_state();
}

void EposBackend::wait_standstill(const char* why) {
  // The quick stop ramps at 0x6085 from at most the command limit: bounded by that time, and
  // by a second beyond it for the drive's own loops.
  const double limit = startup_.max_command;  // rad/s of the motor (velocity axis)
  const double ramp = startup_.torque_axis || startup_.quick_stop_deceleration <= 0.0
                          ? 1.0
                          : limit / startup_.quick_stop_deceleration;
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration<double>(ramp + 1.0);
  const double standstill = 2.0 * velocity_scale_ + 0.01;  // [rad/s]: a count or two of 0x606C
  double v = 0.0;
  for (;;) {
    v = static_cast<std::int32_t>(sdo_->upload_u32(od::kVelocityActual, 0)) * velocity_scale_;
    if (std::abs(v) <= standstill) break;
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("node " + std::to_string(o_.node_id) + ": " + why +
                               ": the motor still turns at " + std::to_string(v) +
                               " rad/s after the quick stop's ramp; not starting");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  char b[96];
  std::snprintf(b, sizeof(b), "at rest (|velocity actual| %.3f rad/s) after %.0f ms", std::fabs(v),
                ms);
  startup_steps_.push_back(std::string("  ") + why + ": " + b);
}

void EposBackend::bring_to_switch_on_disabled() {
  const std::string node = "node " + std::to_string(o_.node_id);
  const auto name = [](State st) { return std::string(canopen::cia402::to_string(st)); };
  const auto command = [&](std::uint16_t word, const char* what) {
    sdo_->download_u16(od::kControlword, 0, word);
    // The drive changes state within a cycle or two; 20 ms is ample for any of these.
    State st = read_drive_state();
    for (int i = 0;
         i < 20 && (st == State::kFaultReactionActive || st == State::kNotReadyToSwitchOn); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      st = read_drive_state();
    }
    startup_steps_.push_back("  " + std::string(what) + " (controlword " + hex(word, 4) +
                             "): " + name(st) + " (statusword " + hex(statusword_, 4) + ")");
    return st;
  };
  State st = read_drive_state();
  startup_steps_.push_back("  found: statusword " + hex(statusword_, 4) + ", " + name(st));
  // Not ready to switch on and fault reaction active end by themselves (CiA 402 T1, T14).
  for (int i = 0;
       i < 200 && (st == State::kNotReadyToSwitchOn || st == State::kFaultReactionActive); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    st = read_drive_state();
  }
  switch (st) {
    case State::kOperationEnabled:
      // Left enabled by a master that died with its consumer unarmed: the motor may be turning
      // at the last target. Quick stop (T11) to rest, then off (T12).
      st = command(cw::kQuickStop, "quick stop: the drive was left operation enabled");
      if (st == State::kQuickStopActive) wait_standstill("quick stop");
      st = command(cw::kDisableVoltage, "disable voltage");
      break;
    case State::kQuickStopActive:
      // Its own quick stop (our heartbeat lost, its quick-stop input): only disable voltage
      // leaves it (T12), once the ramp has ended.
      wait_standstill("quick stop active");
      st = command(cw::kDisableVoltage, "disable voltage");
      break;
    case State::kFault: {
      // Fault reset on the rising edge of bit 7 (T15).
      command(0x0000, "fault: bit 7 low");
      st = command(cw::kFaultReset, "fault reset");
      if (st == State::kFault) {
        const auto [ei, es] = error_code_object(o_.device);
        const auto code = static_cast<std::uint16_t>(sdo_->upload_u32(ei, es));
        throw std::runtime_error(node + ": fault " + hex(code, 4) + " (" +
                                 std::string(canopen::emcy_name(code)) +
                                 ") does not clear on fault reset");
      }
      break;
    }
    case State::kSwitchedOn:
    case State::kReadyToSwitchOn:
      st = command(cw::kDisableVoltage, "disable voltage");
      break;
    default:
      break;
  }
  if (st != State::kSwitchOnDisabled) {
    throw std::runtime_error(node +
                             ": start-up could not bring the drive to 'switch on disabled' " +
                             "(statusword " + hex(statusword_, 4) + ", " + name(st) + ")");
  }
}

void EposBackend::configure_node() {
  canopen::SdoClient& s = *sdo_;
  // Nothing is written before the drive is off: a drive left enabled by a crashed master keeps
  // its last target while we change its mode and PDOs.
  startup_steps_.clear();
  bring_to_switch_on_disabled();
  if (axis_ == EposAxis::kTorque) check_rated_torque();
  canopen::execute(s, startup_writes(o_, startup_));
  consumer_armed_ = true;
  const std::int8_t mode = loop_mode(o_, axis_ == EposAxis::kTorque);
  const auto display = static_cast<std::int8_t>(s.upload_u32(od::kModesOfOperationDisplay, 0));
  if (display != mode) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) + ": 0x6061 shows mode " +
                             std::to_string(display) + " after 0x6060 = " + std::to_string(mode));
  }
  const auto step = [&](std::uint16_t word, State want, const char* what) {
    s.download_u16(od::kControlword, 0, word);
    for (int i = 0; i < 20; ++i) {
      if (read_drive_state() == want) {
        startup_steps_.push_back("  " + std::string(what) + " (controlword " + hex(word, 4) +
                                 "): " + std::string(canopen::cia402::to_string(want)));
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    throw std::runtime_error("node " + std::to_string(o_.node_id) + ": " + what + " (controlword " +
                             hex(word, 4) + ") did not reach '" +
                             std::string(canopen::cia402::to_string(want)) + "' (statusword " +
                             hex(statusword_, 4) + ")");
  };
  step(cw::kShutdown, State::kReadyToSwitchOn, "shutdown");
  step(cw::kSwitchOn, State::kSwitchedOn, "switch on");
  controlword_ = cw::kSwitchOn;
  configured_ = true;
}

bool EposBackend::prime() {
  // SYNC #0 before the loop, so that its first read has the drive's data. Start-up runs before
  // the loop's priority: a master descheduled between its clock and the SYNC's write finds the
  // answer outside the window. A drive that answers no SYNC at all has a PDO mapping problem;
  // one whose answer was late answers the next: a SYNC every 20 ms, for 500 ms. The drive is
  // switched on, not enabled: a SYNC moves nothing.
  cycle_ = 0;
  heartbeat_cycle_ = 0;
  answers_.reset();
  const can::Frame rpdo = command_frame(controlword_, 0);
  const auto start = std::chrono::steady_clock::now();
  for (int attempt = 0; attempt < 25 && !fresh(); ++attempt) {
    answers_.give_up();  // an attempt's 20 ms are its window
    bus_->write(rpdo);
    sync_time_ns_ = realtime_ns();
    if (bus_->write(canopen::encode_sync()) == can::BusStatus::kOk) {
      answers_.on_sync(sync_time_ns_);
    }
    const auto until = start + std::chrono::milliseconds(20 * (attempt + 1));
    while (std::chrono::steady_clock::now() < until && !fresh()) {
      can::Received r;
      if (bus_->read(r, 5) == can::BusStatus::kOk) handle(r);
    }
  }
  return fresh();
}

void EposBackend::start_node() {
  if (bus_->write(canopen::encode_nmt(canopen::NmtCommand::kStart,
                                      static_cast<std::uint8_t>(o_.node_id))) !=
      can::BusStatus::kOk) {
    throw std::runtime_error(bus_->name() + ": cannot send NMT start");
  }
  // The node answers NMT with its next heartbeat; wait for one that says operational.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(4 * o_.drive_heartbeat_ms + o_.sdo_timeout_ms);
  bool operational = false;
  while (!operational && std::chrono::steady_clock::now() < deadline) {
    if (stop_requested()) {
      throw std::runtime_error("node " + std::to_string(o_.node_id) +
                               ": a stop was requested (a signal) after NMT start");
    }
    keep_alive();
    can::Received r;
    if (bus_->read(r, 5) != can::BusStatus::kOk) continue;
    const auto hb = canopen::decode_heartbeat(r.frame);
    if (hb && hb->node == o_.node_id && hb->state == canopen::NmtState::kOperational) {
      operational = true;
    }
    handle(r);
  }
  if (!operational) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) +
                             ": no heartbeat 'operational' after NMT start (0x1017 = " +
                             std::to_string(o_.drive_heartbeat_ms) + " ms)");
  }
  tpdo1_cycle_ = tpdo2_cycle_ = tpdo3_cycle_ = ~std::uint64_t{0};
  if (!prime()) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) +
                             (estop_ ? ": no TPDO1, TPDO2 and TPDO3" : ": no TPDO1 and TPDO2") +
                             " answered the first SYNC (PDO mapping?)");
  }
}

void EposBackend::enable_by_sdo() {
  sdo_->download_u16(od::kControlword, 0, cw::kEnableOperation);
  for (int i = 0; i < 20; ++i) {
    statusword_ = static_cast<std::uint16_t>(sdo_->upload_u32(od::kStatusword, 0));
    if (drive_state() == State::kOperationEnabled) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (drive_state() != State::kOperationEnabled) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) +
                             ": enable operation not reached (statusword " + hex(statusword_, 4) +
                             ")");
  }
  controlword_ = cw::kEnableOperation;
}

void EposBackend::loop_exited() {
  if (!sdo_ || !consumer_armed_) return;
  try {
    // Our heartbeat first (the consumer's timer restarts), then the consumer off: the drive
    // stops watching for us within a millisecond of the loop's last SYNC.
    bus_->write(canopen::encode_heartbeat(static_cast<std::uint8_t>(o_.master_node_id),
                                          canopen::NmtState::kOperational));
    sdo_->download_u32(od::kConsumerHeartbeat, 1, 0);
    consumer_armed_ = false;
  } catch (const std::exception& e) {
    last_error_ = std::string("disarming the drive's heartbeat consumer: ") + e.what();
  }
}

void EposBackend::stop_node() noexcept {
  if (!sdo_) return;
  try {
    // Disarm the drive's heartbeat consumer while ours still counts (we are about to stop it on
    // purpose), disable voltage now (an RPDO would wait for a SYNC), back to pre-operational:
    // no PDOs. The drive ends switch on disabled, with nothing to report.
    loop_exited();
    sdo_->download_u16(od::kControlword, 0, cw::kDisableVoltage);
    bus_->write(canopen::encode_nmt(canopen::NmtCommand::kEnterPreOperational,
                                    static_cast<std::uint8_t>(o_.node_id)));
  } catch (const std::exception& e) {
    last_error_ = e.what();
  }
  looping_ = false;
  want_enabled_ = false;
  want_quick_stop_ = false;
}

// ------------------------------------------------------------------ real time

void EposBackend::handle(const can::Received& r) {
  const can::Frame& f = r.frame;
  if (f.can_id & CAN_ERR_FLAG) return;  // folded into the bus's error state
  const canopen::CobId c = canopen::classify(f);
  if (c.node != o_.node_id) return;
  const bool epos4 = o_.device == config::EposDevice::kEpos4;
  const std::int64_t t = r.timestamp_ns != 0 ? r.timestamp_ns : realtime_ns();
  // A TPDO is this cycle's only if it answers the latest SYNC: the oldest SYNC still waiting
  // for it, within its window (CiA 301 0x1007), is the latest (SyncAnswers). Anything else is
  // old or late data.
  const auto latest = [&](int tpdo) {
    const canopen::SyncAnswers::Answer a = answers_.attribute(tpdo, t, window_ns_);
    if (a == canopen::SyncAnswers::Answer::kLatest) return true;
    ++stats_.late_tpdos;
    if (a == canopen::SyncAnswers::Answer::kEarlier) ++stats_.earlier_answers;
    return false;
  };
  switch (c.function) {
    case canopen::Function::kTpdo1: {
      if (f.len != 8) return;  // a PDO length error: not our mapping
      if (!latest(1)) return;
      statusword_ = static_cast<std::uint16_t>(canopen::unpack(f.data, 0, 2));
      const auto pos = static_cast<std::int32_t>(canopen::unpack(f.data, 2, 4));
      if (have_position_) {
        counts_ += static_cast<std::int32_t>(static_cast<std::uint32_t>(pos) -
                                             static_cast<std::uint32_t>(position_));
      } else {
        counts_ = pos;
        have_position_ = true;
      }
      position_ = pos;
      // Bytes 6-7: the SRPAR's analog input [mV], the torque axis's torque actual [per mille].
      (axis_ == EposAxis::kTorque ? torque_actual_ : analog_mv_) =
          static_cast<std::int16_t>(canopen::unpack(f.data, 6, 2));
      tpdo1_cycle_ = cycle_;
      return;
    }
    case canopen::Function::kTpdo2: {
      if (f.len != (epos4 ? 8 : 6)) return;
      if (!latest(2)) return;
      if (axis_ == EposAxis::kTorque) {
        decode_torque_tpdo2(f);
        tpdo2_cycle_ = cycle_;
        return;
      }
      velocity_raw_ = static_cast<std::int32_t>(canopen::unpack(f.data, 0, 4));
      current_ma_ = epos4 ? static_cast<std::int32_t>(canopen::unpack(f.data, 4, 4))
                          : static_cast<std::int16_t>(canopen::unpack(f.data, 4, 2));
      tpdo2_cycle_ = cycle_;
      return;
    }
    case canopen::Function::kTpdo3: {
      if (!estop_ || f.len != digital_inputs_entry(o_.device).bits / 8) return;
      if (!latest(3)) return;
      digital_inputs_ = canopen::unpack(f.data, 0, f.len);
      tpdo3_cycle_ = cycle_;
      return;
    }
    case canopen::Function::kEmcy: {
      const auto e = canopen::decode_emcy(f);
      if (!e) return;
      ++stats_.emcy;
      emcy_code_ = e->error_code;
      if (e->error_code != 0) stats_.last_emcy_code = e->error_code;
      return;
    }
    case canopen::Function::kHeartbeat: {
      const auto hb = canopen::decode_heartbeat(f);
      if (!hb) return;
      heartbeat_cycle_ = cycle_;
      if (hb->state == canopen::NmtState::kBootUp) {
        boot_seen_ = true;  // in the loop: the drive was power-cycled or reset
        if (looping_) {
          ++stats_.boot_ups_in_loop;
          // Its position counter restarted: the next activate() restores it from here.
          power_cycle_pending_ = true;
          position_at_power_cycle_ = position_;
        }
      }
      return;
    }
    default:
      return;
  }
}

void EposBackend::pump() {
  if (pumped_cycle_ == cycle_) return;
  pumped_cycle_ = cycle_;
  for (;;) {
    can::Received r;
    if (bus_->read(r, 0) != can::BusStatus::kOk) return;
    handle(r);
  }
}

bool EposBackend::fresh() const {
  return tpdo1_cycle_ == cycle_ && tpdo2_cycle_ == cycle_ && (!estop_ || tpdo3_cycle_ == cycle_);
}

HalStatus EposBackend::link_status() const {
  const can::BusErrorState& e = bus_->error_state();
  if (e.bus_off) return HalStatus::kCommunicationError;
  if (looping_ && boot_seen_) return HalStatus::kCommunicationError;
  if (looping_ && cycle_ - heartbeat_cycle_ > heartbeat_timeout_cycles_) {
    return HalStatus::kCommunicationError;
  }
  return HalStatus::kOk;
}

HalStatus EposBackend::sync() {
  if (!drive_.active()) return HalStatus::kNotActive;
  looping_ = true;
  if (fresh()) {
    ++stats_.fresh_cycles;
  } else {
    ++stats_.missing_cycles;
  }
  const State state = drive_state();
  std::uint16_t word;
  if (fault_reset_) {
    // Bit 7 must rise: low for a cycle if it was high, then high until the fault is gone.
    word = (controlword_ & cw::kFaultReset) ? 0x0000 : cw::kFaultReset;
    if (state != State::kFault && state != State::kFaultReactionActive) {
      fault_reset_ = false;
      word = canopen::cia402::controlword_toward(state, want_enabled_);
    }
  } else if (want_quick_stop_ &&
             (state == State::kOperationEnabled || state == State::kQuickStopActive)) {
    word = cw::kQuickStop;
  } else {
    word = canopen::cia402::controlword_toward(state, want_enabled_ && !want_quick_stop_);
  }
  controlword_ = word;
  const bool applying = state == State::kOperationEnabled && word == cw::kEnableOperation;
  const can::Frame rpdo = command_frame(word, applying ? target_raw_ : 0);
  // RPDO first, then SYNC: the drive applies this command at this SYNC, and samples the TPDOs
  // at it: one sample from measurement to actuation (README, EPOS backend).
  HalStatus st = HalStatus::kOk;
  if (bus_->write(rpdo) != can::BusStatus::kOk) st = HalStatus::kCommunicationError;
  sync_time_ns_ = realtime_ns();
  if (bus_->write(canopen::encode_sync()) != can::BusStatus::kOk) {
    st = HalStatus::kCommunicationError;
  } else {
    answers_.on_sync(sync_time_ns_);
    stats_.lost_answers = answers_.realignments();
  }
  ++cycle_;
  ++stats_.syncs;
  if (cycle_ % heartbeat_every_ == 0) {
    bus_->write(canopen::encode_heartbeat(static_cast<std::uint8_t>(o_.master_node_id),
                                          canopen::NmtState::kOperational));
  }
  stats_.tx_dropped = bus_->error_state().tx_dropped;
  if (lockstep_) {
    // Simulated clock: wait for this SYNC's TPDOs (bounded by the window).
    pumped_cycle_ = cycle_;
    while (!fresh()) {
      const std::int64_t left_ms = (sync_time_ns_ + window_ns_ - realtime_ns()) / 1'000'000;
      if (left_ms < 0) break;
      can::Received r;
      const can::BusStatus rs = bus_->read(r, static_cast<int>(left_ms) + 1);
      if (rs == can::BusStatus::kOk) {
        handle(r);
      } else if (rs != can::BusStatus::kTimeout) {
        break;
      }
    }
    // The window waited out: what did not answer is lost (SyncAnswers).
    if (!fresh()) answers_.give_up();
  }
  return st;
}

can::Frame EposBackend::command_frame(std::uint16_t word, std::int32_t target) const {
  // Velocity axis: 0x60FF INTEGER32 (6 bytes); torque axis: 0x6071 INTEGER16 (4 bytes).
  std::uint8_t d[6];
  canopen::pack(d, 0, word, 2);
  const bool torque = axis_ == EposAxis::kTorque;
  canopen::pack(d, 2, static_cast<std::uint32_t>(target), torque ? 2 : 4);
  return can::make_frame(canopen::kRpdoBase[0] + static_cast<canid_t>(o_.node_id),
                         std::span<const std::uint8_t>(d, torque ? 4 : 6));
}

std::string EposBackend::report() const {
  char b[1024];
  const std::string tpdo3 = estop_ ? ", TPDO3 " + std::to_string(pdos_[3].bytes()) + " B" : "";
  std::snprintf(
      b, sizeof(b),
      "    %-34s %s\n    %-34s %s, node %d, master heartbeat %d\n"
      "    %-34s %d (SYNC, RPDO1 %zu B, TPDO1 %zu B, TPDO2 %zu B%s)\n"
      "    %-34s %d bits nominal, %d worst-case stuffed\n"
      "    %-34s %.1f %% nominal, %.1f %% worst case\n"
      "    %-34s %llu sent, %llu with every TPDO in the window, %llu missing\n"
      "    %-34s %llu late TPDOs (%llu answering an earlier SYNC, %llu taken as lost), %llu EMCY "
      "(last 0x%04X: %s), %llu tx dropped\n",
      "drive", stats_.identity.c_str(), "bus", o_.bus.c_str(), o_.node_id, o_.master_node_id,
      "frames per cycle", stats_.bus_load.frames, pdos_[0].bytes(), pdos_[1].bytes(),
      pdos_[2].bytes(), tpdo3.c_str(), "bits per cycle", stats_.bus_load.bits_nominal,
      stats_.bus_load.bits_worst_case, "bus load at 1 Mbit/s", 100.0 * stats_.bus_load.load_nominal,
      100.0 * stats_.bus_load.load_worst_case, "SYNCs",
      static_cast<unsigned long long>(stats_.syncs),
      static_cast<unsigned long long>(stats_.fresh_cycles),
      static_cast<unsigned long long>(stats_.missing_cycles), "faults seen",
      static_cast<unsigned long long>(stats_.late_tpdos),
      static_cast<unsigned long long>(stats_.earlier_answers),
      static_cast<unsigned long long>(stats_.lost_answers),
      static_cast<unsigned long long>(stats_.emcy), stats_.last_emcy_code,
      std::string(stats_.last_emcy_code ? canopen::emcy_name(stats_.last_emcy_code)
                                        : std::string_view("none"))
          .c_str(),
      static_cast<unsigned long long>(stats_.tx_dropped));
  std::string r = b;
  if (axis_ == EposAxis::kTorque) {
    std::snprintf(
        b, sizeof(b), "    %-34s CST (10), 1 per mille = %.4f N m at theta (0x6076 = %u uN m)\n",
        "mode", torque_units_.per_mille, static_cast<unsigned>(torque_units_.rated_torque_unm));
    r += b;
  }
  if (estop_) {
    const canopen::PdoEntry e = digital_inputs_entry(o_.device);
    std::snprintf(b, sizeof(b),
                  "    %-34s bit %d of 0x%04X%s (normally closed: 1 while released)\n",
                  "emergency-stop input", *o_.emergency_stop_bit, e.index, e.subindex ? ":01" : "");
    r += b;
  }
  r += home_report_line(home_);
  r += "    " + std::string("device description") + std::string(34 - 18, ' ') + " " +
       description_->title() + "\n";
  if (!startup_steps_.empty()) {
    r += "    start-up (CiA 402)\n";
    for (const std::string& step : startup_steps_) r += "    " + step + "\n";
  }
  if (!last_error_.empty()) r += "    last error                         " + last_error_ + "\n";
  return r;
}

// ------------------------------------------------------------------ components

HalStatus EposDrive::on_configure() {
  try {
    // Checked before anything is sent: an object the drive lacks, a wrong size, a value out of
    // its range would otherwise abort half-way through the start-up.
    if (const std::string why = b_.check_startup_plan(); !why.empty()) {
      throw std::runtime_error("node " + std::to_string(b_.o_.node_id) + ": " + why);
    }
    b_.open_and_boot();
    b_.configure_node();
    return HalStatus::kOk;
  } catch (const std::exception& e) {
    b_.last_error_ = e.what();
    b_.stop_after_failed_start();
    return HalStatus::kCommunicationError;
  }
}

HalStatus EposDrive::on_activate() {
  try {
    b_.start_node();
    // The SRPAR's ankle angle needs the motor encoder's zero (homing and the home check); the
    // rotary joint's torque axis reads its link angle from the link encoder and is not homed.
    if (b_.axis_ == EposAxis::kVelocity) b_.home_and_check();
    return HalStatus::kOk;
  } catch (const std::exception& e) {
    b_.last_error_ = e.what();
    b_.stop_after_failed_start();
    return HalStatus::kCommunicationError;
  }
}

HalStatus EposDrive::on_deactivate() {
  b_.stop_node();
  return HalStatus::kOk;
}

HalStatus EposDrive::on_error() {
  b_.stop_node();
  return HalStatus::kOk;
}

HalStatus EposDrive::read(DriveStatus& s) {
  if (!active()) return HalStatus::kNotActive;
  b_.pump();
  const HalStatus link = b_.link_status();
  if (link != HalStatus::kOk) return link;
  switch (b_.drive_state()) {
    case State::kOperationEnabled:
      s.state = DriveState::kEnabled;
      break;
    case State::kQuickStopActive:
      s.state = DriveState::kQuickStopActive;
      break;
    case State::kFault:
    case State::kFaultReactionActive:
      s.state = DriveState::kFault;
      break;
    default:
      s.state = DriveState::kDisabled;
  }
  // A drive that leaves operation enabled without being asked (its own quick stop on a lost
  // heartbeat, its quick-stop input, a disable by another master) no longer does what the loop
  // commands: that is a drive fault, with the last EMCY code if there was one.
  if (s.state == DriveState::kEnabled && b_.want_enabled_) b_.reached_enabled_ = true;
  if (b_.reached_enabled_ && b_.want_enabled_ && !b_.want_quick_stop_ &&
      s.state != DriveState::kEnabled) {
    s.state = DriveState::kFault;
  }
  s.fault_code = b_.emcy_code_ != 0 ? b_.emcy_code_ : b_.stats_.last_emcy_code;
  s.command_limited = b_.limited_;
  s.velocity = b_.velocity_raw_ * b_.velocity_scale_;
  if (b_.axis_ == EposAxis::kTorque) {
    // 0x6077 is the drive's current times K_t in per mille; the current back from it.
    s.torque = b_.torque_units_.to_torque(b_.torque_actual_);
    s.current = s.torque * b_.torque_units_.amperes_per_torque;
  } else {
    s.current = b_.current_ma_ * 1e-3;
    s.torque = b_.torque_constant_ * s.current;
  }
  s.sample = b_.tpdo2_cycle_;
  return s.state == DriveState::kFault ? HalStatus::kDeviceFault : HalStatus::kOk;
}

HalStatus EposDrive::write(const DriveCommand& c) {
  if (!active()) return HalStatus::kNotActive;
  if (!std::isfinite(c.value)) return HalStatus::kInvalidCommand;  // keep the last valid one
  b_.limited_ = std::abs(c.value) > limit_;
  const double v = b_.limited_ ? std::copysign(limit_, c.value) : c.value;
  b_.target_raw_ = b_.axis_ == EposAxis::kTorque
                       ? b_.torque_target(v)
                       : static_cast<std::int32_t>(std::lround(v / b_.velocity_scale_));
  return HalStatus::kOk;
}

HalStatus EposDrive::enable() {
  if (!active()) return HalStatus::kNotActive;
  if (b_.drive_state() == State::kFault) return HalStatus::kDeviceFault;
  b_.want_enabled_ = true;
  b_.want_quick_stop_ = false;
  b_.reached_enabled_ = false;
  if (!b_.looping_) {
    try {
      b_.require_emergency_stop_released("before the enable");
      b_.enable_by_sdo();
    } catch (const std::exception& e) {
      b_.last_error_ = e.what();
      return HalStatus::kCommunicationError;
    }
  }
  return HalStatus::kOk;
}

HalStatus EposDrive::disable() {
  if (!active()) return HalStatus::kNotActive;
  b_.want_enabled_ = false;
  b_.want_quick_stop_ = false;
  return HalStatus::kOk;
}

HalStatus EposDrive::quick_stop() {
  if (!active()) return HalStatus::kNotActive;
  if (b_.drive_state() == State::kOperationEnabled) b_.want_quick_stop_ = true;
  return b_.drive_state() == State::kFault ? HalStatus::kDeviceFault : HalStatus::kOk;
}

HalStatus EposDrive::reset_fault() {
  if (!active()) return HalStatus::kNotActive;
  b_.fault_reset_ = true;
  return HalStatus::kOk;
}

HalStatus EposEncoder::read(EncoderSample& s) {
  if (!active()) return HalStatus::kNotActive;
  b_.pump();
  const HalStatus link = b_.link_status();
  if (link != HalStatus::kOk) return link;
  s.counts = b_.counts_;
  s.angle = static_cast<double>(b_.counts_) * radians_per_count();
  s.sample = b_.tpdo1_cycle_;
  return HalStatus::kOk;
}

HalStatus EposEmergencyStop::read(EmergencyStopSample& s) {
  if (!active()) return HalStatus::kNotActive;
  b_.pump();
  const HalStatus link = b_.link_status();
  if (link != HalStatus::kOk) return link;
  s.released = ((b_.digital_inputs_ >> bit_) & 1u) != 0;
  s.sample = b_.tpdo3_cycle_;
  return HalStatus::kOk;
}

HalStatus EposPotentiometer::read(PotentiometerSample& s) {
  if (!active()) return HalStatus::kNotActive;
  b_.pump();
  const HalStatus link = b_.link_status();
  if (link != HalStatus::kOk) return link;
  const double vs = calibration().supply_voltage();
  s.voltage = b_.analog_mv_ * 1e-3;
  s.sample = b_.tpdo1_cycle_;
  if (b_.analog_mv_ <= 0 || s.voltage >= vs) {
    s.deflection = calibration().voltage_to_deflection(std::fmin(std::fmax(s.voltage, 0.0), vs));
    return HalStatus::kOutOfRange;
  }
  s.deflection = calibration().voltage_to_deflection(s.voltage);
  return HalStatus::kOk;
}

}  // namespace seactl::hal::epos
