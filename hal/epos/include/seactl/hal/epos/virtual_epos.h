#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seactl/config/rig_config.h"
#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/canopen/cia402.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/hal/sim/srpar_sim_backend.h"

namespace seactl::hal::epos {

/// A fault the virtual drive injects, from its `at_sync`-th SYNC on.
struct VirtualEposFault {
  enum class Kind : std::uint8_t {
    kDropTpdo,       ///< no TPDOs for `value` SYNCs (0: for good)
    kLateTpdo,       ///< TPDOs sent `value` microseconds after their SYNC
    kEmcy,           ///< the drive faults with EMCY code `value` (e.g. 0x8611 following error)
    kHeartbeatLoss,  ///< the drive stops its heartbeat
    kBusOff,         ///< an error frame: the bus went off (CAN_ERR_BUSOFF)
    kSdoAbort,       ///< every SDO access to object `value` aborts (0x08000020), from the start
    kPowerCycle,     ///< the drive reboots: boot-up message, pre-operational, switch on disabled
    kQuickStop,      ///< the drive quick-stops by itself (its quick-stop input, a lost heartbeat)
    /// From the start: the position counter boots `amount` radians of the ankle away from
    /// the platform's true angle (an incremental encoder's zero is wherever the motor was).
    kEncoderOffset,
    /// From the start: every homing ends in a homing error (statusword bit 13).
    kHomingError,
    /// From SYNC `at_sync` on: the emergency-stop input (epos.emergency_stop_input) reads
    /// pressed, whatever sim.emergency_stop says and whatever the drive is doing (homing too).
    kEmergencyStopPress,
  };
  Kind kind = Kind::kDropTpdo;
  std::uint64_t at_sync = 0;
  std::uint32_t value = 0;
  double amount = 0.0;  ///< kEncoderOffset [rad]
};
std::string_view to_string(VirtualEposFault::Kind k);

/// Parses "drop-tpdo@2000[:N]", "late-tpdo@2000:3000", "emcy@2000:0x8611",
/// "heartbeat-loss@2000", "bus-off@2000", "sdo-abort:0x60C2", "power-cycle@2000",
/// "quick-stop@2000", "encoder-offset:0.5" (radians of the ankle), "homing-error",
/// "estop-press@2000".
/// Throws std::invalid_argument naming what was expected.
VirtualEposFault parse_virtual_epos_fault(std::string_view text);

/// What the virtual drive's device name says before its plant hash.
constexpr std::string_view kVirtualDriveTag = "seactl virtual drive; plant";

struct VirtualEposOptions {
  std::uint8_t node_id = 1;
  /// The object dictionary the drive has: a vendor's EDS/DCF, or the built-in table of its kind
  /// (nullptr: the EPOS4's). It aborts where such a drive would (ObjectDictionary::conform_to).
  std::shared_ptr<const canopen::DeviceDescription> description;
  /// The plant it simulates: its run file's RunConfig::plant_hash and name, told in its device
  /// name 0x1008 ("... (seactl virtual drive; plant HASH of FILE)") so that the master can refuse
  /// a drive that simulates another plant than its own run file's.
  std::string plant_hash;
  std::string plant_file;
  std::vector<VirtualEposFault> faults;
  /// The run file's epos.emergency_stop_input.bit: the drive's input that the rig's switch
  /// (sim.emergency_stop: released, pressed at press_at, its data lost at lost_at, from the
  /// first SYNC in operation enabled) sets, 1 while released. Unset: no switch wired.
  std::optional<int> emergency_stop_bit;
  std::FILE* log = nullptr;  ///< events, one a line (nullptr: none)
};

/// Percentiles of a set of durations [us].
struct LatencyFigures {
  std::size_t count = 0;
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};

struct VirtualEposReport {
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t missed_rpdos = 0;  ///< SYNCs (after the first) with no RPDO since the one before
  std::uint64_t sdo_requests = 0;
  std::uint64_t tpdos_sent = 0;
  std::uint64_t emcy_sent = 0;
  /// SYNC_k -> the first RPDO after it (the command computed from SYNC_k's TPDOs), and the
  /// RPDO -> the SYNC that applies it (must stay > 0), by the receive timestamps.
  LatencyFigures sync_to_rpdo, rpdo_to_sync;
  LatencyFigures sync_interval;
  bool heartbeat_lost = false;
  double heartbeat_silence_ms = 0.0;  ///< at the moment the consumer fired
  std::vector<std::string> events;
};

/// A simulated EPOS4 on a CAN bus: object dictionary, SDO server (abort 0x06020000 for an
/// object it lacks), NMT with boot-up, heartbeat producer and consumer (0x1016, 0x6007), EMCY,
/// PDOs mapped by SDO and exchanged on SYNC, the CiA 402 state machine, running the simulated
/// SRPAR (the sim backend: plant, patient, sensors) behind it, one sample per SYNC.
///
/// Its clock is the SYNC (1 sample each); without SYNCs for 20 samples its timers run on the
/// wall clock, and once the master's heartbeat is lost the plant does too, so that the quick
/// stop of 0x6007 completes when the master is gone.
class VirtualEpos {
 public:
  VirtualEpos(const config::SrparRig& rig, const config::SimOptions& sim, can::CanBus& bus,
              VirtualEposOptions options);
  /// The rotary-joint personality (virtual_rotary_drive.cpp): an EPOS4 in Cyclic Synchronous
  /// Torque (mode 10) in front of the simulated FourByThree joint of the run file (plant,
  /// Coulomb friction, backlash, payload changes, encoders), one sample per SYNC; the motor
  /// encoder on 0x6064, the link encoder on 0x60E4:02, torques per mille of 0x6076, which holds
  /// the joint file's motor rated torque (as EPOS Studio would have stored it).
  VirtualEpos(const config::RotaryRig& rig, const config::SimOptions& sim, can::CanBus& bus,
              VirtualEposOptions options);
  ~VirtualEpos();

