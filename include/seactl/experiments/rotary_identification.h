#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "seactl/config/run_config.h"
#include "seactl/identification/link_load_fit.h"
#include "seactl/identification/motor_friction_fit.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// The rotary joint's identification (issue 21, item 1): Sec. 4's trapezoid of the run file
/// (its payload, its gains, its backend, clock and supervisor), the two encoders recorded over
/// the cycles the cascade controlled, and the link side fitted from them
/// (identification::fit_link_load): J_l with the payload, the spring's damping h, the
/// backlash; then, with the drive's torque, the motor's side (fit_motor_friction): J_m and its
/// viscous and Coulomb friction. The run's torque and I2t are held against bounds: a run where
/// either came near its limit measured the limit, and is refused.
struct RotaryIdentificationOptions {
  double torque_share = 0.5;  ///< |tau| at most this share of the joint's max_torque
  double i2t_limit = 0.3;     ///< the I2t watchdog's load at most this
  /// A payload file in place of the run file's (the joint and its gains then as for it).
  std::optional<std::filesystem::path> payload;
};

struct RotaryIdentification {
  run::RunSummary run;
  identification::LinkLoadFit link;
  /// The motor's side on the link's J_l (identification::fit_motor_friction): J_m, f_m, C_m.
  identification::MotorFrictionFit motor;
  std::string payload;        ///< the run file's payload (its name)
  double file_inertia = 0.0;  ///< J_l that payload file and the URDF give [kg m^2]
  /// The measured J_l is more than kPayloadTolerance off the file's: the payload mounted is
  /// not the run file's (or the URDF's link is not the joint's). Said, not refused: design tune
  /// --identified takes the measured one.
  bool payload_differs = false;
  static constexpr double kPayloadTolerance = 0.05;  ///< the goal's 5 %
  double peak_torque = 0.0;                          ///< max |tau| commanded [N m]
  double torque_limit = 0.0;                         ///< the joint's max_torque [N m]
  double i2t_peak = 0.0;
  std::size_t samples = 0;    ///< encoder samples fitted
  bool limits_bound = false;  ///< a bound passed: the fit is not to be used
  std::string limits;         ///< which, in words (empty if none)
  bool completed() const { return run.outcome == run::RunOutcome::kCompleted; }
};

/// Throws std::invalid_argument if `base` is not a rotary cascade run, or the record does not
/// excite the link enough to fit (fit_link_load's refusal); config::ConfigError for its files.
RotaryIdentification identify_rotary(const config::RunConfig& base,
                                     const RotaryIdentificationOptions& o = {},
                                     const run::RunHooks& hooks = {});

/// `seactl identify payload` (issue 21, item 2: a new payload is one command that writes what
/// the run needs): the payload mounted, as a payload file, from an identification of the joint
/// carrying it. Its axis_inertia is the measured J_l less the URDF link's own inertia; its mass
/// is the one the lab weighed (inertia does not give it: the file checks axis_inertia <=
/// mass x (1 m)^2). Refused, in words, where the identification bound a limit or did not
/// complete, where the link measures less than the URDF's link alone beyond its interval (the
/// URDF is not this joint's), where the mass cannot carry the inertia, and where the tuning
/// rules' box refuses the J_l (the run would refuse the file).
struct IdentifiedPayload {
  bool ok = false;
  std::string why;  ///< empty if ok
  Payload payload;
  double link_inertia = 0.0, link_inertia_ci95 = 0.0;  ///< measured J_l [kg m^2]
  double urdf_link_inertia = 0.0;                      ///< the URDF link's own [kg m^2]
  /// The measured J_l is the URDF link's within its interval: written as no inertia added (0),
  /// and said so.
  bool within_interval_of_none = false;
};
IdentifiedPayload identified_payload(const RotaryIdentification& id, const config::RunConfig& base,
                                     double mass, const std::string& name);

/// The payload file's first line: `--out` replaces only a file that began with it.
inline constexpr const char* kPayloadIdentificationMarker = "# seactl identify payload:";
/// The payload as a file `config::load_payload` reads, with the measurement in its comments.
std::string identified_payload_yaml(const IdentifiedPayload& p, const RotaryIdentification& id,
                                    const config::RunConfig& base);

/// The identification as a file (`kind: seactl_identification`, `rig: fourbythree_joint`).
std::string rotary_identification_yaml(const RotaryIdentification& id,
                                       const config::RunConfig& base,
                                       const RotaryIdentificationOptions& o);

}  // namespace seactl::experiments
