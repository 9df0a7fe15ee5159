#pragma once

#include <Eigen/Core>
#include <complex>

#include "seactl/control/rrdmjls_gain_table.h"
#include "seactl/model/patient.h"
#include "seactl/model/srpar_platform.h"
#include "seactl/model/srpar_rig_design_model.h"

namespace seactl {

/// What the linear closed loop of the rig design predicts for one mode: the plant's physics
/// (the velocity-source model of Eq. 20 with the patient's stiffness, not the estimator's lumped
/// d), a pure delay of `plant_delay` samples from command to motor velocity, the mode's Kalman
/// filter and gain row exactly as RrDmjlsRigForceController runs them, and the reference
/// feedforward of the differenced F_d. Limits are not modelled: this is the small-signal loop.
struct RigLoopPrediction {
  double spectral_radius = 0.0;     ///< of the whole closed loop (plant, filter, regulator)
  double bandwidth_hz = 0.0;        ///< first frequency where |F_s/F_d| < -3 dB (0: none to 250 Hz)
  double peak_gain = 0.0;           ///< max |F_s/F_d| up to 250 Hz
  double accurate_to_hz = 0.0;      ///< first frequency where |1 - F_s/F_d| > 10 % (tracking)
  double command_change_rms = 0.0;  ///< rms of u_k - u_{k-1} under the measurement noise [rad/s]
  double command_rms = 0.0;         ///< rms of u under the measurement noise [rad/s]
  std::complex<double> probe_gain;  ///< F_s/F_d at probe_hz, if asked for
};

/// `measurement_noise` is V = diag(sigma_F^2, sigma_phi^2) of the potentiometer's force and the
/// encoder's angle. `plant_delay` >= 1 may differ from rows.delay (a delay margin check).
/// `plant_drive`: the plant's drive lag after its delay (SrparDriveLag; none: a pure delay),
/// which the table's own lag (rows.drive_states) models on the controller's side.
RigLoopPrediction predict_rig_loop(const SrparPlatform& platform, const AnkleImpedance& ankle,
                                   const RrDmjlsRigRows& rows, OperationMode mode,
                                   const Eigen::Matrix2d& measurement_noise, int plant_delay,
                                   double probe_hz = 0.0,
                                   const std::optional<SrparDriveLag>& plant_drive = std::nullopt);

}  // namespace seactl
