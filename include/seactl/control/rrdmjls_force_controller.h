#pragma once

#include "seactl/control/rrdmjls_gain_table.h"
#include "seactl/model/operation_mode.h"

namespace seactl {

/// The measured state the force laws need, in the paper's variables.
struct SrparForceMeasurement {
  double spring_force = 0.0;       ///< F_s [N]
  double spring_force_rate = 0.0;  ///< dF_s [N/s], filtered
  double load_spring_rate = 0.0;   ///< s_l = -K_s J w_l [N/s], filtered
  double motor_angle = 0.0;        ///< phi_m [rad]
  double ankle_angle = 0.0;        ///< phi_l [rad]
};

/// Everything the RR-DMJLS force law needs.
struct RrDmjlsForceControllerParams {
  RrDmjlsGainTable gain_table;  ///< one row per mode (Table 2 or `seactl design rrdmjls`)
  double sample_time = 0.0;     ///< T_s of the integral state [s]
  double output_limit = 0.0;    ///< M_u: |command| [rad/s]
};

/// RR-DMJLS force control, Eq. 46: u = K_a,theta x_a + K_int,theta x_int with the gain row of the
/// current Markov mode theta and the integral state of Eq. 24, x_int(k+1) = x_int(k) +
/// T_s (r_k - F_s,k). The output (a motor velocity command) is limited to +-M_u with conditional
/// integration (the integral is held while the output is limited and the error would drive it
/// further), and a mode change re-initialises x_int so that the command does not jump (bumpless
/// transfer). Plain object: step() allocates nothing.
class RrDmjlsForceController {
 public:
  explicit RrDmjlsForceController(const RrDmjlsForceControllerParams& params);

  void reset();
  /// One sample: reference force r [N], measurement, mode. Returns the command [rad/s].
  double step(double force_reference, const SrparForceMeasurement& y, OperationMode mode);

  bool output_limited() const { return limited_; }
  double integral_state() const { return x_int_; }
  OperationMode active_mode() const { return mode_; }

 private:
  double unlimited_output(const std::array<double, 5>& k, const SrparForceMeasurement& y) const;

  RrDmjlsGainTable table_;
  double ts_, limit_;
  double x_int_ = 0.0;
  OperationMode mode_ = OperationMode::kFixed;
  bool started_ = false;
  bool limited_ = false;
};

}  // namespace seactl