  /// Serves the bus until `stop`.
  void run(const std::atomic<bool>& stop);
  void on_frame(const can::Received& r, std::int64_t now_ns);
  void on_idle(std::int64_t now_ns);

  canopen::cia402::State state() const { return state_; }
  canopen::NmtState nmt() const { return nmt_; }
  canopen::ObjectDictionary& dictionary() { return od_; }
  const sim::SrparSimBackend& plant() const { return *sim_; }
  /// The rotary personality's joint (nullptr for the SRPAR's drive).
  sim::RotarySimBackend* rotary_plant() { return rotary_.get(); }
  VirtualEposReport report() const;

 private:
  void build_dictionary(bool communication_only);
  void boot(bool full_reset);
  void event(const std::string& text);
  void on_sync(const can::Received& r, std::int64_t now_ns);
  void apply_controlword();
  void set_state(canopen::cia402::State s);
  void enter_fault(std::uint16_t code);
  void send(const can::Frame& f);
  void send_tpdos(std::int64_t now_ns);
  void refresh_measurements();
  /// 0x60FD and 0x2071:01 from the switch of sim.emergency_stop, at this SYNC.
  void update_digital_inputs();
  bool emergency_stop_lost() const;
  // The rotary personality (virtual_rotary_drive.cpp).
  void build_rotary_dictionary();
  void refresh_rotary_measurements();
  void apply_target_torque();
  void step_plant();
  void heartbeat_timers(std::int64_t now_ns);
  std::uint32_t check_mapping(std::uint16_t mapping_index, std::span<const std::uint8_t> v,
                              std::uint8_t sub);
  bool fault_active(VirtualEposFault::Kind k, std::uint32_t* value = nullptr) const;
  // Homing mode 6 (virtual_epos_homing.cpp): its objects, and one step per SYNC.
  void add_homing_objects();
  void step_homing();
  std::int64_t raw_counts() const;  // the plant's encoder, from its neutral
  std::int32_t home_offset() const;
  /// The simulated plant (SRPAR or rotary joint) back to its initial state: a new run.
  void reset_plant();  // 0x30B1 (EPOS4) or 0x607C (EPOS2), whichever it has
  void set_counter(std::int64_t value);

  /// The position counter 0x6064 is the plant's counts plus this (the boot's arbitrary zero,
  /// moved by homing).
  std::int64_t position_offset_ = 0;
  struct Homing {
    enum class Phase : std::uint8_t { kIdle, kSearch, kOffsetMove, kAttained, kError };
    Phase phase = Phase::kIdle;
    int direction = 0;
    double command = 0.0;  // [rad/s] of the motor, ramped
    std::int64_t target = 0;
    std::uint64_t syncs = 0;
    bool bit4 = false;
  } homing_;

  config::SrparRig rig_;
  config::SimOptions sim_options_;
  can::CanBus& bus_;
  VirtualEposOptions o_;
  std::unique_ptr<sim::SrparSimBackend> sim_;
  std::unique_ptr<sim::RotarySimBackend> rotary_;  // the rotary personality instead of sim_
  config::RotaryRig rotary_rig_;
  HardwareBackend* plant_backend_ = nullptr;  // sim_ or rotary_
  sim::SimDrive* sim_drive_ = nullptr;
  canopen::ObjectDictionary od_;
  std::unique_ptr<canopen::SdoServer> sdo_;
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  canopen::cia402::State state_ = canopen::cia402::State::kSwitchOnDisabled;
  std::uint16_t last_controlword_ = 0;
  bool controlword_written_ = false;

  struct Pending {
    can::Frame frame;
    std::int64_t due_ns;
  };
  std::vector<Pending> delayed_;
  std::array<can::Frame, 4> rpdo_pending_{};
  std::array<bool, 4> rpdo_has_{};

  // Time: one sample per SYNC, the wall clock between.
  double ts_;
  std::int64_t drive_ns_ = 0;
  std::int64_t last_tick_wall_ns_ = 0;
  bool free_running_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t master_heartbeat_ns_ = -1;  // drive time of the master's last heartbeat
  bool consumer_armed_ = false;
  // A run that ended the way a master ends one (it cleared 0x1016:01 while watched, then NMT
  // pre-operational, the drive off): the next master's boot starts a new run on a fresh plant.
  bool ran_ = false;                 // operation enabled since the last boot
  bool disarmed_by_master_ = false;  // 0x1016:01 = 0 written while the consumer was armed
  bool ended_quietly_ = false;
  bool quick_stop_reported_ = false;
  std::int64_t quick_stop_start_ns_ = 0;

  std::int64_t oe_first_sync_ = -1;  // the first SYNC in operation enabled (the switch's t = 0)
  bool estop_reported_ = false;
  bool estop_forced_ = false;  ///< an estop-press fault has pressed the switch
  // Measurement.
  std::int64_t last_sync_ts_ = 0;
  std::int64_t last_rpdo_ts_ = 0;
  bool rpdo_since_sync_ = false;
  bool awaiting_first_rpdo_ = false;
  std::vector<double> sync_to_rpdo_us_, rpdo_to_sync_us_, sync_interval_us_;
  VirtualEposReport report_;
};

}  // namespace seactl::hal::epos
