#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seactl/config/epos_options.h"
#include "seactl/config/rig_config.h"
#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/canopen/cia402.h"
#include "seactl/hal/canopen/device_description.h"
#include "seactl/hal/canopen/pdo.h"
#include "seactl/hal/canopen/sdo_client.h"
#include "seactl/hal/canopen/sync_answers.h"
#include "seactl/hal/emergency_stop_input.h"
#include "seactl/hal/epos/epos_homing.h"
#include "seactl/hal/epos/epos_startup.h"
#include "seactl/hal/epos/epos_torque_axis.h"
#include "seactl/hal/hardware_backend.h"

namespace seactl::hal::epos {

/// What the master counted, for the run report.
struct EposLinkStats {
  std::uint64_t syncs = 0;
  std::uint64_t fresh_cycles = 0;  ///< cycles whose TPDOs all came within the SYNC window
  std::uint64_t late_tpdos = 0;    ///< TPDOs that did not answer the latest SYNC (not used)
  /// Of those, the ones that answered an earlier SYNC inside its window (SyncAnswers): a later
  /// SYNC was out before they came (the master's late cycles caught up back to back).
  std::uint64_t earlier_answers = 0;
  /// Answers taken as lost while the drive answered but stayed a SYNC behind (SyncAnswers).
  std::uint64_t lost_answers = 0;
  std::uint64_t missing_cycles = 0;  ///< cycles with a TPDO missing at read time
  std::uint64_t emcy = 0;
  std::uint16_t last_emcy_code = 0;
  std::uint64_t tx_dropped = 0;
  std::uint64_t boot_ups_in_loop = 0;
  canopen::BusLoad bus_load;
  std::string identity;  ///< "device type 0x00020192, vendor 0x000000FB, product ..., name ..."
};

class EposBackend;

/// What the drive regulates: the SRPAR's velocity (CSV 9 / PVM 3) or the rotary joint's torque
/// (CST 10).
enum class EposAxis : std::uint8_t { kVelocity, kTorque };

/// The EPOS as a Drive: the CiA 402 state machine driven through the RPDO's controlword, the
/// command in the RPDO, the state and measurements from the TPDOs.
class EposDrive final : public Drive {
 public:
  EposDrive(EposBackend& b, double command_limit, EposAxis axis)
      : Drive(axis == EposAxis::kTorque ? "epos_torque_drive" : "epos_velocity_drive"),
        b_(b),
        limit_(command_limit),
        mode_(axis == EposAxis::kTorque ? DriveMode::kTorque : DriveMode::kVelocity) {}
  DriveMode mode() const override { return mode_; }
  double command_limit() const override { return limit_; }
  HalStatus read(DriveStatus& status) override;
  HalStatus write(const DriveCommand& command) override;
  /// Before the loop's first sync(), a configure-time call: the enable sequence by SDO, waited
  /// for (bounded by the SDO timeout). After it, only a request the next RPDOs carry out.
  HalStatus enable() override;
  HalStatus disable() override;
  HalStatus quick_stop() override;
  HalStatus reset_fault() override;

 protected:
  HalStatus on_configure() override;
  HalStatus on_activate() override;
  HalStatus on_deactivate() override;
  HalStatus on_error() override;

 private:
  EposBackend& b_;
  double limit_;
  DriveMode mode_;
};

/// The motor encoder: a view on 0x6064 of TPDO1, accumulated to 64 bits.
class EposEncoder final : public EncoderReader {
 public:
  EposEncoder(EposBackend& b, std::int64_t counts_per_rev)
      : EncoderReader("motor_encoder", counts_per_rev), b_(b) {}
  HalStatus read(EncoderSample& s) override;

 private:
  EposBackend& b_;
};

/// The rotary joint's link encoder: a view on 0x60E4:02 of TPDO2 (the EPOS4's sensor 2),
/// accumulated to 64 bits.
class EposLinkEncoder final : public EncoderReader {
 public:
  EposLinkEncoder(EposBackend& b, std::int64_t counts_per_rev)
      : EncoderReader("link_encoder", counts_per_rev), b_(b) {}
  HalStatus read(EncoderSample& s) override;

 private:
  EposBackend& b_;
};

/// The spring potentiometer: a view on the EPOS analog input of TPDO1 [mV].
class EposPotentiometer final : public PotentiometerReader {
 public:
  EposPotentiometer(EposBackend& b, const LogTaperCalibration& cal)
      : PotentiometerReader("spring_potentiometer", cal), b_(b) {}
  HalStatus read(PotentiometerSample& s) override;

 private:
  EposBackend& b_;
};

/// The operator's emergency-stop switch on a digital input of the drive
/// (epos.emergency_stop_input): a view on bit N of 0x60FD (EPOS4) / 0x2071:01 (EPOS2) in TPDO3, 1
/// while released.
class EposEmergencyStop final : public EmergencyStopInput {
 public:
  EposEmergencyStop(EposBackend& b, int bit)
      : EmergencyStopInput("emergency_stop"), b_(b), bit_(bit) {}
  HalStatus read(EmergencyStopSample& s) override;

