#pragma once

#include <Eigen/Core>
#include <vector>

#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/control/rrdmjls_design.h"
#include "seactl/control/rrdmjls_gain_table.h"

namespace seactl::config {

/// The steady-state Kalman gain of each mode's filter of a rig design (SrparRigEstimatorModel):
/// W = the design's process noise plus the drive's velocity error along b_noise, V the
/// measurement noise. `converged` is false if any Riccati recursion did not converge.
std::vector<Eigen::MatrixXd> rig_kalman_gains(const RrDmjlsDesign& design, bool& converged);

/// The rows as the runtime holds them (a rig gain table's content, before it is written): the
/// whole row u_s + K per mode, its filter, and the drive's lag where the design has one.
RrDmjlsRigRows rig_rows(const RrDmjlsDesign& design, const RrDmjlsSolution& solution,
                        const std::vector<Eigen::MatrixXd>& kalman_gains);

}  // namespace seactl::config
