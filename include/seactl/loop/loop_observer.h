#pragma once

#include "seactl/control/rig_controller.h"
#include "seactl/hal/drive.h"
#include "seactl/hal/ground_truth.h"
#include "seactl/loop/fixed_rate_executor.h"
#include "seactl/telemetry/telemetry_types.h"

namespace seactl::loop {

/// Everything one cycle of the rig loop saw and did, handed to each observer after the cycle.
struct CycleRecord {
  const CycleTiming& timing;
  const telemetry::CycleSample& sample;  ///< what telemetry got: what was written, measured
  const RigControlOutput& control;       ///< the controller's output (this cycle's if `controlled`)
  const hal::DriveStatus& drive;         ///< the drive's status read this cycle
  const hal::GroundTruth* truth;         ///< simulator only (nullptr on a rig), at read time
  bool controlled;  ///< the controller's command reached the drive (the supervisor let it through)
};

/// Sees every cycle of the loop, in the loop's thread, right after it: metrics and recorders.
/// on_cycle() must not allocate, lock or block (it runs in the real-time thread).
class LoopObserver {
 public:
  virtual ~LoopObserver() = default;
  virtual void on_cycle(const CycleRecord& record) noexcept = 0;
};

}  // namespace seactl::loop