 private:
  EposBackend& b_;
  int bit_;
};

/// The SRPAR on a maxon EPOS over CANopen: one drive, its encoder and the potentiometer on its
/// analog input, on one bus. configure() boots and configures the node by NMT and SDO (PDO
/// mapping, mode, units, heartbeats); activate() starts it; the loop's read()/write()/sync()
/// exchange PDOs only, never block (but in lock-step on a simulated clock) and allocate nothing.
class EposBackend final : public HardwareBackend {
 public:
  /// `lockstep`: the loop runs on a simulated clock; sync() then waits (within the lock-step
  /// window) for the drive's TPDOs, so that the run is as deterministic as the drive.
  EposBackend(const config::SrparRig& rig, const config::EposOptions& options, bool lockstep);
  /// The rotary joint: an EPOS4 in Cyclic Synchronous Torque (mode 10), the motor encoder on
  /// 0x6064 and the link encoder on 0x60E4:02, torques in per mille of 0x6076 (epos_torque_axis.h).
  EposBackend(const config::RotaryRig& rig, const config::EposOptions& options, bool lockstep);
  ~EposBackend() override;

  Drive& drive() override { return drive_; }
  EncoderReader& motor_encoder() override { return encoder_; }
  EncoderReader* link_encoder() override { return link_ ? &*link_ : nullptr; }
  PotentiometerReader* spring_potentiometer() override { return pot_ ? &*pot_ : nullptr; }
  EmergencyStopInput* emergency_stop_input() override { return estop_ ? &*estop_ : nullptr; }
  std::span<HardwareComponent* const> components() override {
    return {components_.data(), estop_ ? 4u : 3u};
  }
  HalStatus sync() override;
  /// Disarms the drive's watch of our heartbeat (0x1016:01 = 0) while our heartbeat still
  /// runs: a normal stop must not look like a dead master to the drive (no EMCY 0x8130).
  void loop_exited() override;
  std::string error_detail() const override { return last_error_; }
  std::string report() const override;

  const EposLinkStats& stats() const { return stats_; }
  /// The reason of the last failure of configure/activate, named ("node 1: SDO abort ...").
  const std::string& last_error() const { return last_error_; }
  const std::vector<canopen::PdoConfig>& pdos() const { return pdos_; }
  /// The description the start-up plan is checked against (epos.device_description, or the
  /// built-in table of epos.device).
  const canopen::DeviceDescription& description() const { return *description_; }
  const StartupInputs& startup_inputs() const { return startup_; }
  /// The start-up plan against the description: empty, or why the drive would refuse it. Also
  /// what check-config reports; configure() refuses to send anything unless it is empty.
  std::string check_startup_plan() const;
  /// What start-up did to bring the drive from the state it found to switched on, one step a
  /// line ("statusword 0x0617: quick stop active (left by an earlier run)", ...).
  const std::vector<std::string>& startup_steps() const { return startup_steps_; }
  EposAxis axis() const { return axis_; }
  /// How the last start-up set the encoder's zero, and what the home check measured.
  const HomeReport& home_report() const { return home_; }
  /// The drive rebooted in the loop (its boot-up message): the next activate() restores the
  /// zero from the last position seen before it instead of homing by the configured method.
  bool power_cycled() const override { return power_cycle_pending_; }

 private:
  friend class EposDrive;
  friend class EposEncoder;
  friend class EposLinkEncoder;
  friend class EposPotentiometer;
  friend class EposEmergencyStop;

  void init_cycle_counts(double sample_time);
  void init_emergency_stop();  // both constructors, after the components
  /// Start-up (homing, the home check, before the enable): the switch as the last TPDO3 showed
  /// it; pressed (or its circuit open) throws, naming it. Not real-time.
  void require_emergency_stop_released(const char* when);
  bool emergency_stop_pressed() const;
  /// The description and the start-up inputs (both constructors).
  void init_startup(double quick_stop_deceleration, double max_command, double command_per_unit);
  /// The RPDO1 of this cycle: controlword and target (velocity or torque), at the mapped length.
  can::Frame command_frame(std::uint16_t controlword, std::int32_t target) const;
  // The torque axis (epos_torque_axis.cpp).
  void check_rated_torque();                      // configure time: 0x6076 against the joint file
  void decode_torque_tpdo2(const can::Frame& f);  // real time
  std::int32_t torque_target(double torque) const { return torque_units_.to_target(torque); }

