#pragma once

#include <memory>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/hal/hardware_backend.h"
#include "seactl/run/run_session.h"

namespace seactl::hal {

/// The backend a run file names (`backend:`), built for its rig. This is the one place that
/// knows every backend type; the core and the loop see only HardwareBackend.
std::unique_ptr<HardwareBackend> make_backend(const config::RunConfig& rc);

/// What can be checked of the backend offline, before anything is sent: for backend: epos, the
/// master's whole start-up plan (every object it writes, reads and maps, the command range)
/// against the drive's device description. `what` gets a line on what was checked. Returns
/// empty if it passes, else the first refusal, whole (it names the object and the file).
/// A description file that cannot be read is also a refusal.
std::string check_backend(const config::RunConfig& rc, std::string* what = nullptr);

/// A whole run: the run file's backend, then the core's run session on it. What `seactl run`,
/// every experiment and the closed-loop tests call.
run::RunSummary run_rig(const config::RunConfig& rc, const run::RunHooks& hooks = {});

}  // namespace seactl::hal
