#pragma once

#include <Eigen/Core>
#include <array>

#include "seactl/model/operation_mode.h"
#include "seactl/model/patient.h"
#include "seactl/model/srpar_platform.h"

namespace seactl::hal::sim {

/// The SRPAR-human physics (Eqs. 1-10, Table 1) with the EPOS velocity PI of Eq. 3 in the loop.
///
/// State x = [X_w, V_w, X_l, V_l, z]: nut position and velocity, load position and velocity (in
/// the linear coordinates of Eq. 7, X_l = J phi_l), and the integral z of the drive's velocity
/// error. Inputs u = [w_m^d, tau_h, i_hold].
///
///   M_meq dV_w = rho N_p K_t i - B_meq V_w - F_s         (Eqs. 1-3)
///   M_l   dV_l = F_s - tau_h / J - B_l V_l - K_l X_l      (Eqs. 7-8)
///   F_s        = K_s (X_w - X_l)                          (Eq. 10)
///   i          = K_p (w_m^d - rho N_p V_w) + K_i z,  dz = w_m^d - rho N_p V_w
///
/// The current limit makes it piecewise linear. Each sample of T_s is split into `substeps`
/// sub-steps of h; at the start of each the regime is chosen: the PI current if it is within
/// +-i_max, else the current held at the limit with z frozen (clamping anti-windup). Each regime
/// and mode is integrated exactly (zero-order hold of the inputs, matrix exponential), so the
/// stiff fixed mode (K_h = 4e5, C_h = 1e5) and the ~33,000 1/s velocity-loop pole are handled at
/// any h; only the instant of entering or leaving saturation is resolved to h.
///
/// Pinocchio-style: the constructor precomputes everything, step() allocates nothing.
class SrparPlant {
 public:
  static constexpr int kStates = 5;
  static constexpr int kInputs = 3;
  using State = Eigen::Matrix<double, kStates, 1>;

  /// How the drive's power stage behaves this sample.
  enum class PowerStage : std::uint8_t {
    kVelocityLoop,  ///< the EPOS PI regulates the motor velocity to the command
    kOff,           ///< no current (disabled or faulted); the PI integrator is cleared
  };

  SrparPlant(const SrparPlatform& platform, const Patient& patient, int substeps);

  void reset();
  void set_state(const State& x) { x_ = x; }
  const State& state() const { return x_; }

  /// The mode's ankle parameters take effect from the next step; positions and velocities carry
  /// over (the patient changes, the platform does not jump).
  void set_mode(OperationMode mode) { mode_ = mode; }
  OperationMode mode() const { return mode_; }

  /// Advances one sample T_s with the velocity command and the patient torque held.
  void step(double velocity_command, double patient_torque, PowerStage stage);

  // Ground truth.
  double spring_force() const;                 ///< F_s [N]
  double spring_deflection() const;            ///< X_w - X_l [m]
  double motor_angle() const;                  ///< phi_m [rad]
  double motor_velocity() const;               ///< w_m [rad/s]
  double ankle_angle() const;                  ///< phi_l [rad]
  double ankle_velocity() const;               ///< w_l [rad/s]
  double current() const { return current_; }  ///< current of the last sub-step [A]
  /// max |i| over the sub-steps of the last step() [A]
  double max_abs_current() const { return max_abs_current_; }
  bool current_limited() const { return limited_; }
  /// Mechanical energy: kinetic of both masses + spring + ankle stiffness [J].
  double mechanical_energy() const;

  double sample_time() const { return ts_; }
  const SrparPlatform& platform() const { return platform_; }

 private:
  struct Discrete {
    Eigen::Matrix<double, kStates, kStates> ad;
    Eigen::Matrix<double, kStates, kInputs> bd;
  };
  struct ModeData {
    Discrete linear;     // PI current
    Discrete saturated;  // held current, z frozen
    double m_l, k_l;
  };

  SrparPlatform platform_;
  double ts_;
  int substeps_;
  double a_;  // rho N_p
  double kt_, kp_, ki_, i_max_, ks_, m_meq_, jac_;
  std::array<ModeData, kNumOperationModes> modes_;
  OperationMode mode_ = OperationMode::kPassive;
  State x_ = State::Zero();
  double current_ = 0.0;
  double max_abs_current_ = 0.0;
  bool limited_ = false;
};

}  // namespace seactl::hal::sim