  // Configure-time (blocking).
  void open_and_boot();
  void configure_node();
  /// From whatever CiA 402 state the drive is in (fault, quick stop active, operation enabled
  /// left by a master that died, switched on, ...) to switch on disabled, by SDO, each step
  /// named in startup_steps_; a drive still moving is quick-stopped to rest first.
  void bring_to_switch_on_disabled();
  canopen::cia402::State read_drive_state();
  void wait_standstill(const char* why);
  void start_node();
  void enable_by_sdo();
  void stop_node() noexcept;
  void stop_after_failed_start() noexcept;
  void collect(const can::Received& r);  // frames met during SDO transfers
  /// Outside the loop (start-up, homing, stop): our heartbeat if heartbeat_producer_ms has
  /// passed since the last, so that the drive's consumer never sees a silent master while we
  /// talk to it by SDO. The loop's sync() produces it in the loop.
  void keep_alive();
  // Homing and the home check (epos_homing.cpp): configure time, blocking, named errors.
  void home_and_check();
  void run_homing(const HomingPlan& plan);
  void check_home(const config::EposHomeCheckOptions& o);
  void exchange_sync(std::uint16_t controlword);
  bool prime();  // one SYNC and its TPDOs before the loop

  // Real-time.
  void pump();
  void handle(const can::Received& r);
  bool fresh() const;
  HalStatus link_status() const;
  canopen::cia402::State drive_state() const {
    return canopen::cia402::decode_statusword(statusword_);
  }

  config::EposOptions o_;
  SrparPlatform platform_;
  UrdfJoint ankle_;
  double ts_;
  HomeReport home_;
  bool power_cycle_pending_ = false;
  std::int32_t position_at_power_cycle_ = 0;
  int startup_misses_ = 0;  // consecutive start-up SYNCs without their TPDOs  // 0x6064 of the last
                            // TPDO1 before the boot-up
  bool lockstep_;
  EposAxis axis_ = EposAxis::kVelocity;
  TorqueUnits torque_units_;  // the torque axis
  double torque_constant_;
  double profile_acceleration_;  ///< PVM's 0x6083/0x6084 [rad/s^2] (EPOS2)
  double velocity_scale_;        // rad/s per unit
  std::vector<canopen::PdoConfig> pdos_;
  std::shared_ptr<const canopen::DeviceDescription> description_;
  StartupInputs startup_;
  std::vector<std::string> startup_steps_;
  bool consumer_armed_ = false;  // 0x1016:01 holds our heartbeat (until loop_exited/stop)
  std::chrono::steady_clock::time_point last_keep_alive_{};
  EposDrive drive_;
  EposEncoder encoder_;
  std::optional<EposPotentiometer> pot_;    // the SRPAR
  std::optional<EposLinkEncoder> link_;     // the rotary joint
  std::optional<EposEmergencyStop> estop_;  // epos.emergency_stop_input
  std::array<HardwareComponent*, 4> components_;

  std::unique_ptr<can::CanBus> bus_;
  std::unique_ptr<canopen::SdoClient> sdo_;
  EposLinkStats stats_;
  std::string last_error_;

  // Loop state (plain values, no allocation).
  bool configured_ = false;
  bool looping_ = false;           // the first sync() has run
  std::uint64_t cycle_ = 0;        // SYNCs sent
  std::int64_t sync_time_ns_ = 0;  // CLOCK_REALTIME of the last SYNC (the kernel stamps' clock)
  std::int64_t window_ns_ = 0;
  canopen::SyncAnswers answers_;  // which SYNC each TPDO answers
  std::uint64_t pumped_cycle_ = ~std::uint64_t{0};
  std::uint64_t tpdo1_cycle_ = 0, tpdo2_cycle_ = 0;    // cycle of the last fresh TPDO
  std::uint64_t tpdo3_cycle_ = 0;                      // (the emergency-stop input's)
  std::uint32_t digital_inputs_ = 0;                   // 0x60FD / 0x2071:01 of TPDO3
  std::uint64_t tpdo1_sample_ = 0, tpdo2_sample_ = 0;  // sample index the readers report
  std::uint64_t heartbeat_cycle_ = 0;
  std::uint64_t heartbeat_timeout_cycles_ = 0;
  std::uint64_t heartbeat_every_ = 0;
  bool boot_seen_ = false;
  bool have_tpdo_ = false;
  std::uint16_t statusword_ = 0;
  std::int32_t position_ = 0;
  std::int64_t counts_ = 0;
  bool have_position_ = false;
  std::int16_t analog_mv_ = 0;
  std::int32_t velocity_raw_ = 0;
  std::int32_t current_ma_ = 0;
  std::int16_t torque_actual_ = 0;  // 0x6077 [per mille] (torque axis)
  std::int32_t link_position_ = 0;  // 0x60E4:02 [inc] (torque axis)
  std::int64_t link_counts_ = 0;
  bool have_link_position_ = false;
  std::uint16_t emcy_code_ = 0;
  std::uint16_t controlword_ = 0;
  std::int32_t target_raw_ = 0;
  bool limited_ = false;
  bool want_enabled_ = false;
  bool want_quick_stop_ = false;
  bool fault_reset_ = false;
  bool reached_enabled_ = false;  // operation enabled seen since the last enable request
};

}  // namespace seactl::hal::epos
