#include "seactl/hal/backends.h"

#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/hal/sim/srpar_sim_backend.h"

namespace seactl::hal {

std::unique_ptr<HardwareBackend> make_backend(const config::RunConfig& rc) {
  switch (rc.backend) {
    case config::BackendKind::kSim:
      if (rc.rig == config::RigKind::kSrpar) {
        return std::make_unique<sim::SrparSimBackend>(*rc.srpar, rc.sim);
      }
      return std::make_unique<sim::RotarySimBackend>(*rc.rotary, rc.sim);
    case config::BackendKind::kEpos: {
      // On a simulated clock the master runs in lock-step with the drive (each SYNC waits for
      // its TPDOs). The SRPAR's EPOS runs velocity, the rotary joint's torque (CST).
      const bool lockstep = rc.loop.clock == config::ClockKind::kSimulated;
      if (rc.rig == config::RigKind::kSrpar) {
        return std::make_unique<epos::EposBackend>(*rc.srpar, rc.epos, lockstep);
      }
      return std::make_unique<epos::EposBackend>(*rc.rotary, rc.epos, lockstep);
    }
  }
  throw std::logic_error("make_backend: a backend kind without a backend");
}

std::string check_backend(const config::RunConfig& rc, std::string* what) {
  if (rc.backend != config::BackendKind::kEpos) return {};
  std::unique_ptr<HardwareBackend> hw;
  try {
    hw = make_backend(rc);
  } catch (const std::exception& e) {
    return std::string("epos.device_description: ") + e.what();
  }
  const auto& epos = static_cast<const epos::EposBackend&>(*hw);
  if (what) {
    *what = "the EPOS start-up plan against " + epos.description().title();
  }
  try {
    return epos.check_startup_plan();
  } catch (const std::exception& e) {
    return e.what();  // plan_homing names the key it refuses
  }
}

run::RunSummary run_rig(const config::RunConfig& rc, const run::RunHooks& hooks) {
  const std::unique_ptr<HardwareBackend> hw = make_backend(rc);
  return run::run_session(rc, *hw, hooks);
}

}  // namespace seactl::hal
