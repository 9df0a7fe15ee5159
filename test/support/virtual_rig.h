#pragma once

// A CAN hub and a virtual EPOS4 on it (the run file's rig: SRPAR or rotary joint), each in a
// thread of the test process, and a run config pointing the EPOS backend at them.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/can/can_hub.h"
#include "seactl/hal/epos/epos_device_tables.h"
#include "seactl/hal/epos/virtual_epos.h"

namespace seactl::test {

using hal::epos::VirtualEposFault;

/// A hub and a virtual drive on it, each in its own thread, for one test.
class VirtualRig {
 public:
  explicit VirtualRig(const config::RunConfig& rc, std::vector<VirtualEposFault> faults = {},
                      bool with_drive = true)
      : path_(std::filesystem::temp_directory_path() /
              ("seactl_epos_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) +
               ".sock")),
        hub_(path_) {
    hub_thread_ = std::thread([this] { hub_.run(stop_hub_); });
    if (!with_drive) return;
    bus_ = hal::can::open_bus(spec());
    hal::epos::VirtualEposOptions o;
    o.node_id = 1;
    o.faults = std::move(faults);
    // The drive the run file names (epos.device, epos.device_description): an EPOS2 run meets
    // an EPOS2's dictionary.
    o.description = hal::epos::drive_description(rc.epos);
    o.emergency_stop_bit = rc.epos.emergency_stop_bit;
    o.plant_hash = rc.plant_hash;
    o.plant_file = rc.file.filename().string();
    // The run file's rig: the SRPAR's velocity drive, or the rotary joint's CST personality.
    drive_ = rc.srpar ? std::make_unique<hal::epos::VirtualEpos>(*rc.srpar, rc.sim, *bus_, o)
                      : std::make_unique<hal::epos::VirtualEpos>(*rc.rotary, rc.sim, *bus_, o);
    drive_thread_ = std::thread([this] { drive_->run(stop_drive_); });
  }
  ~VirtualRig() {
    stop_drive_ = true;
    if (drive_thread_.joinable()) drive_thread_.join();
    stop_hub_ = true;
    hub_thread_.join();
  }
  std::string spec() const { return "unix:" + path_.string(); }
  hal::epos::VirtualEpos& drive() { return *drive_; }
  /// Stops the drive thread (its report is then stable).
  void stop_drive() {
    stop_drive_ = true;
    if (drive_thread_.joinable()) drive_thread_.join();
  }

 private:
  static inline int counter_ = 0;  // several rigs per process
  std::filesystem::path path_;
  hal::can::CanHub hub_;
  std::atomic<bool> stop_hub_{false}, stop_drive_{false};
  std::thread hub_thread_, drive_thread_;
  std::unique_ptr<hal::can::CanBus> bus_;
  std::unique_ptr<hal::epos::VirtualEpos> drive_;
};

/// A shipped run file (relative to config/) on the simulated clock for `duration` s, without
/// telemetry: the base of every run against the virtual drive.
inline config::RunConfig lockstep_run_config(const std::string& file, double duration) {
  config::RunConfig rc = config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/" + file);
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.loop.duration = duration;
  rc.telemetry.enabled = false;
  return rc;
}

inline config::RunConfig epos_config(config::RunConfig rc, const std::string& bus) {
  rc.backend = config::BackendKind::kEpos;
  rc.epos = config::EposOptions{};
  rc.epos.plant_hash = rc.plant_hash;  // the virtual drive simulates this run file's plant
  rc.epos.bus = bus;
  rc.epos.node_id = 1;
  // The lock-step wait for a SYNC's TPDOs. A loaded CI machine (a neighbour test, the sanitizer
  // build) can hold the virtual drive's thread off the CPU for tens of ms; the tests that assert
  // exact lock-step (no missing or late TPDO) need the wait to outlast that. An answering drive
  // ends the wait at once, so a long window costs nothing; the late-TPDO test sets its own.
  rc.epos.lockstep_window_ms = 1000;
  // Lock-step runs as fast as the machine allows; a loaded machine (the sanitizer build, CI
  // neighbours) can pause it for tens of ms, which the virtual drive's heartbeat consumer would
  // take for a dead master (it falls back to wall time after 20 ms without SYNC). The drive's
  // consumer is tested on the real-time clock (test/epos/epos_processes.sh); here it gets 500 ms.
  rc.epos.drive_heartbeat_consumer_ms = 500;
  return rc;
}

}  // namespace seactl::test
