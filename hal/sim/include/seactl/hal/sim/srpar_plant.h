#pragma once

#include <Eigen/Core>
#include <array>

#include "seactl/hal/sim/srpar_physics.h"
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
class SrparPlant final : public SrparPhysics {
 public:
  static constexpr int kStates = 5;
  static constexpr int kInputs = 3;
  using State = Eigen::Matrix<double, kStates, 1>;

  using PowerStage = sim::PowerStage;

  SrparPlant(const SrparPlatform& platform, const Patient& patient, int substeps);

  void reset();
  void set_state(const State& x) { x_ = x; }
  const State& state() const { return x_; }

  /// The mode's ankle parameters take effect from the next step; positions and velocities carry
  /// over (the patient changes, the platform does not jump).
  void set_mode(OperationMode mode) override { mode_ = mode; }
  OperationMode mode() const override { return mode_; }

  /// Advances one sample T_s with the velocity command and the patient torque held.
  void step(double velocity_command, double patient_torque, PowerStage stage) override;

  // Ground truth.
  double spring_force() const override;
  double spring_deflection() const override;
  double motor_angle() const override;
  double motor_velocity() const override;
  double ankle_angle() const override;
  double ankle_velocity() const override;
  double current() const override { return current_; }  ///< of the last sub-step [A]
  /// max |i| over the sub-steps of the last step() [A]
  double max_abs_current() const override { return max_abs_current_; }
  double current_limited_fraction() const override { return limited_fraction_; }
  /// Mechanical energy: kinetic of both masses + spring + ankle stiffness [J].
  double mechanical_energy() const;

  double sample_time() const override { return ts_; }
  const SrparPlatform& platform() const override { return platform_; }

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
  double limited_fraction_ = 0.0;
};

}  // namespace seactl::hal::sim
