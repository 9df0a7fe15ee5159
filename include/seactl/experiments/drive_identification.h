#pragma once

#include <string>
#include <vector>

#include "seactl/config/run_config.h"
#include "seactl/identification/drive_response_fit.h"
#include "seactl/identification/line_response.h"
#include "seactl/identification/motor_load_fit.h"
#include "seactl/identification/multisine.h"
#include "seactl/run/run_session.h"

namespace seactl::experiments {

/// The SRPAR's drive identification (issue 21, item 1): an open-loop multisine on the motor
/// velocity command, the platform locked (the simulator's fixed mode, the patient's own torque
/// off; on a rig, the platform locked as the procedure says), with the supervisor and all its
/// limits on. Small enough that no limit binds, checked: the drive's current below
/// `current_share` of its limit, the supervisor's I2t below `i2t_limit`.
struct DriveIdentificationOptions {
  identification::MultisineDesign excitation;
  double rest_time = 1.0;      ///< [s] at rest before the excitation: the sensors' noise
  double current_share = 0.5;  ///< of the drive's current limit
  double i2t_limit = 0.3;      ///< of the I2t fold-back
};

struct DriveIdentificationRecord {
  run::RunSummary run;
  SignalProfile excitation;
  /// w_m / u at each line: the motor encoder's angle through the forward difference
  /// (e^{j w T_s} - 1) / T_s, what the force law's model calls the velocity source's output.
  std::vector<identification::LineResponse> velocity_response;
  /// i / theta_m at each line [A/rad]: the motor's load, the platform locked (the spring to
  /// ground through the screw, the rotor's and pulleys' inertia, their damping).
  std::vector<identification::LineResponse> current_response;
  // The small-signal check: what bound, and how close.
  double peak_current = 0.0;                 ///< |i| as the drive reported it [A]
  double current_limit = 0.0;                ///< the drive's [A]
  double i2t_peak = 0.0;                     ///< the supervisor's I2t model, share of fold-back
  double true_current_limited = 0.0;         ///< simulator: share of cycles at the current limit
  std::uint64_t voltage_limited_cycles = 0;  ///< simulator: the winding's voltage at the supply
  std::uint64_t rate_limited_cycles = 0;     ///< simulator: the profile acceleration bound
  bool limits_bound = false;
  std::string limits;  ///< which bound, in words (empty if none)
  /// The platform's lock, checked: the spring's deflection (the potentiometer's force over the
  /// platform file's K_s) per nut travel (the encoder's angle over rho N_p), |.| averaged over
  /// the lines below 12 Hz. 1 on a locked platform, whatever the spring's true stiffness (the
  /// potentiometer measures the deflection); below 1 where the foot plate moved. More than
  /// kLockTolerance off 1 refuses the identification: the motor's load is then the spring in
  /// series with the ankle, not the spring.
  double deflection_share = 0.0;
  bool platform_moved = false;
  static constexpr double kLockTolerance = 0.05;  ///< the K_s goal's 5 %
  // The sensors at rest (the rest before the excitation).
  double force_noise = 0.0;           ///< spring force, measured [N rms]
  double motor_velocity_noise = 0.0;  ///< the drive's velocity actual [rad/s rms]
  double current_noise = 0.0;         ///< [A rms]
  double transport_samples = 0.0;  ///< the known command path delay (sim.command_delay / CANopen)
};

/// What `seactl identify` reports of an SRPAR rig: the record, the drive's fitted velocity
/// response, the motor's load (the spring's stiffness K_s among it) and the delay split as the
/// force law's design counts it.
struct SrparIdentification {
  DriveIdentificationRecord record;
  identification::DriveResponseFit drive;
  identification::MotorLoadFit load;
  identification::Estimate spring_stiffness;  ///< K_s = k (rho N_p)^2 [N/m]
  double nominal_spring_stiffness = 0.0;      ///< the run's platform file's [N/m]
  /// The drive's share of the equivalent delay, the design's `delay.drive`: equivalent delay
  /// over T_s less the transport, rounded [samples].
  int drive_delay_samples = 0;
  double equivalent_delay_samples = 0.0;
  double excitation_rms = 0.0;  ///< the excitation measured with (scaled down if a limit bound)
  /// The largest |w_m / u| over the lines, in the drive's gain, and where: a velocity loop
  /// tuned hot peaks before it rolls off, which a bandwidth alone does not say.
  double peak_gain = 0.0, peak_frequency = 0.0;
  int attempts = 0;
};
SrparIdentification identify_srpar(const config::RunConfig& base,
                                   const DriveIdentificationOptions& o,
                                   const run::RunHooks& hooks = {});
/// The identification as a file (`kind: seactl_identification`): what `design rrdmjls
/// --identified` reads, the lines measured beside the model (for the plot), and how it was
/// measured (run file, backend, excitation, the small-signal check).
std::string identification_yaml(const SrparIdentification& id, const config::RunConfig& base,
                                const DriveIdentificationOptions& o);

/// The identification run made from any SRPAR run file: its rig, backend and supervisor, the
/// controller replaced by the open-loop multisine, the simulated patient locked.
config::RunConfig drive_identification_config(config::RunConfig base,
                                              const DriveIdentificationOptions& o);
DriveIdentificationRecord identify_srpar_drive(const config::RunConfig& base,
                                               const DriveIdentificationOptions& o,
                                               const run::RunHooks& hooks = {});

}  // namespace seactl::experiments
