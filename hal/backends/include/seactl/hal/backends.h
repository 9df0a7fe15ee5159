#pragma once

#include <memory>

#include "seactl/config/run_config.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/run/run_session.h"

namespace seactl::hal {

/// The backend a run file names (`backend:`), built for its rig. This is the one place that
/// knows every backend type; the core and the loop see only HardwareBackend.
std::unique_ptr<HardwareBackend> make_backend(const config::RunConfig& rc);

/// A whole run: the run file's backend, then the core's run session on it. What `seactl run`,
/// every experiment and the closed-loop tests call.
run::RunSummary run_rig(const config::RunConfig& rc, const run::RunHooks& hooks = {});

}  // namespace seactl::hal
